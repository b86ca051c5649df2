// Ray-bounding-sphere reject tests, for any scalar T (float and double are registered).
//
// Contract: the ray is {p + t u : t >= 0}, u of any length; the volume is the closed ball
// {x : |x - c| <= r} (geom::Sphere read as its ball; a negative r acts as |r|, a zero r is
// the point c). The question is whether the ray meets the ball: an origin inside or on the
// ball is a meet (culling must not lose it), as is a ray tangent to it ahead; a tangent
// behind the origin is not. A reject test computes no t: a hit's t is 0, and the family's
// spec judges the decision alone. The exact semantics every kernel is judged by are in
// oracle/bsphere_verdict.hpp.
//
// With f = p - c, F = f.f, R = r^2, K = F - R (the origin's power: > 0 outside),
// H = f.u and A = u.u, the ray misses the ball exactly when
//   K > 0 and (H >= 0 or H^2 < A K),
// (the origin outside, and the centre behind it or the line farther than r from c:
// H^2 - A K is the quadratic's discriminant over 4, and A K - H^2 = |f x u|^2 - A R by
// Lagrange's identity). No square root is taken.
//
// Kernels:
//  - discriminant: C. Ericson, "Real-Time Collision Detection", 2005, sec. 5.3.2,
//    TestRaySphere (reject when c > 0 and b > 0, then when b^2 - c < 0), written for a u of
//    any length: the discriminant compared as A K - H^2 > 0, whose rounded sign is that of
//    fl(A K) - fl(H^2) (a rounded difference is zero only for equal operands). It takes
//    Bounds: `conservative` widens every test by its derived error bound (below).
//  - projected: the distance from c to the line through the projected point,
//    v = f - (H / A) u, as in pbrt-v4's Sphere::BasicIntersect (M. Pharr, W. Jakob,
//    G. Humphreys, "Physically Based Rendering", 4th ed., 2023, sec. 6.8.1, after Hearn and
//    Baker), squared instead of its (r + |v|)(r - |v|): rejects when v.v > R. The
//    projection's rounding is relative to |f|, not to the discriminant: it cancels when the
//    origin is far (|f| >> r).
//  - cross: the distance through Lagrange's identity, |f x u|^2 > R A (the point-line
//    distance |f x u| / |u|): no cancellation between H^2 and A K, but each component of
//    f x u is a difference of products, which cancels for nearly parallel f and u (a ray
//    aimed at the centre from far away).
//  - robust: discriminant with Bounds::conservative on: claims conservative.
//
// Why conservative holds (kernels::bsphere_error_bounds, Higham's standard model: every
// operation rounds by at most the unit roundoff u, no underflow or overflow; gamma(n) =
// n u / (1 - n u)): the kernel rejects only where each exact test it relies on is certain,
//   K^ > e_K, and H^ >= e_H or Q^ > e_Q,   Q = A K - H^2,
// with e_K, e_H and e_Q bounds on the errors of the computed K^, H^ and Q^. A reject then
// implies the exact K > 0 and (H >= 0 or Q > 0): a miss. The bounds are evaluated from
// the computed values, their own roundings included. What a false hit costs: a ray whose
// |Q| is below about 25 u A (F + R) is kept (far origins: F >> R, many kept).
//
// Claims (at the end): generic_decisions, inside_origin and grid_decisions for every
// kernel (the grid class's exactness argument: verify/families/bsphere_generators.cpp);
// conservative for robust. Not claimed: finite_output, t_positive, t_accuracy,
// nearest_root (no t); conservative for the plain forms (measured: grazing tangents and
// origins on the surface are lost to rounding), nor on extreme_scale and near_overflow for
// robust (products underflow or overflow there, outside the standard model: an overflowed
// test compares false and keeps the ray, an underflowed one may not).
//
// Known failure modes (measured, not claimed):
//  - F, A K or H^2 overflow: inf > x and NaN comparisons are false, so an overflowed test
//    does not reject: a false hit, never a lost ray, except where K^ is finite and
//    positive and H^ >= 0 (a real reject).
//  - Subnormal coordinates: f.f underflows to 0 and an origin outside looks inside (a
//    false hit), or R underflows to 0 and a ball of subnormal radius is a point.
#pragma once

