// The primary ray-box oracle. One decision procedure, `resolve`, is written once over a
// number type N and run first on CGAL::Interval_nt (the filter); where an interval
// cannot settle a comparison of two slab parameters or a margin bucket, the whole case
// is redone on GMP rationals (mpq_class), which settle everything. The signs of u_k and
// of c - p_k (c a slab plane) are read from the doubles: comparing two doubles is exact.
// t is rounded from its interval when that settles it, otherwise exactly from the
// rational parameter. Contract in oracle/aabb_verdict.hpp; the slabs are the convex
// oracle's half-space pairs (oracle/convex_oracle.cpp), specialised to the axes.
#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <optional>
#include <utility>

#include "oracle/aabb_verdict.hpp"
#include "oracle/exact_rounding.hpp"
#include "oracle/filter.hpp"

namespace rayrobust::oracle {
namespace {

using namespace filter;

int sign(double x) { return (x > 0) - (x < 0); }

// The case's exact signs, and its slab planes per axis: `near_plane[k]` is L_k when
// u_k > 0 and H_k when u_k < 0, `far_plane[k]` the other one.
struct Signs {
  std::array<int, 3> u{};
  std::array<double, 3> near_plane{}, far_plane{};
  std::array<int, 3> near_sign{}, far_sign{};  // signs of near_k and far_k (u_k != 0)
  std::array<bool, 3> violated{}, in_plane{};  // u_k == 0: p_k outside [L_k, H_k], on a plane
};

Signs signs_of(const geom::Ray<double>& ray, const geom::Aabb<double>& box) {
  Signs s;
  for (std::size_t k = 0; k < 3; ++k) {
    const double p = ray.origin[k], lo = box.lo[k], hi = box.hi[k];
    s.u[k] = sign(ray.direction[k]);
    if (s.u[k] == 0) {
      s.violated[k] = p < lo || p > hi;
      s.in_plane[k] = p == lo || p == hi;
      continue;
    }
    s.near_plane[k] = s.u[k] > 0 ? lo : hi;
    s.far_plane[k] = s.u[k] > 0 ? hi : lo;
    s.near_sign[k] = sign(s.near_plane[k] - p) * s.u[k];  // the sign of a rounded
    s.far_sign[k] = sign(s.far_plane[k] - p) * s.u[k];    // difference is exact
  }
  return s;
}

// The slab parameter (c - p_k) / u_k of the plane x_k = c, in N.
template <class N>
N parameter(double c, double p, double u) {
  return N(N(N(c) - N(p)) / N(u));
}

// The near and far slab parameters of each axis with u_k != 0, and the origin.
template <class N>
struct Slabs {
  std::array<N, 3> near, far;
  geom::Vec3<double> p;
};

template <class N>
Slabs<N> slabs_of(const geom::Ray<double>& ray, const Signs& s) {
  Slabs<N> q;
  q.p = ray.origin;
  for (std::size_t k = 0; k < 3; ++k) {
    if (s.u[k] == 0) continue;
    q.near[k] = parameter<N>(s.near_plane[k], ray.origin[k], ray.direction[k]);
    q.far[k] = parameter<N>(s.far_plane[k], ray.origin[k], ray.direction[k]);
  }
  return q;
}

// slack(c, k) folded into m by `take` (min_with or max_with); false if N cannot tell.
template <class N, class Take>
bool slack(const Slabs<N>& q, double c, std::size_t k, Take&& take) {
  if (c == q.p[k]) {
    take(zero_margin_bucket, 0.0);
    return true;
  }
  const N num = magnitude(N(N(c) - N(q.p[k]))), den = magnitude(N(c)) + magnitude(N(q.p[k]));
  const auto b = bucket_of(num, den);
  if (!b) return false;
  take(*b, approx(num, den));
  return true;
}
template <class N>
bool depth(const Slabs<N>& q, const geom::Aabb<double>& box, std::size_t k, Margin& m) {
  Margin d;
  const auto take = [&](int b, double v) { d.min_with(b, v); };
  if (!slack(q, box.lo[k], k, take) || !slack(q, box.hi[k], k, take)) return false;
  m.min_with(d.bucket, d.value);
  return true;
}

enum class End { none, zero, lo, hi };
struct Plan {
  End t = End::none, other = End::none;
  std::size_t f = 0, b = 0;
  bool found = false;  // f and b are known: no parallel axis is violated
};

#define RAYROBUST_TRY(var, expr) \
  const auto var = (expr);       \
  if (!var) return false

// The axes f and b attaining lo and hi (the smallest on ties); false if N cannot tell.
template <class N>
bool extremes(const Slabs<N>& q, const Signs& s, Plan& plan) {
  bool first = true;
  for (std::size_t k = 0; k < 3; ++k) {
    if (s.u[k] == 0) continue;
    if (first) {
      plan.f = plan.b = k;
      first = false;
      continue;
    }
    RAYROBUST_TRY(cn, sign_of(N(q.near[k] - q.near[plan.f])));
    RAYROBUST_TRY(cf, sign_of(N(q.far[k] - q.far[plan.b])));
    if (*cn > 0) plan.f = k;
    if (*cf < 0) plan.b = k;
  }
  plan.found = true;
  return true;
}

// lo == hi: how many axes' planes the touching point p + lo u lies on.
template <class N>
std::optional<int> planes_through(const Slabs<N>& q, const Signs& s, const Plan& plan) {
  int count = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    if (s.u[k] == 0) {
      count += s.in_plane[k];
      continue;
    }
    const auto cn = sign_of(N(q.near[k] - q.near[plan.f]));
    const auto cf = sign_of(N(q.far[k] - q.near[plan.f]));
    if (!cn || !cf) return std::nullopt;
    count += *cn == 0 || *cf == 0;
  }
  return count;
}

// The decision procedure (first match, aabb_verdict.hpp) for u != 0 on a non-empty box;
// false when N cannot settle it. `out` must be freshly constructed.
template <class N>
bool resolve(const Slabs<N>& q, const Signs& s, const geom::Aabb<double>& box, AabbVerdict& out,
             Plan& plan) {
  Margin m;
  const auto finish = [&](Decision d, double sign_of_margin) {
    out.decision = d;
    out.margin_bucket = m.bucket;
    out.margin = sign_of_margin * m.value;
    return true;
  };
  const auto min_with = [&](int b, double v) { m.min_with(b, v); };
  if (s.violated[0] || s.violated[1] || s.violated[2]) {
    for (std::size_t k = 0; k < 3; ++k) {
      Margin d;
      if (s.violated[k] && !depth(q, box, k, d)) return false;
      if (s.violated[k]) m.max_with(d.bucket, d.value);
    }
    return finish(Decision::miss, -1);
  }
  if (!extremes(q, s, plan)) return false;
  const N &lo = q.near[plan.f], &hi = q.far[plan.b];
  const int lo_sign = s.near_sign[plan.f], hi_sign = s.far_sign[plan.b];
  const auto gap = [&] {
    const N num = magnitude(N(hi - lo)), den = magnitude(lo) + magnitude(hi);
    const auto b = bucket_of(num, den);
    if (b) m.min_with(*b, approx(num, den));
    return b.has_value();
  };
  if (hi_sign < 0) {
    if (!slack(q, s.far_plane[plan.b], plan.b, min_with)) return false;
    return finish(Decision::miss, -1);
  }
  RAYROBUST_TRY(lo_vs_hi, sign_of(N(lo - hi)));
  if (*lo_vs_hi > 0) return gap() && finish(Decision::miss, -1);
  const bool in_plane = s.in_plane[0] || s.in_plane[1] || s.in_plane[2];
  if (lo_sign <= 0 && (lo_sign == 0 || hi_sign == 0 || in_plane)) {
    plan.t = End::zero;
    // The origin on the surface, heading in: the ray leaves at hi (the other end).
    if (lo_sign == 0 && hi_sign > 0 && !in_plane) plan.other = End::hi;
    out.boundary = BoundaryKind::origin;
    return finish(Decision::boundary, 0);
  }
  if (*lo_vs_hi == 0) {
    RAYROBUST_TRY(planes, planes_through(q, s, plan));
    out.boundary = *planes >= 3 ? BoundaryKind::vertex
                                : (*planes == 2 ? BoundaryKind::edge : BoundaryKind::degenerate);
    plan.t = End::lo;
    return finish(Decision::boundary, 0);
  }
  if (lo_sign > 0) {
    if (!gap() || !slack(q, s.near_plane[plan.f], plan.f, min_with) ||
        !slack(q, s.far_plane[plan.b], plan.b, min_with))
      return false;
    for (std::size_t k = 0; k < 3; ++k)
      if (s.u[k] == 0 && !depth(q, box, k, m)) return false;
    out.entering = true;
    out.axis = static_cast<int>(plan.f);
    plan.t = End::lo;
    plan.other = End::hi;
    return finish(Decision::hit, 1);
  }
  for (std::size_t k = 0; k < 3; ++k)  // the origin is strictly inside
    if (!depth(q, box, k, m)) return false;
  out.axis = static_cast<int>(plan.b);
  plan.t = End::hi;
  plan.other = End::lo;
  return finish(Decision::hit, 1);
}

#undef RAYROBUST_TRY

}  // namespace

