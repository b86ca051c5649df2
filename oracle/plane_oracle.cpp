// The primary ray-plane / line-plane oracle. One decision procedure, `resolve`, is
// written once over a number type N and run in three stages (filter.hpp): on
// CGAL::Interval_nt (the filter); where an interval cannot settle a sign or a margin
// bucket, on s, g and the squares computed exactly on the ring (CGAL::Mpzf: sums of
// products of the inputs) and enclosed an ulp wide; and only where those leave it open, in
// exact GMP rationals. t* = g / s is rounded from its interval when both ends round alike,
// else on the fixed-point ring (fixed_ring.hpp: the quick test in long double, then exact
// remainders), else on Mpzf, else (subnormal or huge) on the rationals. Contract in
// oracle/plane_verdict.hpp.
#include "oracle/plane_oracle.hpp"

#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <type_traits>

#include "oracle/exact_rounding.hpp"
#include "oracle/filter.hpp"
#include "oracle/fixed_ring.hpp"
#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::oracle {
namespace {

using namespace filter;
using geom::Vec3;

// --- The exact quantities (plane_verdict.hpp) -----------------------------------------
template <class N>
struct Quantities {
  N s, g;            // u.n and d - p.n
  N s2_den, o2_den;  // |u|^2 |n|^2 and |p|^2 |n|^2 + d^2
};

template <class N>
Quantities<N> quantities(const geom::Ray<double>& ray, const geom::Plane<double>& plane) {
  const Vec3<N> p = lift<N>(ray.origin), u = lift<N>(ray.direction), n = lift<N>(plane.normal);
  const N d(plane.offset);
  const N nn = dot(n, n);
  return {dot(u, n), d - dot(p, n), dot(u, u) * nn, dot(p, p) * nn + d * d};
}

mpq_class square(const mpq_class& x) { return x * x; }
Interval square(const Interval& x) { return CGAL::square(x); }

// sqrt(num / den) for display (2^bucket where a double cannot show it).
template <class N>
double approx_sqrt(const N& num, const N& den, int bucket) {
  const double v = std::sqrt(approx(num, den));
  return std::isfinite(v) && v > 0 ? v : std::ldexp(1.0, bucket);
}

// Which value t is.
enum class TValue { none, zero, quotient };

// The decision procedure (first match, plane_verdict.hpp) for a non-degenerate case;
// false when N cannot settle it. `out` must be freshly constructed.
template <class N>
bool resolve(const Quantities<N>& q, PlaneSemantics semantics, PlaneVerdict& out, TValue& t) {
  const auto s_sign = sign_of(q.s), g_sign = sign_of(q.g);
  if (!s_sign || !g_sign) return false;
  t = TValue::none;
  if (*s_sign == 0) {
    if (*g_sign == 0) {
      out.decision = Decision::boundary;
      out.boundary = BoundaryKind::coplanar;
      return true;
    }
    const N g2 = square(q.g);
    const auto b = sqrt_bucket_of(g2, q.o2_den);
    if (!b) return false;
    out.decision = Decision::miss;
    out.margin_bucket = *b;
    out.margin = -approx_sqrt(g2, q.o2_den, *b);
    return true;
  }
  const N s2 = square(q.s);
  const auto bs = sqrt_bucket_of(s2, q.s2_den);
  if (!bs) return false;
  if (semantics == PlaneSemantics::line) {
    out.decision = Decision::hit;
    out.margin_bucket = *bs;
    out.margin = approx_sqrt(s2, q.s2_den, *bs);
    t = TValue::quotient;
    return true;
  }
  if (*g_sign == 0) {
    out.decision = Decision::boundary;
    out.boundary = BoundaryKind::origin;
    t = TValue::zero;
    return true;
  }
  const N g2 = square(q.g);
  const auto bo = sqrt_bucket_of(g2, q.o2_den);
  if (!bo) return false;
  const bool ahead = *g_sign == *s_sign;
  out.decision = ahead ? Decision::hit : Decision::miss;
  // floor(log2) is monotone: the bucket of min(S, O) is the smaller bucket.
  out.margin_bucket = std::min(*bs, *bo);
  const double m = std::min(approx_sqrt(s2, q.s2_den, *bs), approx_sqrt(g2, q.o2_den, *bo));
  out.margin = ahead ? m : -m;
  if (ahead) t = TValue::quotient;
  return true;
}

}  // namespace

