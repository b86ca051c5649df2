// Ray-axis-aligned box kernels, for any scalar T (float and double are registered).
//
// Contract: the ray is {p + t u : t > 0}, u of any length; the box is the closed set
// {x : lo <= x <= hi} (geom/aabb.hpp). The result is the nearest t > 0 at which the
// ray meets the box's surface: where it enters, or, when the origin is inside, where it
// leaves. No epsilon is applied by default; the kernel also takes Bounds (t_min and the
// conservative slab test, defined above the kernel). The exact semantics every kernel
// is judged by are in oracle/aabb_verdict.hpp.
//
// Kernel:
//  - slab: the slab method of T. L. Kay, J. T. Kajiya, "Ray Tracing Complex Scenes",
//    SIGGRAPH 1986, with the swap of A. Williams, S. Barrus, R. K. Morley, P. Shirley,
//    "An Efficient and Robust Ray-Box Intersection Algorithm", JGT 10(1), 2005. Per axis
//    k the line is inside the slab between t0 = (lo_k - p_k) / u_k and
//    t1 = (hi_k - p_k) / u_k, swapped when u_k is negative (by its sign bit); the line is
//    inside the box on [t_near, t_far], t_near the largest near and t_far the smallest
//    far parameter. It hits when t_near <= t_far and t_far > 0. Williams et al.
//    multiply by a precomputed 1 / u_k instead; for a subnormal u_k that reciprocal
//    overflows and an origin in a slab plane gives 0 * inf = NaN (see the loop).
//
// Why it is accurate: fl(lo_k - p_k) has the exact sign (a rounded difference is zero
// only for equal operands) and a relative error of at most epsilon / 2, so every slab
// parameter carries two roundings (the difference, the quotient) and errs by at most
// gamma(2), within the gamma(3) of Williams' reciprocal form, with no cancellation whatever the
// coordinates' scale or the ray's angle (T. Ize, "Robust BVH Ray Traversal", JCGT 2(2), 2013). The
// signs of t_near and t_far are exact; only their comparison with each other can err.
//
// Claims (at the end): finite_output, generic_decisions, inside_origin, nearest_root and
// parallel_decisions: decisions err only where t_near and t_far agree to within 2 gamma(3)
// relatively, which the margin's gap term (oracle/aabb_verdict.hpp) bounds from below.
// Not claimed: watertight and plane_point (no mesh, no plane), degenerate_directions
// (a quadric's claim).
//
// Known failure modes (measured, not claimed):
//  - 0 / 0 = NaN: a ray parallel to a slab (u_k == +-0) whose origin lies in one of its
//    planes gives t0 or t1 = NaN. Every comparison below is false for a NaN, so the NaN
//    is skipped and the other parameter (+-inf) imposes the right thing; the swap is
//    decided by the sign of u_k, not by t0 > t1, which a NaN would leave unswapped for
//    u_k == -0 (a false miss). Williams et al. discuss both.
//  - Grazing rays: t_far rounded down below t_near (a ray through an edge or a vertex,
//    exactly or nearly) is a false miss; Ize's factor 1 + 2 gamma(3) on t_far
//    (kernels::far_scale, the conservative bound) removes it and admits false hits of
//    the same width.
//  - A tiny u overflows a slab parameter to infinity, and coordinates near the
//    largest T overflow lo_k - p_k: a hit whose t is then infinite is a miss
//    (finite_or_miss); a slab parameter that underflows to 0 looks like an origin on
//    the plane (t_near = 0 is not ahead: the far side is reported).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "rayrobust/geom/aabb.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/kernels/bounds.hpp"
#include "rayrobust/kernels/claim.hpp"
#include "rayrobust/kernels/error_bound.hpp"
#include "rayrobust/kernels/hit.hpp"

