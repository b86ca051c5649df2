// Ray-quadric kernels, for any scalar T (float and double are registered).
//
// Contract shared by every kernel here: the ray is {p + t u : t > 0} with u of any
// length; the surface is f(x) = 0 for the ten coefficients of geom::Quadric (the seed's
// slide 24). Substituting the ray gives a t^2 + b t + c = 0 with
//   a = f2(u)          (the quadratic part of f at u),
//   b = grad f(p) . u,
//   c = f(p).
// The result is the nearest root t > 0. Degenerate cases, exactly as a == 0 and b == 0
// come out of the arithmetic:
//   a == 0, b != 0: the equation is linear, t = -c / b (planes; a cone or paraboloid
//                   met along a direction in which its quadratic part vanishes);
//   a == b == 0:    f is constant along the ray: no root, unless c == 0, when the whole
//                   ray lies in the surface; then too the kernels answer miss (there is no
//                   single nearest point), and the oracle calls it a boundary case.
// A tangent ray hits at its double root if that is ahead; a root at t <= 0 is no hit
// (an origin on the surface hits the other root if it is ahead). Every comparison is
// written so that a NaN is a miss; a non-finite t is a miss (finite_or_miss). No
// epsilon is applied. The exact semantics are in oracle/quadric_verdict.hpp.
//
// Kernels:
//  - naive: the textbook roots (-b -+ sqrt(b^2 - 4ac)) / 2a, ordered by the sign of a.
//  - stable: the cancellation-free roots of W. H. Press et al., "Numerical Recipes",
//    3rd ed., 2007, sec. 5.6: q = -(b + sign(b) sqrt(disc)) / 2, roots q / a and c / q.
//
// Claims (at the end): both claim finite_output, generic_decisions, inside_origin and
// nearest_root; stable also claims degenerate_directions, which naive breaks.
//
// Known failure modes (measured, not claimed):
//  - c = f(p) is a sum of terms of magnitude S = |A| px^2 + ... + |K|: its absolute
//    error is about epsilon S, so an origin within a relative epsilon of the surface
//    (|c| / S below epsilon: far origins, origins on the surface) gets c of either sign.
//  - The discriminant b^2 - 4ac cancels for grazing rays, as for the sphere.
//  - When a is tiny against b^2 / c (a nearly degenerate direction), the textbook root
//    (-b + sqrt(disc)) / 2a of the small root cancels catastrophically: naive returns
//    garbage (or zero) for the near root; stable's c / q does not cancel. With a
//    computed as zero instead of tiny, both fall back to the linear root.
//  - Scale: b^2 and 4ac are fourth powers of the coordinates times squared
//    coefficients; they underflow or overflow long before the coordinates do. With
//    subnormal coefficients the products a, b, c keep only a few bits: both kernels
//    then give false hits at any margin (first campaign: 3% of extreme_scale).
// First campaign (seed 1, 20000 cases a class), certainty radius float / double:
// grazing 2^-20 / 2^-50, inside_origin 2^-24 / 2^-53, far_origin 2^-17 / 2^-47, for
// both kernels; degenerate: naive 12.5% / 8.7% wrong roots, stable never wrong.
#pragma once

#include <cmath>

#include "rayrobust/geom/quadric.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/kernels/claim.hpp"
#include "rayrobust/kernels/hit.hpp"

