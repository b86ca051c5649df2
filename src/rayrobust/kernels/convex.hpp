// Ray-convex polyhedron kernels, for any scalar T (float and double are registered).
//
// Contract: the ray is {p + t u : t > 0}, u of any length; the polyhedron is the closed
// set {x : x . n_i <= d_i, i < count} (geom/convex.hpp), possibly unbounded or empty.
// The result is the nearest t > 0 at which the ray meets the polyhedron's surface: where
// it enters, or, when the origin is inside, where it leaves (an unbounded polyhedron the
// ray never leaves is a miss), with the index of that face. Every comparison is written
// so that a NaN is a miss; no epsilon is applied. The exact semantics every kernel is
// judged by are in oracle/convex_verdict.hpp.
//
// Kernel:
//  - kay_kajiya: the slab method of T. L. Kay, J. T. Kajiya, "Ray Tracing Complex
//    Scenes", SIGGRAPH 1986, for general half-spaces, in the incremental form of the
//    seed (S. R. Buss, "3D Computer Graphics", 2003, ch. on ray tracing; slides 17-22).
//    Each face is a front face (s = u.n_i < 0: the ray enters its half-space at
//    alpha_i = (d_i - p.n_i) / s), a back face (s > 0: it leaves there), or parallel
//    (s == 0: the whole line is outside when p.n_i > d_i, otherwise the face imposes
//    nothing). The line is inside on [fmax, bmin], fmax the largest front alpha and bmin
//    the smallest back alpha; it is rejected as soon as the two cross, or when bmin < 0.
//
// Claims (at the end): finite_output, generic_decisions, inside_origin, nearest_root and
// parallel_decisions.
//
// Known failure modes (measured, not claimed):
//  - g_i = d_i - p.n_i cancels when the origin is far from the plane's nearest point to
//    the coordinate origin relative to its distance from the plane: an absolute error of
//    about epsilon (|d_i| + |p.n_i|), the oracle's slack term.
//  - s_i = u.n_i cancels for rays nearly parallel to a face: its relative error is about
//    epsilon / sin(angle), and so is alpha_i's; a computed s_i of exactly zero for a
//    slightly tilted ray makes the face parallel, a computed s_i of the wrong sign makes
//    a front face a back face. Both change alpha_i only when it is huge, so decisions
//    suffer only where that face decides (the oracle's sine term).
//  - Grazing an edge or vertex compares two alphas that are equal at the boundary.
//  - A tiny u overflows alpha to infinity, and coordinates near the largest T overflow
//    their products: such hits are reported as misses (finite_or_miss).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "rayrobust/geom/convex.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/kernels/claim.hpp"

namespace rayrobust::kernels {

template <class T>
struct ConvexHit {
  bool hit = false;
  T t{};
  int face = -1;  // the face entered (or left, from inside)
};

// A hit whose t is not finite (alpha overflowed, or the ray never leaves an unbounded
// polyhedron: bmin stayed infinite) is a miss. This is what makes finite_output true.
template <class T>
constexpr ConvexHit<T> finite_or_miss(const ConvexHit<T>& h) {
  using std::isfinite;
  if (!isfinite(h.t)) return {};
  return h;
}

// The single defects of the deliberately wrong variants (convex_wrong.hpp).
enum class ConvexDefect {
  none,
  seed_printed,       // the back-face test as printed: alpha > bmin for alpha < fmax
  parallel_as_front,  // s <= 0 taken as a front face: a parallel face divides by zero
  outside_only,       // the entering alpha only: a ray starting inside misses
};

// ---------------------------------------------------------------------------
template <class T, ConvexDefect defect = ConvexDefect::none>
constexpr ConvexHit<T> convex_kay_kajiya(const geom::Ray<T>& ray,
                                         const geom::ConvexPolyhedron<T>& poly) {
  const geom::Vec3<T>& p = ray.origin;
  const geom::Vec3<T>& u = ray.direction;
  constexpr T infinity = std::numeric_limits<T>::infinity();
  T fmax = -infinity, bmin = infinity;
  int front = -1, back = -1;
  const std::size_t count = std::min(poly.count, poly.normal.size());
  for (std::size_t i = 0; i < count; ++i) {
    const T s = dot(u, poly.normal[i]);
    // d - p.n < 0 exactly when p.n > d, also in IEEE arithmetic (a rounded difference is
    // zero only for equal operands), so this is the seed's parallel test.
    const T g = poly.offset[i] - dot(p, poly.normal[i]);
    const bool is_front = defect == ConvexDefect::parallel_as_front ? s <= T(0) : s < T(0);
    if (s == T(0) && !is_front) {
      if (!(g >= T(0))) return {};  // the whole line is outside this face (or NaN)
      continue;
    }
    const T alpha = g / s;
    if (std::isnan(alpha)) return {};  // s or g NaN, or infinity / infinity
    if (is_front) {
      if (alpha > fmax) {
        if (alpha > bmin) return {};  // enters after leaving
        fmax = alpha;
        front = static_cast<int>(i);
      }
    } else if (alpha < bmin) {
      // The seed prints alpha > bmin here, which cannot hold inside alpha < bmin: a
      // back face before the last front face then goes unchecked.
      const bool leaves_first = defect == ConvexDefect::seed_printed ? alpha > bmin : alpha < fmax;
      if (alpha < T(0) || leaves_first) return {};  // behind the origin, or before entering
      bmin = alpha;
      back = static_cast<int>(i);
    }
  }
  // Enter at fmax when it is ahead; otherwise the origin is inside and the ray leaves
  // at bmin (infinite for an unbounded polyhedron: finite_or_miss makes it a miss).
  if (fmax > T(0)) return finite_or_miss(ConvexHit<T>{true, fmax, front});
  if (defect != ConvexDefect::outside_only && bmin > T(0))
    return finite_or_miss(ConvexHit<T>{true, bmin, back});
  return {};
}

// Claims, checked by property tests, fuzz targets and every campaign.
inline constexpr Claim convex_kay_kajiya_claims[] = {
    claims::finite_output, claims::generic_decisions, claims::inside_origin,
    claims::nearest_root, claims::parallel_decisions};

}  // namespace rayrobust::kernels