namespace rayrobust::kernels {

template <class T>
using AabbHit = ParameterHit<T>;

// The single defects of the deliberately wrong variants, each of a kind found in real
// code; `none` for the correct kernel. The registry (aabb_variants.hpp) names the
// claim the verifier must find broken for each.
enum class AabbDefect {
  none,
  // The t_far > 0 test forgotten, as in bounding-volume code that only asks whether the
  // line meets the box: a box wholly behind the origin is hit, at a negative t_near (a
  // false hit on ordinary misses). Breaks generic_decisions.
  no_far_test,
  // t_near reported whatever its sign, as in renderers that trace only from outside: a
  // ray starting inside the box is given the entry point behind its origin (the other
  // end of the interval). Breaks nearest_root on inside_origin cases.
  near_only,
};

// ---------------------------------------------------------------------------
// Bounds (kernels/bounds.hpp) change decisions only:
//  - conservative: t_far is multiplied by far_scale (Ize's 1 + 2 gamma(3)) when it is
//    compared with t_near; his bound covers this kernel's two roundings per slab
//    parameter. The reported t is not scaled.
//  - t_min: the ray is {t > t_min}: t_far <= t_min is a miss, and the hit is t_near if
//    t_near > t_min, else t_far (the ray starts inside and leaves there).
//  - edge: not read. The box's slab parameters have no cancellation to widen against
//    (see the header); conservative is its tolerance.
// With Bounds{} the scale is 1 and t_min 0: the exact contract's code path and results,
// bit for bit.
template <class T, AabbDefect defect = AabbDefect::none>
constexpr AabbHit<T> aabb_slab(const geom::Ray<T>& ray, const geom::Aabb<T>& box,
                               const Bounds<T>& bounds = {}) {
  constexpr T infinity = std::numeric_limits<T>::infinity();
  T t_near = -infinity, t_far = infinity;
  for (std::size_t k = 0; k < 3; ++k) {
    // Divided, not multiplied by a precomputed 1 / u_k: for a subnormal u_k the reciprocal
    // overflows, and (lo_k - p_k) * inf is NaN for an origin in the slab's plane, which
    // the test below would skip although the ray leaves the slab at t = 0 (a false hit at
    // margin 1, found by aabb_fuzz). A quotient is +-0 there, +-inf only for u_k == +-0.
    const T u = ray.direction[k];
    T t0 = (box.lo[k] - ray.origin[k]) / u;
    T t1 = (box.hi[k] - ray.origin[k]) / u;
    // By the sign of u (as Williams et al. by the sign of 1 / u): a NaN t0 or t1 must not
    // decide the swap, and u == -0 swaps as a negative u does.
    if (std::signbit(u)) {
      const T swap = t0;
      t0 = t1;
      t1 = swap;
    }
    // A NaN (0 / 0: a ray parallel to this slab, its origin in the slab's plane) compares
    // false: skipped, the slab imposing nothing.
    if (t0 > t_near) t_near = t0;
    if (t1 < t_far) t_far = t1;
  }
  const bool ahead = defect == AabbDefect::no_far_test || t_far > bounds.t_min;
  if (!(ahead && t_near <= t_far * far_scale(bounds))) return {};
  // Enter at t_near when it is ahead; otherwise the origin is inside: leave at t_far.
  const T t = defect == AabbDefect::near_only || t_near > bounds.t_min ? t_near : t_far;
  using std::isfinite;
  if (!isfinite(t)) return {};  // a parameter overflowed, or u == 0: finite_output
  return {true, t};
}

// ---------------------------------------------------------------------------
// The slab test as it is written elsewhere, each faithful to its source, for the campaign
// to measure (issue 14). All report the contract's t: the entry t_near when it is ahead,
// else the exit t_far (the origin inside); a non-finite t is a miss.
namespace detail {
template <class T>
constexpr AabbHit<T> slab_answer(T t_near, T t_far) {
  const T t = t_near > 0 ? t_near : t_far;
  using std::isfinite;
  if (!isfinite(t)) return {};
  return {true, t};
}
}  // namespace detail

// The textbook form (Kay and Kajiya 1986 as textbooks give it): divide per axis, order the
// pair by comparing them (if t0 > t1, swap), keep the largest near and smallest far, hit
// when t_near <= t_far and t_far > 0. A ray in a face's plane with u_k == -0 gives
// t0 = 0 / -0 = NaN, t1 = +-inf: NaN > -inf is false, the pair stays unswapped, and -inf
// becomes t_far: a false miss (the case aabb.slab decides by the sign bit).
template <class T>
constexpr AabbHit<T> aabb_textbook(const geom::Ray<T>& ray, const geom::Aabb<T>& box) {
  constexpr T infinity = std::numeric_limits<T>::infinity();
  T t_near = -infinity, t_far = infinity;
  for (std::size_t k = 0; k < 3; ++k) {
    T t0 = (box.lo[k] - ray.origin[k]) / ray.direction[k];
    T t1 = (box.hi[k] - ray.origin[k]) / ray.direction[k];
    if (t0 > t1) {
      const T swap = t0;
      t0 = t1;
      t1 = swap;
    }
    if (t0 > t_near) t_near = t0;
    if (t1 < t_far) t_far = t1;
  }
  if (!(t_near <= t_far && t_far > 0)) return {};
  return detail::slab_answer(t_near, t_far);
}

// A. Williams, S. Barrus, R. K. Morley, P. Shirley, "An Efficient and Robust Ray-Box
// Intersection Algorithm", JGT 10(1), 2005, their final form: the inverse direction and
// its signs precomputed (here per call), the box as bounds[2], each slab's near and far
// read by the sign, early rejections between axes, and the ray's interval (0, inf). An
// origin in a slab plane with u_k == 0 makes 0 * inf = NaN, which every comparison skips
// except that it stays in t_min or t_max when the x slab gives it (no later comparison
// replaces a NaN). With `ize`, every far parameter multiplied by 1 + 2 gamma(3) before it
// is compared: pbrt-v4's invDir/dirIsNeg IntersectP (below), which is this form.
template <class T, bool ize = false>
constexpr AabbHit<T> aabb_williams(const geom::Ray<T>& ray, const geom::Aabb<T>& box) {
  const geom::Vec3<T> bounds[2] = {box.lo, box.hi};
  const geom::Vec3<T> inv{T(1) / ray.direction.x, T(1) / ray.direction.y, T(1) / ray.direction.z};
  const int sign[3] = {inv.x < 0, inv.y < 0, inv.z < 0};
  const T scale = ize ? ize_factor<T>() : T(1);  // times 1 is exact
  const auto& o = ray.origin;
  T t_min = (bounds[sign[0]].x - o.x) * inv.x;
  T t_max = (bounds[1 - sign[0]].x - o.x) * inv.x * scale;
  const T ty_min = (bounds[sign[1]].y - o.y) * inv.y;
  const T ty_max = (bounds[1 - sign[1]].y - o.y) * inv.y * scale;
  if (t_min > ty_max || ty_min > t_max) return {};
  if (ty_min > t_min) t_min = ty_min;
  if (ty_max < t_max) t_max = ty_max;
  const T tz_min = (bounds[sign[2]].z - o.z) * inv.z;
  const T tz_max = (bounds[1 - sign[2]].z - o.z) * inv.z * scale;
  if (t_min > tz_max || tz_min > t_max) return {};
  if (tz_min > t_min) t_min = tz_min;
  if (tz_max < t_max) t_max = tz_max;
  if (!(t_min < std::numeric_limits<T>::infinity() && t_max > 0)) return {};  // (0, inf)
  return detail::slab_answer(t_min, t_max);
}

// The branchless form (T. Barnes, "Fast, Branchless Ray/Bounding Box Intersections",
// 2011, and part 2, 2015): t_near = max(t_near, min(t1, t2)), t_far = min(t_far,
// max(t1, t2)) over the inverse direction, hit when t_far >= max(t_near, 0). Its NaN
// behaviour is that of min and max: `std_minmax` true uses std::min and std::max (the
// first argument returned unless the second is less: a NaN first argument propagates, a
// NaN second one is dropped), false uses std::fmin and std::fmax (IEEE minNum: a NaN is
// always dropped).
template <class T, bool std_minmax>
constexpr AabbHit<T> aabb_minmax(const geom::Ray<T>& ray, const geom::Aabb<T>& box) {
  constexpr T infinity = std::numeric_limits<T>::infinity();
  const auto lesser = [](T a, T b) {
    if constexpr (std_minmax) {
      return std::min(a, b);
    } else {
      return std::fmin(a, b);
    }
  };
  const auto greater = [](T a, T b) {
    if constexpr (std_minmax) {
      return std::max(a, b);
    } else {
      return std::fmax(a, b);
    }
  };
  T t_near = -infinity, t_far = infinity;
  for (std::size_t k = 0; k < 3; ++k) {
    const T inv = T(1) / ray.direction[k];
    const T t1 = (box.lo[k] - ray.origin[k]) * inv;
    const T t2 = (box.hi[k] - ray.origin[k]) * inv;
    t_near = greater(t_near, lesser(t1, t2));
    t_far = lesser(t_far, greater(t1, t2));
  }
  if (!(t_far >= greater(t_near, T(0)) && t_far > 0)) return {};
  return detail::slab_answer(t_near, t_far);
}
template <class T>
constexpr AabbHit<T> aabb_minmax_std(const geom::Ray<T>& ray, const geom::Aabb<T>& box) {
  return aabb_minmax<T, true>(ray, box);
}
template <class T>
constexpr AabbHit<T> aabb_minmax_fmin(const geom::Ray<T>& ray, const geom::Aabb<T>& box) {
  return aabb_minmax<T, false>(ray, box);
}

// pbrt-v4's two Bounds3::IntersectP (M. Pharr, W. Jakob, G. Humphreys, "Physically Based
// Rendering", 4th ed., 2023, sec. 6.1.2; pbrt-v4 src/pbrt/util/vecmath.h), both with
// Ize's factor 1 + 2 gamma(3) on every far parameter (Ize 2013):
//  - pbrt: the one returning hitt0 and hitt1: per axis 1 / d, the pair swapped when
//    tNear > tFar, tFar scaled, the interval [t0, t1] starting at [0, inf) and narrowed
//    by comparisons that skip a NaN; the hit is t0, or t1 from inside (scaled, as
//    compared).
//  - pbrt_invdir: the one taking invDir and dirIsNeg (the BVH's): Williams' form (above)
//    with the far parameters scaled, (tMin < tMax of the ray) && (tMax > 0) at the end.
template <class T>
constexpr AabbHit<T> aabb_pbrt(const geom::Ray<T>& ray, const geom::Aabb<T>& box) {
  const T scale = ize_factor<T>();
  T t0 = 0, t1 = std::numeric_limits<T>::infinity();
  for (std::size_t k = 0; k < 3; ++k) {
    const T inv = T(1) / ray.direction[k];
    T t_near = (box.lo[k] - ray.origin[k]) * inv;
    T t_far = (box.hi[k] - ray.origin[k]) * inv;
    if (t_near > t_far) {
      const T swap = t_near;
      t_near = t_far;
      t_far = swap;
    }
    t_far *= scale;
    t0 = t_near > t0 ? t_near : t0;
    t1 = t_far < t1 ? t_far : t1;
    if (t0 > t1) return {};
  }
  return detail::slab_answer(t0, t1);
}
template <class T>
constexpr AabbHit<T> aabb_pbrt_invdir(const geom::Ray<T>& ray, const geom::Aabb<T>& box) {
  return aabb_williams<T, true>(ray, box);
}

// Robust by construction: aabb.slab (division, no 0 * inf; the swap by the sign bit, so
// -0 is safe; a NaN skipped) with Ize's factor always on: a touch is never lost to
// rounding where the slab parameters are normal (outside extreme_scale and
// near_overflow). With `corrected` false, the same without the factor (a deliberately
// wrong variant that claims what the robust one does).
template <class T, bool corrected = true>
constexpr AabbHit<T> aabb_robust(const geom::Ray<T>& ray, const geom::Aabb<T>& box) {
  Bounds<T> bounds;
  bounds.conservative = corrected;
  return aabb_slab<T>(ray, box, bounds);
}
template <class T>
constexpr AabbHit<T> aabb_robust_uncorrected(const geom::Ray<T>& ray, const geom::Aabb<T>& box) {
  return aabb_robust<T, false>(ray, box);
}

// Claims, checked by property tests, fuzz targets and every campaign.
// aabb_slab's t error, derived (the claim t_accuracy), in ULPs of T from the exact t
// correctly rounded. Standard model of T: each slab parameter t_k' = fl(fl(b_k - p_k) / u_k)
// (u_k exact) is t_k (1 + d1)(1 + d2), |d_i| <= u, a relative error of at most gamma(2)
// that keeps t_k's sign. The kernel's t is the largest entering parameter (or, from inside,
// the smallest leaving one); where that is positive, the parameters of the other sign stay
// below it (above it), and each positive one moves by at most gamma(2) of itself, so the
// largest (smallest) does too: |t' / t - 1| <= gamma(2) whatever the slab, with no
// condition number (the kernel enters where the oracle does, since t_near' has t_near's
// sign; t_near == 0 is the boundary "origin on the surface", not a correct hit). A case
// where the bound fails is outside the model: a difference or a quotient that underflows
// or overflows (extreme_scale, near_overflow, which the claim leaves out).
template <class T>
std::uint64_t aabb_slab_t_error_ulps() {
  return error_bound::ulps_of_relative<T>(error_bound::gamma<T>(2));
}

inline constexpr Claim aabb_slab_claims[] = {claims::finite_output,      claims::generic_decisions,
                                             claims::inside_origin,      claims::nearest_root,
                                             claims::parallel_decisions, claims::t_positive,
                                             claims::grid_decisions,     claims::grid_values,
                                             claims::grid_boundaries,    claims::t_accuracy};

// The published forms: decisions on generic cases, from inside, the nearest end, t > 0.
// Not claimed: t_accuracy (the reciprocal forms carry three roundings, the family's bound
// is aabb.slab's two) nor the grid claims (a grid ray in a face plane with u_k == -0 is
// where the textbook form fails; the campaign measures it).
inline constexpr Claim aabb_published_claims[] = {claims::generic_decisions, claims::inside_origin,
                                                  claims::nearest_root, claims::t_positive};
// pbrt's forms start the interval at t = 0 and report a box touched there at t = 0 (a
// BVH's test, not a ray's): t_positive is not theirs.
inline constexpr Claim aabb_pbrt_claims[] = {claims::generic_decisions, claims::inside_origin,
                                             claims::nearest_root};
// The robust form adds the claim it is written for.
inline constexpr Claim aabb_conservative_claims[] = {claims::generic_decisions,
                                                     claims::inside_origin, claims::nearest_root,
                                                     claims::t_positive, claims::conservative};

}  // namespace rayrobust::kernels
