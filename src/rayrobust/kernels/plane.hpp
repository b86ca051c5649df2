// Ray-plane and line-plane kernels, for any scalar T (float and double are registered).
//
// Two families share these kernels' notation and one exact oracle
// (oracle/plane_verdict.hpp):
//  - `plane`: the ray {p + t u : t > 0} against the plane {x : x.n = d};
//  - `line`:  the line {p + t u : t real}, the same geom::Ray read without its t > 0.
// u and n need not be unit length. With s = u.n and g = d - p.n the line meets the
// plane at t* = g / s (S. R. Buss, "3D Computer Graphics: A Mathematical Introduction
// with OpenGL", 2003, ch. on ray tracing; the seed's slides 8-11). s == 0 is parallel:
// no hit (the oracle calls a line lying in the plane a coplanar boundary: either answer
// is accepted). Every comparison is written so that a NaN is a miss. No epsilon is
// applied: epsilon policies are a separate layer.
//
// Kernels:
//  - plane_ray (plane.ray): the seed: t = g / s, then t > 0.
//  - plane_ray_signs (plane.signs): the decision from the signs of g and s before
//    dividing, so a quotient that underflows to zero (g tiny, s huge) is still a hit
//    (at the smallest positive t, denorm_min: never at t = 0, the origin).
//  - line_plane (line.plane): t = g / s for any t.
//
// Claims (at the end): finite_output, generic_decisions, plane_decisions, plane_point,
// scaled_decisions (wide_scale), grid_decisions and grid_values for all three; t_positive
// for the two ray kernels.
//
// Known failure modes (measured, not claimed; epsilon is the unit roundoff):
//  - s = u.n has an absolute error of about 3 epsilon |u| |n|: a relative error of
//    about 3 epsilon / sin(angle). A ray within about 2^-22 (float) of parallel can get
//    s of the wrong sign or zero: a false miss, or a t of the wrong sign.
//  - g = d - p.n cancels when the origin is near the plane relative to its coordinates:
//    an absolute error of about epsilon (|d| + |p| |n|). For the ray the sign of g
//    decides t > 0, so an origin within that of the plane may get either answer.
//  - A tiny s overflows t; a far plane or a short u can too: such hits are reported as
//    misses (finite_or_miss), false misses in extreme_scale. Subnormal coordinates
//    underflow u.n to zero: false misses (parallel) in extreme_scale.
#pragma once

#include <cmath>
#include <limits>

#include "rayrobust/geom/plane.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/kernels/claim.hpp"
#include "rayrobust/kernels/error_bound.hpp"
#include "rayrobust/kernels/hit.hpp"

namespace rayrobust::kernels {

template <class T>
using PlaneHit = ParameterHit<T>;

// s != 0 and not NaN.
template <class T>
constexpr bool crosses(T s) {
  return s < T(0) || s > T(0);
}

// The seed's ray-plane test (slides 8-10): alpha = (d - p.n) / (u.n), no hit when
// u.n == 0 (parallel) and when alpha <= 0 (behind the origin, or at it: t > 0).
template <class T>
constexpr PlaneHit<T> plane_ray(const geom::Ray<T>& ray, const geom::Plane<T>& plane) {
  const T s = dot(ray.direction, plane.normal);
  if (!crosses(s)) return {};  // parallel (or NaN)
  const T t = (plane.offset - dot(ray.origin, plane.normal)) / s;
  if (!(t > T(0))) return {};  // behind the origin, at it, or NaN
  return finite_or_miss(PlaneHit<T>{true, t});
}

// The decision from the signs: t* > 0 iff g and s have the same strict sign. Rounding
// can still give g the wrong sign, but never turns a sure hit into a zero quotient: a t
// below the subnormals is kept at denorm_min, the smallest t > 0. Not at 0, its rounding:
// g's sign may be wrong there (p.n, exactly -2^-102, rounded to 0, and g = d = -2^-1074
// took s's sign for a plane just behind the origin: a false hit at t = 0, found by
// plane_fuzz through the claim t_positive, pinned as
// fuzz/corpus/plane/structured_nudged_false_hit_at_t_zero_underflow_double). An
// overflowed s is no sign to go by (g / inf = 0 for an exact t of 2^-40: found by the claim
// t_positive on extreme_scale, float): a miss, as every overflow is (finite_output).
template <class T>
constexpr PlaneHit<T> plane_ray_signs(const geom::Ray<T>& ray, const geom::Plane<T>& plane) {
  const T s = dot(ray.direction, plane.normal);
  const T g = plane.offset - dot(ray.origin, plane.normal);
  if (!std::isfinite(s)) return {};
  const bool ahead = (g > T(0) && s > T(0)) || (g < T(0) && s < T(0));
  if (!ahead) return {};  // parallel, behind, at the origin, or NaN
  const T t = g / s;
  return finite_or_miss(PlaneHit<T>{true, t > T(0) ? t : std::numeric_limits<T>::denorm_min()});
}

// The line version (slide 11): any alpha is a hit.
template <class T>
constexpr PlaneHit<T> line_plane(const geom::Ray<T>& line, const geom::Plane<T>& plane) {
  const T s = dot(line.direction, plane.normal);
  if (!crosses(s)) return {};
  return finite_or_miss(PlaneHit<T>{true, (plane.offset - dot(line.origin, plane.normal)) / s});
}

// Claims, checked by property tests, fuzz targets and every campaign.
// Every ray-plane and line-plane kernel here makes the same claims.
// The t error of all three kernels, derived (the claim t_accuracy): each computes
// fl(fl(d - fl(p . n)) / fl(u . n)) (plane_ray_signs tests the signs of the same g and s
// first), whose error error_bound::half_space_parameter_error bounds; in ULPs of T from the
// exact t correctly rounded, or UINT64_MAX where no bound follows.
template <class T>
std::uint64_t plane_t_error_ulps(const geom::Ray<T>& ray, const geom::Plane<T>& plane,
                                 double t_exact) {
  return error_bound::ulps_of_absolute<T>(
      error_bound::half_space_parameter_error(ray, plane.normal, plane.offset), t_exact);
}

inline constexpr Claim plane_claims[] = {claims::finite_output,    claims::generic_decisions,
                                         claims::plane_decisions,  claims::plane_point,
                                         claims::scaled_decisions, claims::grid_decisions,
                                         claims::grid_values,      claims::t_accuracy};
// The ray kernels add the ray's contract (a line's hits are anywhere on it).
inline constexpr Claim plane_ray_claims[] = {
    claims::finite_output,  claims::generic_decisions, claims::plane_decisions,
    claims::plane_point,    claims::scaled_decisions,  claims::t_positive,
    claims::grid_decisions, claims::grid_values,       claims::t_accuracy};

}  // namespace rayrobust::kernels