PlaneVerdict judge_plane(const geom::Ray<double>& ray, const geom::Plane<double>& plane,
                         PlaneSemantics semantics, const Request& request) {
  const auto zero = [](const Vec3<double>& v) { return v.x == 0 && v.y == 0 && v.z == 0; };
  if (zero(plane.normal) || zero(ray.direction)) return degenerate<PlaneVerdict>(request);
  if (!request.exact_strings) {
    // The positions, u and the offset (the normal stays): t, S and O unchanged.
    const auto &o = ray.origin, &u = ray.direction;
    if (const int k = rescaling({o.x, o.y, o.z, u.x, u.y, u.z, plane.offset}))
      return judge_plane({rescaled(o, k), rescaled(u, k)},
                         {plane.normal, std::ldexp(plane.offset, -k)}, semantics, request);
  }

  // t = g / s correctly rounded: from its enclosure when that settles it, else on the
  // fixed-point ring (where the inputs fit), on Mpzf, and for a subnormal or huge t on the
  // rationals. Returns the last stage used, at least `stage`.
  const auto round_t = [&](PlaneVerdict& v, TValue t, const std::optional<Interval>& enclosure,
                           Stage stage) {
    if (t == TValue::zero) {
      if (request.t_double) v.t_double = 0.0;
      if (request.t_float) v.t_float = 0.0f;
    }
    if (t != TValue::quotient) return stage;
    const auto exactly = [&]<class T>() -> T {
      fixed::Scale scale;
      for (const auto* x : {&ray.origin, &ray.direction, &plane.normal})
        for (std::size_t i = 0; i < 3; ++i) scale.add((*x)[i]);
      scale.add(plane.offset);
      scale.add(1.0);  // d is of degree 1, p.n of 2: d 1 on the scale of p.n (E <= 0 now)
      if (scale.fits()) {
        const auto n = scale.lift(plane.normal);
        if (const std::optional<T> r = fixed::rounded_quotient<T>(
                fixed::to_int(scale.lift(plane.offset) * scale.lift(1.0) -
                              fixed::dot(scale.lift(ray.origin), n)),
                fixed::to_int(fixed::dot(scale.lift(ray.direction), n)))) {
          stage = std::max(stage, Stage::ring);
          return *r;
        }
      }
      const auto q = quantities<Ring>(ray, plane);
      if (const std::optional<T> r = rounded_quotient<T>(q.g, q.s)) {
        stage = std::max(stage, Stage::ring);
        return *r;
      }
      stage = Stage::rational;
      const mpq_class value = mpq_class(q.g) / mpq_class(q.s);
      if constexpr (std::is_same_v<T, float>) {
        return round_to_float(value);
      } else {
        return round_to_double(value);
      }
    };
    if (request.t_double)
      v.t_double =
          rounded_from<double>(enclosure, [&] { return exactly.template operator()<double>(); });
    if (request.t_float)
      v.t_float =
          rounded_from<float>(enclosure, [&] { return exactly.template operator()<float>(); });
    return stage;
  };
  // Decides on the intervals q and rounds t.
  const auto decide = [&](PlaneVerdict& v, const Quantities<Interval>& q,
                          Stage stage) -> std::optional<Stage> {
    TValue t = TValue::none;
    std::optional<Interval> t_enclosure;
    {
      CGAL::Protect_FPU_rounding<true> protect;  // directed rounding for the intervals
      if (!resolve(q, semantics, v, t)) return std::nullopt;
      if (t == TValue::quotient) t_enclosure = q.g / q.s;
    }
    return round_t(v, t, t_enclosure, stage);
  };

  const auto on_intervals = [&](PlaneVerdict& v) -> std::optional<Stage> {
    Quantities<Interval> q;
    {
      CGAL::Protect_FPU_rounding<true> protect;
      q = quantities<Interval>(ray, plane);
    }
    return decide(v, q, Stage::interval);
  };
  // The quantities exact on the ring, enclosed an ulp wide (rounding to nearest).
  const auto on_ring = [&](PlaneVerdict& v) -> std::optional<Stage> {
    const auto r = quantities<Ring>(ray, plane);
    return decide(v, {enclosure(r.s), enclosure(r.g), enclosure(r.s2_den), enclosure(r.o2_den)},
                  Stage::ring);
  };

  const auto exactly = [&](PlaneVerdict& v) {
    TValue t = TValue::none;
    const auto q = quantities<mpq_class>(ray, plane);
    resolve(q, semantics, v, t);
    if (t == TValue::zero) {
      if (request.t_double) v.t_double = 0.0;
      if (request.t_float) v.t_float = 0.0f;
    } else if (t == TValue::quotient) {
      const mpq_class value = q.g / q.s;
      if (request.t_double) v.t_double = round_to_double(value);
      if (request.t_float) v.t_float = round_to_float(value);
    }
    if (request.exact_strings && sgn(q.s) != 0) v.t_exact = mpq_class(q.g / q.s).get_str();
  };
  return filtered<PlaneVerdict>(request, on_intervals, on_ring, exactly);
}

}  // namespace rayrobust::oracle
