// The Boost.Multiprecision slab-set oracle, written apart from the primary one to cross-check
// it (contract: oracle/slab_set.hpp).
//
// Method. Every double is read exactly as a fraction of big integers (mp_exact.hpp); the
// origin's coordinate q_j, the direction's s_j and every slab parameter (c - q_j) / s_j are
// unreduced fractions, signs and comparisons come from integer products, buckets from
// detail::floor_log2 of integer pairs, roundings from detail::round_quotient. Every sign is
// computed from the fractions; nothing is shared with the primary oracle.
#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>
#include <vector>

#include "oracle/mp_exact.hpp"
#include "oracle/slab_set.hpp"

namespace rayrobust::oracle::mp {
namespace {

using namespace detail;  // oracle/mp_exact.hpp

struct FVec {
  Fraction x, y, z;
};
FVec exact(const geom::Vec3<double>& v) {
  return {detail::exact(v.x), detail::exact(v.y), detail::exact(v.z)};
}
Fraction dot(const FVec& a, const FVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
FVec cross(const FVec& a, const FVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Fraction abs_dot(const FVec& a, const FVec& b) {
  return absolute(a.x * b.x) + absolute(a.y * b.y) + absolute(a.z * b.z);
}

// A term |a| / b of the margin, b > 0 (zero_margin_bucket for a == 0).
struct Term {
  long bucket = zero_margin_bucket;
  double value = 0;
};
Term term(const Fraction& a, const Fraction& b) {
  if (sign(a) == 0) return {};
  const BigInt num = abs(a.n) * b.d, den = a.d * b.n;
  return {floor_log2(num, den), round_quotient<double>(false, num, den)};
}
Term least(const Term& a, const Term& b) {
  return {std::min(a.bucket, b.bucket), std::min(a.value, b.value)};
}
Term most(const Term& a, const Term& b) {
  return {std::max(a.bucket, b.bucket), std::max(a.value, b.value)};
}

// One slab of the case, exactly.
struct Slab {
  FVec n;
  Fraction q, s, q_sum, s_sum, lo, hi;
  int su = 0;
  const Fraction& near_plane() const { return su > 0 ? lo : hi; }
  const Fraction& far_plane() const { return su > 0 ? hi : lo; }
  Fraction near() const { return (near_plane() - q) / s; }
  Fraction far() const { return (far_plane() - q) / s; }
  Term slack(const Fraction& c) const { return term(c - q, absolute(c) + q_sum); }
  Term depth() const { return least(slack(lo), slack(hi)); }
  Term cond() const { return term(s, s_sum); }
  Term plane_term(bool near) const {
    return least(slack(near ? near_plane() : far_plane()), cond());
  }
  bool violated() const { return su == 0 && (compare(q, lo) < 0 || compare(q, hi) > 0); }
  bool in_plane() const { return su == 0 && (compare(q, lo) == 0 || compare(q, hi) == 0); }
};

// The rank of a set of normals: 3 when some triple is independent, 2 when some pair is.
int rank(const std::vector<FVec>& ns) {
  for (std::size_t a = 0; a < ns.size(); ++a)
    for (std::size_t b = a + 1; b < ns.size(); ++b)
      for (std::size_t c = b + 1; c < ns.size(); ++c)
        if (sign(dot(ns[a], cross(ns[b], ns[c]))) != 0) return 3;
  for (std::size_t a = 0; a < ns.size(); ++a)
    for (std::size_t b = a + 1; b < ns.size(); ++b) {
      const FVec c = cross(ns[a], ns[b]);
      if (sign(c.x) != 0 || sign(c.y) != 0 || sign(c.z) != 0) return 2;
    }
  return 1;
}

// gap = |hi - lo| / (|lo| + |hi|)
Term gap(const Fraction& lo, const Fraction& hi) {
  return term(hi - lo, absolute(lo) + absolute(hi));
}

}  // namespace

SlabSetVerdict judge_slab_set(const geom::Ray<double>& ray, const SlabSet& set,
                              const Request& request) {
  bool finite = geom::all_finite(ray.origin) && geom::all_finite(ray.direction) &&
                geom::all_finite(set.anchor);
  for (std::size_t j = 0; j < std::min(set.count, SlabSet::max_slabs); ++j)
    finite = finite && geom::all_finite(set.normal[j]) && std::isfinite(set.lo[j]) &&
             std::isfinite(set.hi[j]);
  if (!finite)
    throw std::invalid_argument("rayrobust::oracle::mp::judge_slab_set: non-finite input");
  SlabSetVerdict v = fresh<SlabSetVerdict>();
  const auto degenerate = [&] {
    v.decision = Decision::boundary;
    v.boundary = BoundaryKind::degenerate;
    return v;
  };
  if (set.count == 0 || set.count > SlabSet::max_slabs) return degenerate();
  const FVec p = exact(ray.origin), u = exact(ray.direction), a = exact(set.anchor);
  const FVec w{p.x - a.x, p.y - a.y, p.z - a.z};
  std::vector<Slab> slabs(set.count);
  std::vector<FVec> normals;
  bool moving = false;
  for (std::size_t j = 0; j < set.count; ++j) {
    Slab& s = slabs[j];
    s.n = exact(set.normal[j]);
    s.q = dot(s.n, w);
    s.s = dot(s.n, u);
    s.q_sum = abs_dot(s.n, w);
    s.s_sum = abs_dot(s.n, u);
    s.lo = detail::exact(set.lo[j]);
    s.hi = detail::exact(set.hi[j]);
    s.su = sign(s.s);
    if (compare(s.lo, s.hi) > 0) return degenerate();
    normals.push_back(s.n);
  }
  moving = sign(u.x) != 0 || sign(u.y) != 0 || sign(u.z) != 0;
  if (!moving || rank(normals) < 3) return degenerate();

  const auto finish = [&](Decision d, const Term& m, double sign_of_margin) {
    v.decision = d;
    v.margin_bucket = static_cast<int>(m.bucket);
    v.margin = sign_of_margin * m.value;
    return v;
  };
  if (std::any_of(slabs.begin(), slabs.end(), [](const Slab& s) { return s.violated(); })) {
    Term m{std::numeric_limits<long>::min(), 0};
    for (const Slab& s : slabs)
      if (s.violated()) m = most(m, s.depth());
    return finish(Decision::miss, m, -1);
  }
  // I = [lo, hi] and the smallest slabs attaining it.
  int f = -1, b = -1;
  Fraction lo, hi;
  for (std::size_t j = 0; j < slabs.size(); ++j) {
    if (slabs[j].su == 0) continue;
    const Fraction n = slabs[j].near(), x = slabs[j].far();
    if (f < 0 || compare(n, lo) > 0) {
      f = static_cast<int>(j);
      lo = n;
    }
    if (b < 0 || compare(x, hi) < 0) {
      b = static_cast<int>(j);
      hi = x;
    }
  }
  if (request.exact_strings) {
    v.lo_exact = fraction(lo.n, lo.d);
    v.hi_exact = fraction(hi.n, hi.d);
  }
  const Slab &sf = slabs[static_cast<std::size_t>(f)], &sb = slabs[static_cast<std::size_t>(b)];
  const auto set_t = [&](const Fraction& t) {
    if (request.t_double) v.t_double = rounded<double>(t);
    if (request.t_float) v.t_float = rounded<float>(t);
  };
  const auto set_other = [&](const Fraction& t) {
    v.other_double = rounded<double>(t);
    v.other_float = rounded<float>(t);
  };
  if (sign(hi) < 0) return finish(Decision::miss, sb.plane_term(false), -1);
  const int lo_hi = compare(lo, hi);
  if (lo_hi > 0)
    return finish(Decision::miss,
                  least(gap(lo, hi), least(sf.plane_term(true), sb.plane_term(false))), -1);
  const bool in_plane =
      std::any_of(slabs.begin(), slabs.end(), [](const Slab& s) { return s.in_plane(); });
  if (sign(lo) <= 0 && (sign(lo) == 0 || sign(hi) == 0 || in_plane)) {
    v.boundary = BoundaryKind::origin;
    set_t(Fraction{});
    if (sign(lo) == 0 && sign(hi) > 0 && !in_plane) set_other(hi);
    return finish(Decision::boundary, Term{}, 0);
  }
  if (lo_hi == 0) {
    std::vector<FVec> through;
    for (const Slab& s : slabs)
      if (s.su == 0 ? s.in_plane() : compare(s.near(), lo) == 0 || compare(s.far(), lo) == 0)
        through.push_back(s.n);
    const int r = rank(through);
    v.boundary =
        r == 3 ? BoundaryKind::vertex : (r == 2 ? BoundaryKind::edge : BoundaryKind::degenerate);
    set_t(lo);
    return finish(Decision::boundary, Term{}, 0);
  }
  if (sign(lo) > 0) {
    Term m = least(gap(lo, hi), least(sf.plane_term(true), sb.plane_term(false)));
    for (const Slab& s : slabs) m = least(m, s.su == 0 ? s.depth() : most(s.cond(), s.depth()));
    v.entering = true;
    v.slab = f;
    set_t(lo);
    set_other(hi);
    return finish(Decision::hit, m, 1);
  }
  Term m = slabs[0].depth();  // the origin strictly inside
  for (const Slab& s : slabs) m = least(m, s.depth());
  v.slab = b;
  set_t(hi);
  set_other(lo);
  return finish(Decision::hit, m, 1);
}

}  // namespace rayrobust::oracle::mp
