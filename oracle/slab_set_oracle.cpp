// The primary slab-set oracle (contract: oracle/slab_set.hpp). One decision procedure,
// `resolve`, written once over a number type N and run through filter::filtered_plan: on
// CGAL::Interval_nt first, then, where an interval cannot settle a sign, a comparison or a
// bucket, on GMP rationals. Slab parameters are kept as fractions num / den with den = |s_j|
// > 0, so that comparing two of them is the sign of a polynomial (num_i den_j - num_j den_i):
// on exact lattice inputs the intervals are points and settle exact ties (edges, corners)
// without the rationals. t is rounded from its interval when that settles it, else on the
// ring (filter::rounded_quotient of the exact num and den), else from the rational.
#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <span>

#include "oracle/exact_rounding.hpp"
#include "oracle/filter.hpp"
#include "oracle/slab_set.hpp"

namespace rayrobust::oracle {
namespace {

using namespace filter;
using geom::Vec3;
constexpr std::size_t max_slabs = SlabSet::max_slabs;

// A slab parameter num / den, den > 0.
template <class N>
struct Param {
  N num, den;
};

template <class N>
std::optional<int> compare(const Param<N>& a, const Param<N>& b) {
  return sign_of(N(a.num * b.den - b.num * a.den));
}

// The case lifted to N: per slab q_j, s_j, their magnitude sums, lo_j and hi_j.
template <class N>
struct Lifted {
  std::size_t count = 0;
  std::array<Vec3<N>, max_slabs> n;
  std::array<N, max_slabs> q, s, q_sum, s_sum, lo, hi;
  Vec3<N> w, u;  // p - a and u
};

template <class N>
Lifted<N> lifted(const geom::Ray<double>& ray, const SlabSet& set) {
  Lifted<N> l;
  l.count = set.count;
  const Vec3<N> w{N(N(ray.origin.x) - N(set.anchor.x)), N(N(ray.origin.y) - N(set.anchor.y)),
                  N(N(ray.origin.z) - N(set.anchor.z))};
  const Vec3<N> u = lift<N>(ray.direction);
  l.w = w;
  l.u = u;
  for (std::size_t j = 0; j < set.count; ++j) {
    const Vec3<N> n = lift<N>(set.normal[j]);
    l.n[j] = n;
    l.q[j] = dot(n, w);
    l.s[j] = dot(n, u);
    l.q_sum[j] = N(magnitude(N(n.x * w.x)) + magnitude(N(n.y * w.y)) + magnitude(N(n.z * w.z)));
    l.s_sum[j] = N(magnitude(N(n.x * u.x)) + magnitude(N(n.y * u.y)) + magnitude(N(n.z * u.z)));
    l.lo[j] = N(set.lo[j]);
    l.hi[j] = N(set.hi[j]);
  }
  return l;
}

enum class End { none, zero, lo, hi };
struct Plan {
  End t = End::none, other = End::none;
  int f = -1, b = -1;
  bool found = false;  // I is known
};

#define RAYROBUST_TRY(var, expr) \
  const auto var = (expr);       \
  if (!var) return false

// The per-slab signs and parameters, and I.
template <class N>
struct Span {
  std::array<int, max_slabs> ss{};  // sign of s_j
  std::array<Param<N>, max_slabs> near, far;
  std::array<bool, max_slabs> violated{}, in_plane{};
  bool any_violated = false, any_in_plane = false;
  int f = -1, b = -1;
};

template <class N>
bool span(const Lifted<N>& l, Span<N>& I) {
  for (std::size_t j = 0; j < l.count; ++j) {
    RAYROBUST_TRY(ss, sign_of(l.s[j]));
    I.ss[j] = *ss;
    if (*ss == 0) {
      RAYROBUST_TRY(below, sign_of(N(l.q[j] - l.lo[j])));
      RAYROBUST_TRY(above, sign_of(N(l.q[j] - l.hi[j])));
      I.violated[j] = *below < 0 || *above > 0;
      I.in_plane[j] = *below == 0 || *above == 0;
      I.any_violated |= I.violated[j];
      I.any_in_plane |= I.in_plane[j];
      continue;
    }
    const N den = magnitude(l.s[j]), sigma(*ss);
    const N &c_near = *ss > 0 ? l.lo[j] : l.hi[j], &c_far = *ss > 0 ? l.hi[j] : l.lo[j];
    I.near[j] = {N(N(c_near - l.q[j]) * sigma), den};
    I.far[j] = {N(N(c_far - l.q[j]) * sigma), den};
    if (I.f < 0) {
      I.f = I.b = static_cast<int>(j);
      continue;
    }
    RAYROBUST_TRY(cn, compare(I.near[j], I.near[static_cast<std::size_t>(I.f)]));
    RAYROBUST_TRY(cf, compare(I.far[j], I.far[static_cast<std::size_t>(I.b)]));
    if (*cn > 0) I.f = static_cast<int>(j);
    if (*cf < 0) I.b = static_cast<int>(j);
  }
  return true;
}

// The rank (1, 2 or 3) of the normals of `slabs`; nullopt if N cannot tell.
template <class N>
std::optional<int> rank_of(const Lifted<N>& l, std::span<const std::size_t> slabs) {
  const std::size_t k = slabs.size();
  for (std::size_t a = 0; a < k; ++a)
    for (std::size_t b = a + 1; b < k; ++b)
      for (std::size_t c = b + 1; c < k; ++c) {
        const auto d = sign_of(N(dot(l.n[slabs[a]], cross(l.n[slabs[b]], l.n[slabs[c]]))));
        if (!d) return std::nullopt;
        if (*d != 0) return 3;
      }
  for (std::size_t a = 0; a < k; ++a)
    for (std::size_t b = a + 1; b < k; ++b) {
      const Vec3<N> c = cross(l.n[slabs[a]], l.n[slabs[b]]);
      for (std::size_t i = 0; i < 3; ++i) {
        const auto sc = sign_of(c[i]);
        if (!sc) return std::nullopt;
        if (*sc != 0) return 2;
      }
    }
  return 1;
}

// The margin's terms; each is false when N cannot settle its bucket.
template <class N>
struct Terms {
  const Lifted<N>& l;
  Margin m;