#include <cmath>

#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/sphere.hpp"
#include "rayrobust/kernels/bounds.hpp"
#include "rayrobust/kernels/claim.hpp"
#include "rayrobust/kernels/hit.hpp"

namespace rayrobust::kernels {

// A reject test's answer: whether the ray meets the ball (t is always 0: none is computed).
template <class T>
using BsphereHit = ParameterHit<T>;

// The single defects of the deliberately wrong variants, each of a kind found in real
// code; `none` for the correct kernel. The registry (bsphere_variants.hpp) names the claim
// the verifier must find broken for each.
enum class BsphereDefect {
  none,
  // The origin-inside test forgotten (reject when H >= 0 or Q > 0, as for a ray that
  // starts outside): a ray leaving the ball from inside is culled. Breaks inside_origin.
  no_inside_test,
  // The discriminant compared strictly the wrong way (reject when Q >= 0): a ray exactly
  // tangent to the ball is culled. Breaks grid_decisions (the grid's exact tangents).
  strict_tangent,
};

// The error bounds of discriminant's computed K, H and Q as multiples of what the kernel
// has at hand (the derivation is in the header above and beside each term; n the number
// of roundings each gamma covers, with the bound's own roundings):
//  - K^ = fl(F^ - R^): F^ = fl(f^.f^) with f^_i = f_i (1 + d_i) errs by gamma(5) F (nonnegative
//    terms), R^ by u R, the difference by u |F^ - R^|: |K^ - K| <= gamma(6) (F + R), and
//    F + R <= (F^ + R^) / (1 - gamma(5)); with the two roundings of e_K itself, gamma(8).
//  - H^ = fl(f^.u): |H^ - H| <= gamma(4) G, G = sum |f_i u_i| <= S / ((1 - u)(1 - gamma(3))),
//    S = fl(|f^|.|u|); with e_H's rounding, gamma(6).
//  - Q^ = fl(fl(A^ K^) - fl(H^ H^)): A^ errs by gamma(3) A, so fl(A^ K^) by
//    gamma(10) A (F + R); fl(H^ H^) by (2 gamma(4) + gamma(4)^2)(1 + u) G^2 + u G^2 <= gamma(10) A
//    F (G^2 <= A F, Cauchy-Schwarz); the difference rounds by u |Q^| <= u (2 + gamma(20)) A (F +
//    R): |Q^ - Q| <= gamma(23) A (F + R); with A (F + R) <= A^ (F^ + R^) / ((1 - gamma(3))(1 -
//    gamma(5))) and e_Q's three roundings, gamma(25).
template <fp::Scalar T>
struct BsphereErrorBounds {
  T k = fp::gamma<T>(8), h = fp::gamma<T>(6), q = fp::gamma<T>(25);
};
template <fp::Scalar T>
constexpr BsphereErrorBounds<T> bsphere_error_bounds() {
  return {};
}

// ---------------------------------------------------------------------------
// Bounds (kernels/bounds.hpp) change decisions only:
//  - conservative: each test compares against its error bound (bsphere_error_bounds)
//    instead of 0, so that a reject is certain;
//  - t_min, edge: not read (a reject test has no t; the ball has no edges).
// With Bounds{} the bounds are 0, and the comparisons against them are the exact
// contract's, bit for bit.
// discriminant's computed quantities, K^ = fl(F^ - R^), H^ = fl(f.u) and
// Q^ = fl(fl(A^ K^) - fl(H^ H^)), and, with `bounded`, their error bounds e_K, e_H and e_Q
// (0 otherwise): kept apart so that a test can check the bounds against the exact values.
template <class T>
struct BsphereQuantities {
  T k, h, q;
  T e_k = 0, e_h = 0, e_q = 0;
};
template <class T>
constexpr BsphereQuantities<T> bsphere_quantities(const geom::Ray<T>& ray,
                                                  const geom::Sphere<T>& ball, bool bounded) {
  const geom::Vec3<T> f = ray.origin - ball.centre;
  const geom::Vec3<T>& u = ray.direction;
  const T ff = dot(f, f), rr = ball.radius * ball.radius, a = dot(u, u);
  BsphereQuantities<T> out;
  out.k = ff - rr;  // exact sign: zero only for ff == rr
  out.h = dot(f, u);
  out.q = a * out.k - out.h * out.h;  // A K - H^2, its sign that of fl(A K) - fl(H^2)
  if (bounded) {
    using std::abs;
    constexpr auto g = bsphere_error_bounds<T>();
    const T size = ff + rr;
    out.e_k = g.k * size;
    out.e_h = g.h * dot(geom::Vec3<T>{abs(f.x), abs(f.y), abs(f.z)},
                        geom::Vec3<T>{abs(u.x), abs(u.y), abs(u.z)});
    out.e_q = g.q * (a * size);
  }
  return out;
}

template <class T, BsphereDefect defect = BsphereDefect::none>
constexpr BsphereHit<T> bsphere_discriminant(const geom::Ray<T>& ray, const geom::Sphere<T>& ball,
                                             const Bounds<T>& bounds = {}) {
  const auto x = bsphere_quantities(ray, ball, bounds.conservative);
  // Outside (or, with the defect, wherever), and the centre behind or the line too far.
  const bool outside = defect == BsphereDefect::no_inside_test || x.k > x.e_k;
  const bool far = defect == BsphereDefect::strict_tangent ? x.q >= x.e_q : x.q > x.e_q;
  return {!(outside && (x.h >= x.e_h || far)), T(0)};
}

// The projected-point form (pbrt-v4's BasicIntersect discriminant, squared: see the
// header). The division by A is exact only for A a power of two (the grid class).
template <class T>
constexpr BsphereHit<T> bsphere_projected(const geom::Ray<T>& ray, const geom::Sphere<T>& ball) {
  const geom::Vec3<T> f = ray.origin - ball.centre;
  const geom::Vec3<T>& u = ray.direction;
  const T rr = ball.radius * ball.radius;
  const T h = dot(f, u);
  if (!(dot(f, f) > rr)) return {true, T(0)};       // inside or on the ball
  if (h >= 0) return {};                            // outside, the centre behind
  const geom::Vec3<T> v = f - (h / dot(u, u)) * u;  // c's foot on the line, from c
  return {!(dot(v, v) > rr), T(0)};
}

// The cross-product form (Lagrange's identity: see the header).
template <class T>
constexpr BsphereHit<T> bsphere_cross(const geom::Ray<T>& ray, const geom::Sphere<T>& ball) {
  const geom::Vec3<T> f = ray.origin - ball.centre;
  const geom::Vec3<T>& u = ray.direction;
  const T rr = ball.radius * ball.radius;
  if (!(dot(f, f) > rr)) return {true, T(0)};
  if (dot(f, u) >= 0) return {};
  const geom::Vec3<T> w = cross(f, u);
  return {!(dot(w, w) > rr * dot(u, u)), T(0)};
}

// Conservative by construction: discriminant with its error bounds always on. With
// `bounded` false, the same claims without them (a deliberately wrong variant).
template <class T, bool bounded = true>
constexpr BsphereHit<T> bsphere_robust(const geom::Ray<T>& ray, const geom::Sphere<T>& ball) {
  Bounds<T> bounds;
  bounds.conservative = bounded;
  return bsphere_discriminant<T>(ray, ball, bounds);
}
template <class T>
constexpr BsphereHit<T> bsphere_robust_unbounded(const geom::Ray<T>& ray,
                                                 const geom::Sphere<T>& ball) {
  return bsphere_robust<T, false>(ray, ball);
}

// Claims, checked by property tests, fuzz targets and every campaign.
inline constexpr Claim bsphere_claims[] = {claims::generic_decisions, claims::inside_origin,
                                           claims::grid_decisions};
// The robust form adds the claim it is written for.
inline constexpr Claim bsphere_conservative_claims[] = {
    claims::generic_decisions, claims::inside_origin, claims::grid_decisions, claims::conservative};

}  // namespace rayrobust::kernels
