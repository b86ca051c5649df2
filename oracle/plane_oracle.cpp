// The primary ray-plane / line-plane oracle. One decision procedure, `resolve`, is
// written once over a number type N and run first on CGAL::Interval_nt (the filter);
// where an interval cannot settle a sign or a margin bucket the whole case is redone in
// exact GMP rationals (every double is one; s, g and the squares are sums of products).
// t* = g / s is rounded from its interval when both ends round alike, otherwise
// exactly. Contract in oracle/plane_verdict.hpp.
#include "oracle/plane_oracle.hpp"

#include <CGAL/Interval_nt.h>
#include <gmpxx.h>

#include <cmath>
#include <limits>
#include <optional>

#include "oracle/exact_rounding.hpp"
#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::oracle {
namespace {

using Interval = CGAL::Interval_nt<false>;
using geom::Vec3;

constexpr double nan_double = std::numeric_limits<double>::quiet_NaN();
constexpr float nan_float = std::numeric_limits<float>::quiet_NaN();

// --- The exact quantities (plane_verdict.hpp) -----------------------------------------
template <class N>
struct Quantities {
  N s, g;                 // u.n and d - p.n
  N s2_den, o2_den;       // |u|^2 |n|^2 and |p|^2 |n|^2 + d^2
};

template <class N>
Vec3<N> lift(const Vec3<double>& v) {
  return {N(v.x), N(v.y), N(v.z)};
}

template <class N>
Quantities<N> quantities(const geom::Ray<double>& ray, const geom::Plane<double>& plane) {
  const Vec3<N> p = lift<N>(ray.origin), u = lift<N>(ray.direction), n = lift<N>(plane.normal);
  const N d(plane.offset);
  const N nn = dot(n, n);
  return {dot(u, n), d - dot(p, n), dot(u, u) * nn, dot(p, p) * nn + d * d};
}

// --- What each number type can tell, or not ------------------------------------------
bool finite(const Interval& x) { return std::isfinite(x.inf()) && std::isfinite(x.sup()); }

std::optional<int> sign_of(const mpq_class& x) { return sgn(x); }
std::optional<int> sign_of(const Interval& x) {
  if (!finite(x)) return std::nullopt;
  if (x.inf() > 0) return 1;
  if (x.sup() < 0) return -1;
  if (x.inf() == 0 && x.sup() == 0) return 0;
  return std::nullopt;
}

// floor(log2 sqrt(num / den)) = floor(floor(log2(num / den)) / 2), for num, den > 0
// (exactly known to be). >> on a negative int is floor division by 2 (C++20).
std::optional<int> sqrt_bucket_of(const Interval& num, const Interval& den) {
  const Interval x = num / den;
  if (!finite(x) || !(x.inf() > 0)) return std::nullopt;
  const int lo = std::ilogb(x.inf()), hi = std::ilogb(x.sup());
  if (lo != hi) return std::nullopt;
  return lo >> 1;
}
std::optional<int> sqrt_bucket_of(const mpq_class& num, const mpq_class& den) {
  return floor_log2(mpq_class(num / den)) >> 1;
}

mpq_class square(const mpq_class& x) { return x * x; }
Interval square(const Interval& x) { return CGAL::square(x); }

// sqrt(num / den) for display (2^bucket where a double cannot show it).
double approx_sqrt(const Interval& num, const Interval& den, int bucket) {
  const Interval x = num / den;
  const double v = std::sqrt(0.5 * x.inf() + 0.5 * x.sup());
  return std::isfinite(v) && v > 0 ? v : std::ldexp(1.0, bucket);
}
double approx_sqrt(const mpq_class& num, const mpq_class& den, int bucket) {
  const double v = std::sqrt(mpq_class(num / den).get_d());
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

// Correct rounding from an enclosure: a double only from an exact point; a float when
// both ends round (to nearest) to the same float, and, for zero, its sign is known.
std::optional<double> as_double(const Interval& x) {
  if (!finite(x) || x.inf() != x.sup()) return std::nullopt;
  return x.inf() == 0 ? 0.0 : x.inf();
}
std::optional<float> as_float(const Interval& x) {
  if (!finite(x)) return std::nullopt;
  CGAL::Protect_FPU_rounding<true> nearest(CGAL_FE_TONEAREST);
  const float lo = static_cast<float>(x.inf()), hi = static_cast<float>(x.sup());
  if (lo != hi) return std::nullopt;
  if (lo != 0) return lo;
  if (x.inf() > 0 || (x.inf() == 0 && x.sup() == 0)) return 0.0f;
  if (x.sup() < 0) return -0.0f;
  return std::nullopt;
}

PlaneVerdict fresh() {
  PlaneVerdict v;
  v.t_double = nan_double;
  v.t_float = nan_float;
  return v;
}

}  // namespace

PlaneVerdict judge_plane(const geom::Ray<double>& ray, const geom::Plane<double>& plane,
                         PlaneSemantics semantics, const Request& request) {
  const auto zero = [](const Vec3<double>& v) { return v.x == 0 && v.y == 0 && v.z == 0; };
  if (zero(plane.normal) || zero(ray.direction)) {
    PlaneVerdict v = fresh();
    v.decision = Decision::boundary;
    v.boundary = BoundaryKind::degenerate;
    v.filter_decided = !request.exact_strings;  // no arithmetic at all
    return v;
  }

  if (!request.exact_strings) {
    PlaneVerdict v = fresh();
    TValue t = TValue::none;
    bool decided;
    std::optional<Interval> t_enclosure;
    {
      CGAL::Protect_FPU_rounding<true> protect;  // directed rounding for the intervals
      const auto q = quantities<Interval>(ray, plane);
      decided = resolve(q, semantics, v, t);
      if (decided && t == TValue::quotient) t_enclosure = q.g / q.s;
    }
    if (decided) {
      bool exact = false;
      if (t == TValue::zero) {
        if (request.t_double) v.t_double = 0.0;
        if (request.t_float) v.t_float = 0.0f;
      } else if (t_enclosure) {
        std::optional<mpq_class> value;
        const auto exact_t = [&]() -> const mpq_class& {
          if (!value) {
            const auto q = quantities<mpq_class>(ray, plane);
            value = mpq_class(q.g / q.s);
            exact = true;
          }
          return *value;
        };
        if (request.t_double) {
          const auto d = as_double(*t_enclosure);
          v.t_double = d ? *d : round_to_double(exact_t());
        }
        if (request.t_float) {
          const auto f = as_float(*t_enclosure);
          v.t_float = f ? *f : round_to_float(exact_t());
        }
      }
      v.filter_decided = !exact;
      return v;
    }
  }

  PlaneVerdict v = fresh();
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
  return v;
}

}  // namespace rayrobust::oracle
