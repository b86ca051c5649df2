// The primary ray-plane / line-plane oracle. One decision procedure, `resolve`, is
// written once over a number type N and run first on CGAL::Interval_nt (the filter);
// where an interval cannot settle a sign or a margin bucket the whole case is redone in
// exact GMP rationals (every double is one; s, g and the squares are sums of products).
// t* = g / s is rounded from its interval when both ends round alike, otherwise
// exactly. Contract in oracle/plane_verdict.hpp.
#include "oracle/plane_oracle.hpp"

#include <gmpxx.h>

#include <cmath>
#include <optional>

#include "oracle/exact_rounding.hpp"
#include "oracle/filter.hpp"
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

  const auto on_intervals = [&](PlaneVerdict& v) -> std::optional<bool> {
    TValue t = TValue::none;
    std::optional<Interval> t_enclosure;
    {
      CGAL::Protect_FPU_rounding<true> protect;  // directed rounding for the intervals
      const auto q = quantities<Interval>(ray, plane);
      if (!resolve(q, semantics, v, t)) return std::nullopt;
      if (t == TValue::quotient) t_enclosure = q.g / q.s;
    }
    if (t == TValue::zero) {
      if (request.t_double) v.t_double = 0.0;
      if (request.t_float) v.t_float = 0.0f;
      return false;
    }
    if (!t_enclosure) return false;
    std::optional<mpq_class> value;
    const auto exact_t = [&]() -> const mpq_class& {
      if (!value) {
        const auto q = quantities<mpq_class>(ray, plane);
        value = mpq_class(q.g / q.s);
      }
      return *value;
    };
    if (request.t_double)
      v.t_double = rounded_from<double>(t_enclosure, [&] { return round_to_double(exact_t()); });
    if (request.t_float)
      v.t_float = rounded_from<float>(t_enclosure, [&] { return round_to_float(exact_t()); });
    return value.has_value();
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
  return filtered<PlaneVerdict>(request, on_intervals, exactly);
}

}  // namespace rayrobust::oracle