  // |num| / den for a ratio of at most 1 (a sum's magnitude over the sum of its terms'),
  // which is exactly 1 when every nonzero term has one sign (`aligned`): then an interval
  // about 1 cannot settle the bucket, but the signs do; below 1, an interval reaching past
  // it still gives bucket -1 from its lower end.
  static bool ratio(const N& num, const N& den, bool aligned, Margin& into, bool larger) {
    const auto take = [&](int bucket, double v) {
      larger ? into.max_with(bucket, v) : into.min_with(bucket, v);
      return true;
    };
    if (sign_of(num) == std::optional<int>(0)) return take(zero_margin_bucket, 0);
    if (aligned) return take(0, 1);
    const N a = magnitude(num);
    if (const auto bucket = bucket_of(a, den)) return take(*bucket, approx(a, den));
    if constexpr (std::is_same_v<N, Interval>) {
      const Interval r = a / den;
      if (finite(r) && r.inf() >= 0.5) return take(-1, r.inf());
    }
    return false;
  }
  // Whether every nonzero one of `first` and -sign * the terms x_k y_k has one sign; nullopt
  // if N cannot tell.
  static std::optional<bool> aligned(const N& first, int sign, const Vec3<N>& x, const Vec3<N>& y) {
    int seen = 0;
    const auto see = [&](std::optional<int> s) {
      if (!s) return false;
      if (*s != 0 && seen != 0 && *s != seen) seen = 2;
      if (*s != 0 && seen == 0) seen = *s;
      return true;
    };
    if (!see(sign_of(first))) return std::nullopt;
    for (std::size_t k = 0; k < 3; ++k) {
      const auto t = sign_of(N(x[k] * y[k]));
      if (!see(t ? std::optional<int>(-sign * *t) : std::nullopt)) return std::nullopt;
    }
    return seen != 2;
  }
  bool slack(std::size_t j, const N& c, Margin& into, bool larger = false) const {
    // c - q = c - sum n_k w_k, over |c| + sum |n_k w_k|.
    RAYROBUST_TRY(all, aligned(c, 1, l.n[j], l.w));
    return ratio(N(c - l.q[j]), N(magnitude(c) + l.q_sum[j]), *all, into, larger);
  }
  bool depth(std::size_t j, Margin& into, bool larger = false) const {
    Margin d;
    if (!slack(j, l.lo[j], d) || !slack(j, l.hi[j], d)) return false;
    larger ? into.max_with(d.bucket, d.value) : into.min_with(d.bucket, d.value);
    return true;
  }
  bool cond(std::size_t j, Margin& into, bool larger = false) const {
    // s = sum n_k u_k over sum |n_k u_k|.
    RAYROBUST_TRY(all, aligned(N(0), -1, l.n[j], l.u));
    return ratio(l.s[j], l.s_sum[j], *all, into, larger);
  }
  // slack of the plane a parameter comes from, and cond: min into m.
  bool plane(std::size_t j, int ss, bool near) {
    const N& c = (ss > 0) == near ? l.lo[j] : l.hi[j];
    return slack(j, c, m) && cond(j, m);
  }
  bool gap(const Param<N>& lo, const Param<N>& hi) {
    // |hi - lo| / (|lo| + |hi|) = |hi.num lo.den - lo.num hi.den| / (|lo.num| hi.den + |hi.num|
    // lo.den)
    // Aligned (gap 1) when lo and hi have opposite signs or one is 0.
    RAYROBUST_TRY(sl, sign_of(lo.num));
    RAYROBUST_TRY(sh, sign_of(hi.num));
    return ratio(N(hi.num * lo.den - lo.num * hi.den),
                 N(magnitude(lo.num) * hi.den + magnitude(hi.num) * lo.den), *sl * *sh <= 0, m,
                 false);
  }
};

void finish(SlabSetVerdict& out, Decision d, const Margin& m, double sign_of_margin) {
  out.decision = d;
  out.margin_bucket = m.bucket;
  out.margin = sign_of_margin * m.value;
}

// The decision procedure (first match, slab_set.hpp) on a non-degenerate case; false when
// N cannot settle it. `out` must be freshly constructed.
template <class N>
bool resolve(const Lifted<N>& l, SlabSetVerdict& out, Plan& plan) {
  Span<N> I;
  if (!span(l, I)) return false;
  Terms<N> terms{l, Margin{}};
  if (I.any_violated) {
    for (std::size_t j = 0; j < l.count; ++j)
      if (I.violated[j] && !terms.depth(j, terms.m, true)) return false;
    finish(out, Decision::miss, terms.m, -1);
    return true;
  }
  plan.found = true;
  plan.f = I.f;
  plan.b = I.b;
  const auto f = static_cast<std::size_t>(I.f), b = static_cast<std::size_t>(I.b);
  const Param<N>&lo = I.near[f], &hi = I.far[b];
  RAYROBUST_TRY(lo_sign, sign_of(lo.num));
  RAYROBUST_TRY(hi_sign, sign_of(hi.num));
  if (*hi_sign < 0) {
    if (!terms.plane(b, I.ss[b], false)) return false;
    finish(out, Decision::miss, terms.m, -1);
    return true;
  }
  RAYROBUST_TRY(lo_vs_hi, compare(lo, hi));
  if (*lo_vs_hi > 0) {
    if (!terms.gap(lo, hi) || !terms.plane(f, I.ss[f], true) || !terms.plane(b, I.ss[b], false))
      return false;
    finish(out, Decision::miss, terms.m, -1);
    return true;
  }
  if (*lo_sign <= 0 && (*lo_sign == 0 || *hi_sign == 0 || I.any_in_plane)) {
    plan.t = End::zero;
    if (*lo_sign == 0 && *hi_sign > 0 && !I.any_in_plane) plan.other = End::hi;
    out.decision = Decision::boundary;
    out.boundary = BoundaryKind::origin;
    return true;
  }
  if (*lo_vs_hi == 0) {
    std::array<std::size_t, max_slabs> through{};
    std::size_t k = 0;
    for (std::size_t j = 0; j < l.count; ++j) {
      bool on = I.in_plane[j];
      if (I.ss[j] != 0) {
        RAYROBUST_TRY(cn, compare(I.near[j], lo));
        RAYROBUST_TRY(cf, compare(I.far[j], lo));
        on = *cn == 0 || *cf == 0;
      }
      if (on) through[k++] = j;
    }
    RAYROBUST_TRY(rank, rank_of(l, std::span<const std::size_t>(through.data(), k)));
    out.decision = Decision::boundary;
    out.boundary = *rank == 3 ? BoundaryKind::vertex
                              : (*rank == 2 ? BoundaryKind::edge : BoundaryKind::degenerate);
    plan.t = End::lo;
    return true;
  }
  if (*lo_sign > 0) {
    if (!terms.gap(lo, hi) || !terms.plane(f, I.ss[f], true) || !terms.plane(b, I.ss[b], false))
      return false;
    for (std::size_t j = 0; j < l.count; ++j) {
      if (I.ss[j] == 0) {
        if (!terms.depth(j, terms.m)) return false;
        continue;
      }
      Margin larger;
      if (!terms.cond(j, larger, true) || !terms.depth(j, larger, true)) return false;
      terms.m.min_with(larger.bucket, larger.value);
    }
    out.entering = true;
    out.slab = I.f;
    plan.t = End::lo;
    plan.other = End::hi;
    finish(out, Decision::hit, terms.m, 1);
    return true;
  }
  for (std::size_t j = 0; j < l.count; ++j)  // the origin strictly inside
    if (!terms.depth(j, terms.m)) return false;
  out.slab = I.b;
  plan.t = End::hi;
  plan.other = End::lo;
  finish(out, Decision::hit, terms.m, 1);
  return true;
}

#undef RAYROBUST_TRY

// The exact parameter of slab j's near or far plane, on the ring or the rationals.
template <class N>
Param<N> exact_param(const geom::Ray<double>& ray, const SlabSet& set, std::size_t j, bool near) {
  const Vec3<N> n = lift<N>(set.normal[j]);
  const Vec3<N> w{N(N(ray.origin.x) - N(set.anchor.x)), N(N(ray.origin.y) - N(set.anchor.y)),
                  N(N(ray.origin.z) - N(set.anchor.z))};
  const N q = dot(n, w), s = dot(n, lift<N>(ray.direction));
  const bool positive = sign_of(s) > std::optional<int>(0);
  const N& c = positive == near ? N(set.lo[j]) : N(set.hi[j]);
  const N num = N(c - q);
  return positive ? Param<N>{num, s} : Param<N>{N(-num), N(-s)};
}

// Non-degenerate: u != 0, count > 0, no empty slab, normals of rank 3.
bool degenerate_input(const geom::Ray<double>& ray, const SlabSet& set) {
  const auto& u = ray.direction;
  if ((u.x == 0 && u.y == 0 && u.z == 0) || set.count == 0 || set.count > max_slabs) return true;
  for (std::size_t j = 0; j < set.count; ++j)
    if (set.lo[j] > set.hi[j]) return true;
  // Rank 3: some triple of normals has a nonzero determinant, settled by intervals when they
  // can, else by the rationals.
  std::array<std::size_t, max_slabs> all{};
  for (std::size_t j = 0; j < set.count; ++j) all[j] = j;
  const std::span<const std::size_t> slabs(all.data(), set.count);
  Lifted<Interval> li;
  std::optional<int> rank;
  {
    CGAL::Protect_FPU_rounding<true> protect;
    li.count = set.count;
    for (std::size_t j = 0; j < set.count; ++j) li.n[j] = lift<Interval>(set.normal[j]);
    rank = rank_of(li, slabs);
  }
  if (!rank) {
    Lifted<mpq_class> lq;
    lq.count = set.count;
    for (std::size_t j = 0; j < set.count; ++j) lq.n[j] = lift<mpq_class>(set.normal[j]);
    rank = rank_of(lq, slabs);
  }
  return *rank < 3;
}

}  // namespace

SlabSetVerdict judge_slab_set(const geom::Ray<double>& ray, const SlabSet& set,
                              const Request& request) {
  if (degenerate_input(ray, set)) return degenerate<SlabSetVerdict>(request);
  if (!request.exact_strings) {
    // Positions, anchor, direction and offsets scale together (the normals stay): the
    // parameters and every margin term are unchanged.
    std::array<double, 9 + 2 * max_slabs> xs{};
    const auto &o = ray.origin, &u = ray.direction, &a = set.anchor;
    std::size_t m = 0;
    for (const double x : {o.x, o.y, o.z, u.x, u.y, u.z, a.x, a.y, a.z}) xs[m++] = x;
    for (std::size_t j = 0; j < set.count; ++j) {
      xs[m++] = set.lo[j];
      xs[m++] = set.hi[j];
    }
    if (const int k = rescaling(std::span<const double>(xs.data(), m))) {
      SlabSet r = set;
      r.anchor = rescaled(a, k);
      for (std::size_t j = 0; j < set.count; ++j) {
        r.lo[j] = std::ldexp(set.lo[j], -k);
        r.hi[j] = std::ldexp(set.hi[j], -k);
      }
      return judge_slab_set({rescaled(o, k), rescaled(u, k)}, r, request);
    }
  }
  const auto fill = [&](SlabSetVerdict& v, const Plan& plan, const Lifted<Interval>* q) {
    Stage stage = Stage::interval;
    const auto round = [&](End e, double& d, float& fl, bool want_d, bool want_f) {
      if (e == End::none) return;
      if (e == End::zero) {
        d = 0.0;
        fl = 0.0f;
        return;
      }
      const bool near = e == End::lo;
      const auto j = static_cast<std::size_t>(near ? plan.f : plan.b);
      std::optional<Interval> enclosure;
      if (q) {
        CGAL::Protect_FPU_rounding<true> protect;
        const Param<Interval> p = exact_param<Interval>(ray, set, j, near);
        enclosure = Interval(p.num / p.den);
      }
      // On the ring, else the rationals (filter::round_quotient says which by `stage`).
      const auto exactly = [&]<class T>() -> T {
        const Param<Ring> r = exact_param<Ring>(ray, set, j, near);
        stage = std::max(stage, Stage::ring);
        return round_quotient<T>(r.num, r.den, stage);
      };
      round_end(enclosure, exactly, d, fl, want_d, want_f);
    };
    round(plan.t, v.t_double, v.t_float, request.t_double, request.t_float);
    round(plan.other, v.other_double, v.other_float, true, true);
    return stage;
  };
  return filtered_plan<SlabSetVerdict, Plan>(
      request, [&]<class N>() { return lifted<N>(ray, set); }, nullptr,
      [](const auto& l, SlabSetVerdict& v, Plan& plan) { return resolve(l, v, plan); }, fill,
      [&](SlabSetVerdict& v, const Lifted<mpq_class>&, const Plan& plan) {
        if (!plan.found) return;
        const auto exact = [&](std::size_t j, bool near) {
          const Param<mpq_class> p = exact_param<mpq_class>(ray, set, j, near);
          return mpq_class(p.num / p.den).get_str();
        };
        v.lo_exact = exact(static_cast<std::size_t>(plan.f), true);
        v.hi_exact = exact(static_cast<std::size_t>(plan.b), false);
      });
}

}  // namespace rayrobust::oracle
