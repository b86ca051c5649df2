// The Boost.Multiprecision ray-box oracle, written apart from the primary one to
// cross-check it (the contract is oracle/aabb_verdict.hpp).
//
// Method. Every double is m 2^e, read exactly as a fraction of big integers; the slab
// parameters are kept as unreduced fractions (denominators > 0), signs and comparisons
// come from integer products, buckets from detail::floor_log2 of integer pairs,
// roundings from detail::round_quotient. Every sign is computed from the fractions
// (the primary reads some from the doubles): no floating-point format sits between an
// exact value and its rounded result, and nothing is shared with the primary oracle.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "oracle/aabb_verdict.hpp"
#include "oracle/mp_exact.hpp"

namespace rayrobust::oracle::mp {
namespace {

using namespace detail;  // oracle/mp_exact.hpp

BigInt magnitude_over(const Fraction& a, const BigInt& d) { return abs(a.n) * d; }

// A term |a| / b of the margin (b > 0): its exact bucket (zero_margin_bucket for
// a == 0) and a display value.
struct Term {
  long bucket = zero_margin_bucket;
  double value = 0;
};
Term term(const Fraction& a, const Fraction& b) {
  if (sign(a) == 0) return {};
  // |a.n / a.d| / (b.n / b.d) = |a.n| b.d / (a.d b.n)
  const BigInt num = magnitude_over(a, b.d), den = a.d * b.n;
  return {floor_log2(num, den), round_quotient<double>(false, num, den)};
}
Term smaller(const Term& a, const Term& b) {
  return {std::min(a.bucket, b.bucket), std::min(a.value, b.value)};
}

// One axis of the case, exactly.
struct Axis {
  Fraction p, u, lo, hi;
  int su = 0;
  Fraction param(const Fraction& c) const { return (c - p) / u; }  // u != 0
  Fraction near() const { return param(su > 0 ? lo : hi); }
  Fraction far() const { return param(su > 0 ? hi : lo); }
  const Fraction& far_plane() const { return su > 0 ? hi : lo; }
  const Fraction& near_plane() const { return su > 0 ? lo : hi; }
  // slack(c) = |c - p| / (|c| + |p|)
  Term slack(const Fraction& c) const {
    const Fraction w{abs(c.n) * p.d + abs(p.n) * c.d, c.d * p.d};
    return term(c - p, w);
  }
  Term depth() const { return smaller(slack(lo), slack(hi)); }
  bool violated() const { return su == 0 && (compare(p, lo) < 0 || compare(p, hi) > 0); }
  bool in_plane() const { return su == 0 && (compare(p, lo) == 0 || compare(p, hi) == 0); }
};

// gap = |hi - lo| / (|lo| + |hi|)
Term gap(const Fraction& lo, const Fraction& hi) {
  return term(hi - lo, Fraction{abs(lo.n) * hi.d + abs(hi.n) * lo.d, lo.d * hi.d});
}

// The case's axes, read exactly; false when it is degenerate (u == 0 or an empty box).
bool read_axes(const geom::Ray<double>& ray, const geom::Aabb<double>& box,
               std::array<Axis, 3>& a) {
  bool moving = false, empty = false;
  for (std::size_t k = 0; k < 3; ++k) {
    a[k] = {exact(ray.origin[k]), exact(ray.direction[k]), exact(box.lo[k]), exact(box.hi[k])};
    a[k].su = sign(a[k].u);
    moving = moving || a[k].su != 0;
    empty = empty || compare(a[k].lo, a[k].hi) > 0;
  }
  return moving && !empty;
}

// lo == hi: the kind of the point p + lo u, by the number of axes whose planes hold it.
BoundaryKind touching(const std::array<Axis, 3>& a, const Fraction& lo) {
  int planes = 0;
  for (const Axis& x : a)
    planes += x.su == 0 ? x.in_plane() : (compare(x.near(), lo) == 0 || compare(x.far(), lo) == 0);
  return planes >= 3   ? BoundaryKind::vertex
         : planes == 2 ? BoundaryKind::edge
                       : BoundaryKind::degenerate;
}

// I = [lo, hi] over the axes with u_k != 0, and f, b the smallest axes attaining them.
struct LineInterval {
  int f = -1, b = -1;
  Fraction lo, hi;
};
LineInterval line_interval(const std::array<Axis, 3>& a) {
  LineInterval i;
  for (std::size_t k = 0; k < 3; ++k) {
    if (a[k].su == 0) continue;
    const Fraction n = a[k].near(), x = a[k].far();
    if (i.f < 0 || compare(n, i.lo) > 0) {
      i.f = static_cast<int>(k);
      i.lo = n;
    }
    if (i.b < 0 || compare(x, i.hi) < 0) {
      i.b = static_cast<int>(k);
      i.hi = x;
    }
  }
  return i;
}

}  // namespace

AabbVerdict judge_aabb(const geom::Ray<double>& ray, const geom::Aabb<double>& box,
                       const Request& request) {
  if (!geom::all_finite(ray.origin) || !geom::all_finite(ray.direction) ||
      !geom::all_finite(box.lo) || !geom::all_finite(box.hi))
    throw std::invalid_argument("rayrobust::oracle::mp::judge_aabb: non-finite input");
  AabbVerdict v = fresh<AabbVerdict>();
  std::array<Axis, 3> a;
  if (!read_axes(ray, box, a)) {
    return degenerate<AabbVerdict>();
  }
  const auto finish = [&](Decision d, const Term& m, double sign_of_margin) {
    v.decision = d;
    v.margin_bucket = static_cast<int>(m.bucket);
    v.margin = sign_of_margin * m.value;
    return v;
  };
  if (std::any_of(a.begin(), a.end(), [](const Axis& x) { return x.violated(); })) {
    Term m{std::numeric_limits<long>::min(), 0};
    for (const Axis& x : a)
      if (x.violated())
        m = {std::max(m.bucket, x.depth().bucket), std::max(m.value, x.depth().value)};
    return finish(Decision::miss, m, -1);
  }
  const auto [f, b, lo, hi] = line_interval(a);
  if (request.exact_strings) {
    v.lo_exact = fraction(lo.n, lo.d);
    v.hi_exact = fraction(hi.n, hi.d);
  }
  const Axis &af = a[static_cast<std::size_t>(f)], &ab = a[static_cast<std::size_t>(b)];
  const auto set_t = [&](const Fraction& t) {
    if (request.t_double) v.t_double = rounded<double>(t);
    if (request.t_float) v.t_float = rounded<float>(t);
  };
  const auto set_other = [&](const Fraction& t) {
    v.other_double = rounded<double>(t);
    v.other_float = rounded<float>(t);
  };
  if (sign(hi) < 0) return finish(Decision::miss, ab.slack(ab.far_plane()), -1);
  const int lo_hi = compare(lo, hi);
  if (lo_hi > 0) return finish(Decision::miss, gap(lo, hi), -1);
  const bool in_plane = std::any_of(a.begin(), a.end(), [](const Axis& x) { return x.in_plane(); });
  if (sign(lo) <= 0 && (sign(lo) == 0 || sign(hi) == 0 || in_plane)) {
    v.boundary = BoundaryKind::origin;
    set_t(Fraction{});
    // The origin on the surface, heading in: the ray leaves at hi (the other end).
    if (sign(lo) == 0 && sign(hi) > 0 && !in_plane) set_other(hi);
    return finish(Decision::boundary, Term{}, 0);
  }
  if (lo_hi == 0) {
    v.boundary = touching(a, lo);
    set_t(lo);
    return finish(Decision::boundary, Term{}, 0);
  }
  if (sign(lo) > 0) {
    Term m = smaller(gap(lo, hi), smaller(af.slack(af.near_plane()), ab.slack(ab.far_plane())));
    for (const Axis& x : a)
      if (x.su == 0) m = smaller(m, x.depth());
    v.entering = true;
    v.axis = f;
    set_t(lo);
    set_other(hi);
    return finish(Decision::hit, m, 1);
  }
  Term m = a[0].depth();  // the origin strictly inside
  for (const Axis& x : a) m = smaller(m, x.depth());
  v.axis = b;
  set_t(hi);
  set_other(lo);
  return finish(Decision::hit, m, 1);
}

}  // namespace rayrobust::oracle::mp