namespace rayrobust::kernels {

template <class T>
using QuadricHit = ParameterHit<T>;

// The nearest of two roots t_near <= t_far that lies ahead; a NaN near root is a miss.
template <class T>
constexpr QuadricHit<T> quadric_nearest_ahead(T t_near, T t_far) {
  if (t_near > T(0)) return finite_or_miss(QuadricHit<T>{true, t_near});
  if (t_near <= T(0) && t_far > T(0)) return finite_or_miss(QuadricHit<T>{true, t_far});
  return {};
}

// The same for two roots in either order.
template <class T>
constexpr QuadricHit<T> quadric_nearest_ahead_unordered(T x1, T x2) {
  return x1 <= x2 ? quadric_nearest_ahead(x1, x2) : quadric_nearest_ahead(x2, x1);
}

template <class T>
struct QuadricEquation {
  T a, b, c;
};

// a, b, c of the ray's equation. `b_sign_error` exists only for the deliberately wrong
// variant wrong::quadric_naive_b_sign.
template <class T, bool b_sign_error = false>
constexpr QuadricEquation<T> quadric_equation(const geom::Ray<T>& ray, const geom::Quadric<T>& q) {
  const geom::Vec3<T>& p = ray.origin;
  const geom::Vec3<T>& u = ray.direction;
  const T a = q.A * u.x * u.x + q.B * u.y * u.y + q.C * u.z * u.z + q.D * u.x * u.y +
              q.E * u.x * u.z + q.F * u.y * u.z;
  // grad f(p): one component per axis.
  const geom::Vec3<T> grad{T(2) * q.A * p.x + q.D * p.y + q.E * p.z + q.G,
                           T(2) * q.B * p.y + q.D * p.x + q.F * p.z + q.H,
                           T(2) * q.C * p.z + q.E * p.x + q.F * p.y + q.J};
  const T b = dot(grad, u);
  // f(p) in Horner-like form: each coordinate times what remains of its terms.
  const T c = p.x * (q.A * p.x + q.D * p.y + q.E * p.z + q.G) +
              p.y * (q.B * p.y + q.F * p.z + q.H) + p.z * (q.C * p.z + q.J) + q.K;
  return {a, b_sign_error ? -b : b, c};
}

// a == 0: the linear root -c / b, if b != 0. The wrong variants without it are
// wrong::quadric_naive_no_linear.
template <class T>
constexpr QuadricHit<T> quadric_linear_root(const QuadricEquation<T>& e) {
  if (e.b == T(0)) return {};  // f constant along the ray: no isolated root
  const T t = -e.c / e.b;
  if (!(t > T(0))) return {};
  return finite_or_miss(QuadricHit<T>{true, t});
}

template <class T>
constexpr QuadricHit<T> quadric_textbook_roots(const QuadricEquation<T>& e) {
  const T disc = e.b * e.b - T(4) * e.a * e.c;
  if (!(disc >= T(0))) return {};  // no real root (or NaN); 0 is a tangent
  using std::sqrt;
  const T s = sqrt(disc);
  const T two_a = T(2) * e.a;
  // (-b - s) / 2a is the smaller root when a > 0, the larger when a < 0.
  return quadric_nearest_ahead_unordered((-e.b - s) / two_a, (-e.b + s) / two_a);
}

template <class T>
constexpr QuadricHit<T> quadric_naive(const geom::Ray<T>& ray, const geom::Quadric<T>& quadric) {
  const QuadricEquation<T> e = quadric_equation(ray, quadric);
  if (e.a == T(0)) return quadric_linear_root(e);
  return quadric_textbook_roots(e);
}

// `far_root` exists only for the deliberately wrong variant wrong::quadric_stable_far_root.
template <class T, bool far_root = false>
constexpr QuadricHit<T> quadric_stable(const geom::Ray<T>& ray, const geom::Quadric<T>& quadric) {
  const QuadricEquation<T> e = quadric_equation(ray, quadric);
  if (e.a == T(0)) return quadric_linear_root(e);
  const T disc = e.b * e.b - T(4) * e.a * e.c;
  if (!(disc >= T(0))) return {};
  using std::sqrt;
  const T s = sqrt(disc);
  // b and sign(b) sqrt(disc) have the same sign: the sum never cancels.
  const T q = -(e.b + (e.b < T(0) ? -s : s)) / T(2);
  // q == 0 only if b == 0 and disc == 0, hence 4ac == 0 with a != 0: the double root
  // t = 0 (an origin on the surface, moving along it) is not ahead.
  if (q == T(0)) return {};
  if (far_root) return quadric_nearest_ahead(q / e.a, e.c / q);  // q / a taken as the smaller
  return quadric_nearest_ahead_unordered(q / e.a, e.c / q);
}

// Claims, checked by property tests, fuzz targets and every campaign. inside_origin
// reads here the quadric margin |c| / S (oracle/quadric_verdict.hpp), which for an
// origin inside an ellipsoid plays the part of the sphere's normalised depth.
// t_accuracy_running: both kernels' t bound is their running error bound
// (kernels/running_error.hpp), which takes up the cancellations above case by case.
inline constexpr Claim quadric_naive_claims[] = {
    claims::finite_output, claims::generic_decisions, claims::inside_origin,
    claims::nearest_root,  claims::t_positive,        claims::grid_decisions,
    claims::grid_values,   claims::grid_boundaries,   claims::t_accuracy_running};
inline constexpr Claim quadric_stable_claims[] = {
    claims::finite_output,     claims::generic_decisions,     claims::inside_origin,
    claims::nearest_root,      claims::degenerate_directions, claims::t_positive,
    claims::grid_decisions,    claims::grid_values,           claims::grid_boundaries,
    claims::t_accuracy_running};

}  // namespace rayrobust::kernels