AabbVerdict judge_aabb(const geom::Ray<double>& ray, const geom::Aabb<double>& box,
                       const Request& request) {
  const auto& u = ray.direction;
  const bool empty = box.lo.x > box.hi.x || box.lo.y > box.hi.y || box.lo.z > box.hi.z;
  if ((u.x == 0 && u.y == 0 && u.z == 0) || empty) return degenerate<AabbVerdict>(request);
  const Signs s = signs_of(ray, box);
  const auto plane_of = [&](End e, const Plan& plan) {
    return e == End::lo ? std::pair{s.near_plane[plan.f], plan.f}
                        : std::pair{s.far_plane[plan.b], plan.b};
  };
  // Rounds the value `e` stands for: from its interval when that settles it, else on the
  // ring, else (a subnormal or huge parameter) on the rationals; returns the last stage used.
  const auto fill = [&](AabbVerdict& v, const Plan& plan, const Slabs<Interval>* q) {
    Stage stage = Stage::interval;
    const auto round = [&](End e, double& d, float& fl, bool want_d, bool want_f) {
      if (e == End::none) return;
      if (e == End::zero) {
        d = 0.0;
        fl = 0.0f;
        return;
      }
      // Not a structured binding: clang 14 (the fuzz preset) cannot capture one in a lambda.
      const auto plane = plane_of(e, plan);
      const auto& c = plane.first;
      const auto k = plane.second;
      std::optional<Interval> enclosure;
      if (q) enclosure = e == End::lo ? q->near[k] : q->far[k];
      const auto exactly = [&]<class T>() {
        if (const std::optional<T> r =
                rounded_quotient<T>(Ring(c) - Ring(ray.origin[k]), Ring(u[k]))) {
          stage = std::max(stage, Stage::ring);
          return *r;
        }
        stage = Stage::rational;
        const mpq_class x = parameter<mpq_class>(c, ray.origin[k], u[k]);
        if constexpr (std::is_same_v<T, float>) {
          return round_to_float(x);
        } else {
          return round_to_double(x);
        }
      };
      round_end(enclosure, exactly, d, fl, want_d, want_f);
    };
    round(plan.t, v.t_double, v.t_float, request.t_double, request.t_float);
    round(plan.other, v.other_double, v.other_float, true, true);
    return stage;
  };
  return filtered_plan<AabbVerdict, Plan>(
      request, [&]<class N>() { return slabs_of<N>(ray, s); }, nullptr,
      [&](const auto& q, AabbVerdict& v, Plan& plan) { return resolve(q, s, box, v, plan); }, fill,
      [](AabbVerdict& v, const Slabs<mpq_class>& q, const Plan& plan) {
        if (!plan.found) return;
        v.lo_exact = q.near[plan.f].get_str();
        v.hi_exact = q.far[plan.b].get_str();
      });
}

}  // namespace rayrobust::oracle
