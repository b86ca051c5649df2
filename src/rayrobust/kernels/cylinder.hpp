// Ray-cylinder kernels, for any scalar T (float and double are registered).
//
// Contract: the ray is {p + t u : t > 0}, u of any length; the cylinder is the closed
// solid of geom/cylinder.hpp (base a, axis w, radius r): the infinite solid cylinder
// |(x - a) x w|^2 <= r^2 w.w intersected with the slab 0 <= (x - a).w <= w.w. The result
// is the nearest t > 0 at which the ray meets the solid's boundary: where it enters, or,
// from an origin inside, where it leaves; `part` says which surface: the side, the base
// cap ((x - a).w = 0) or the top cap ((x - a).w = w.w). Every comparison is written so
// that a NaN is a miss. No epsilon is applied by default; the kernel also takes Bounds
// (t_min, a rim and cap tolerance, the conservative slab test: defined above the
// kernel). The exact semantics every kernel is judged by are in
// oracle/cylinder_verdict.hpp.
//
// Algorithm (the seed, slide 23, figure X.5, after S. R. Buss, "3D Computer Graphics",
// 2003): a finite cylinder is an infinite cylinder intersected with a slab, a convex set
// bounded by two planes and one quadric, so the ray is clipped as by a convex
// polyhedron (slides 17-22): each bounding surface gives a front (entering) parameter
// and a back (leaving) one; the ray meets the solid iff every front parameter comes
// before every back one, fmax <= bmin. With f = p - a:
//  - slab: s(t) = f.w + t u.w; the planes s = 0 and s = w.w are met at
//    t0 = -f.w / u.w and t1 = (w.w - f.w) / u.w; u.w > 0 enters through the base,
//    u.w < 0 through the top; u.w == 0 is parallel: inside iff 0 <= f.w <= w.w.
//  - side: |m + t n|^2 = r^2 w.w with m = f x w, n = u x w, i.e. A t^2 + 2 B t + C = 0
//    with A = n.n, B = m.n, C = m.m - r^2 w.w: front root (-B - sqrt(B^2 - A C)) / A,
//    back root (-B + sqrt(B^2 - A C)) / A; A == 0 is parallel to the axis: inside iff
//    C <= 0.
// The parameters are folded in one at a time, the seed's incremental form: a front
// parameter beyond bmin, or a back one before 0 or before fmax, is a miss. Finally
// t = fmax if fmax > 0, else bmin (the origin inside).
//
// Claims (at the end): finite_output, generic_decisions, inside_origin, nearest_root.
//
// Known failure modes (measured, not claimed):
//  - The side's quadratic has coefficients of fourth degree in the coordinates
//    (A = |u x w|^2): it underflows for tiny cylinders (extreme_scale), below about
//    2^-32 in float, and cancels in B^2 - A C far from the axis (far_origin, grazing),
//    as the sphere's textbook discriminant does.
//  - Near the rim the slab and side parameters are nearly equal and each carries its
//    own rounding: fmax <= bmin can be decided either way, and the part reported may be
//    the other surface (the oracle calls the rim itself a boundary).
//  - A ray nearly parallel to a cap plane (tiny u.w) has t0, t1 of huge magnitude and
//    relative error of about epsilon (f.w / (u.w t)): the cap decision is ill
//    conditioned there (parallel_plane), as for a plane.
//  - A tiny u overflows t: such hits are misses (finite_or_miss).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "rayrobust/geom/cylinder.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/kernels/bounds.hpp"
#include "rayrobust/kernels/claim.hpp"
#include "rayrobust/kernels/hit.hpp"

namespace rayrobust::kernels {

// The surface a hit lies on.
enum CylinderPart : int { cylinder_side = 0, cylinder_base_cap = 1, cylinder_top_cap = 2 };

template <class T>
struct CylinderHit {
  bool hit = false;
  T t{};
  int part = cylinder_side;
};

// The single defects of the deliberately wrong variants, each of a kind found in real
// code; `none` for the correct kernel. The registry (cylinder_variants.hpp) names the
// claim the verifier must find broken for each.
enum class CylinderDefect {
  none,
  // The caps never tested: the infinite cylinder. Rays passing above or below the caps
  // through the infinite cylinder are false hits; rays entering through a cap are hit at
  // the side instead (a t too large or too small).
  ignore_slab,
  // The seed's printed back-face test, `if (alpha < 0 || alpha > bmin)` inside
  // `if (alpha < bmin)`: a back parameter before fmax is accepted, so a ray that leaves
  // the infinite cylinder before it enters the slab (passing the cylinder outside its
  // caps, diagonally) is a false hit.
  seed_back_test,
  // The final choice with fmax and bmin swapped, alpha = bmin > 0 ? bmin : miss: from
  // outside, the point where the ray leaves the solid, the far side.
  exit_point,
  // Only the entering point tried, as renderers that trace only from outside: a ray
  // starting inside misses.
  no_inside,
};

// The front/back parameters folded in so far (the seed's incremental convex clip). Each
// parameter comes twice: alpha, the exact contract's, which gives t and the part, and
// its reach, widened by the Bounds, on which every decision is taken (with Bounds{} the
// two are equal and scale is 1).
template <class T, CylinderDefect defect>
struct CylinderClip {
  T fmax = -infinity<T>();
  T bmin = infinity<T>();
  T front_reach = -infinity<T>();
  T back_reach = infinity<T>();
  T scale = T(1);  // far_scale: a back reach is scaled when compared with a front one
  T t_min = T(0);
  int front_part = cylinder_side, back_part = cylinder_side;
  bool empty = false;

  // `!(a <= b)` rather than `a > b`: a NaN parameter empties the clip.
  constexpr void front(T alpha, T reach, int part) {
    if (!(reach <= front_reach)) {
      if (!(reach <= back_reach * scale)) empty = true;
      front_reach = reach;
    }
    // fmax is the largest front parameter whichever branch is taken (chosen_over: the
    // kept one carries the error bound of both, kernels/running_error.hpp).
    if (!(alpha <= fmax)) {
      fmax = chosen_over(alpha, fmax);
      front_part = part;
    } else {
      fmax = chosen_over(fmax, alpha);
    }
  }
  constexpr void back(T alpha, T reach, int part) {
    if (!(reach >= back_reach)) {
      // The seed prints `alpha > bmin` here, which never fires inside `alpha < bmin`:
      // the test that matters is alpha < fmax (a back surface before a front one).
      const bool before_front = defect == CylinderDefect::seed_back_test
                                    ? reach > back_reach
                                    : reach * scale < front_reach;
      if (!(reach >= t_min) || before_front) empty = true;
      back_reach = reach;
    }
    if (!(alpha >= bmin)) {
      bmin = chosen_over(alpha, bmin);
      back_part = part;
    } else {
      bmin = chosen_over(bmin, alpha);
    }
  }
};

// Bounds (kernels/bounds.hpp) change decisions only; t and the part come from the exact
// contract's parameters (where the side's discriminant is negative but the tolerance
// accepts, both side parameters are the point of closest approach, -B / A).
//  - edge = eps: the solid grown by eps relative to its own size: the side test accepts
//    |m + t n|^2 <= r^2 (1 + eps)^2 w.w (the radius r (1 + eps)), the slab
//    -eps w.w <= s(t) <= (1 + eps) w.w (each cap plane moved out by eps |w|, eps times
//    the cylinder's length). Free of the coordinates' scale and of |w|.
//  - conservative: a back reach is multiplied by far_scale (Ize's 1 + 2 gamma(3))
//    whenever it is compared with a front one. The slab parameters are Ize's (two
//    roundings after the dot products); the side's roots carry more, so there it is a
//    heuristic the campaign measures.
//  - t_min: the ray is {t > t_min}: a back parameter before t_min is a miss, and the hit
//    is fmax if fmax > t_min, else bmin (the ray starts inside and leaves there).
// With Bounds{} the reach is the parameter, the scale 1 and t_min 0: the exact
// contract's code path and results, bit for bit.
// Measured (campaign seed, first 6000 cases of a class): conservative more than halves
// the false misses at the rim (near_edge float 192 -> 87, double 76 -> 27) for more
// false hits (256 -> 407, 80 -> 148) and wrong roots (43 -> 91, 16 -> 33). It changes
// nothing for grazing and parallel_plane: their false misses come from the side's
// discriminant and the ill-conditioned cap parameters, not from comparing near with far.
template <class T, CylinderDefect defect = CylinderDefect::none>
constexpr CylinderHit<T> cylinder_slab(const geom::Ray<T>& ray, const geom::Cylinder<T>& cylinder,
                                       const Bounds<T>& bounds = {}) {
  const geom::Vec3<T>& u = ray.direction;
  const geom::Vec3<T>& w = cylinder.axis;
  const geom::Vec3<T> f = ray.origin - cylinder.base;
  CylinderClip<T, defect> clip;
  clip.scale = far_scale(bounds);
  clip.t_min = bounds.t_min;
  const bool tolerant = bounds.edge > T(0);

  // The slab 0 <= s(t) <= w.w, s(t) = f.w + t u.w.
  if constexpr (defect != CylinderDefect::ignore_slab) {
    const T ww = dot(w, w), uw = dot(u, w), fw = dot(f, w);
    const T widen = tolerant ? bounds.edge * ww : T(0);  // the caps moved out, in s units
    if (uw == T(0)) {
      if (!(fw >= -widen && fw <= ww + widen)) return {};  // parallel, outside the slab (or NaN)
    } else {
      const T t0 = -fw / uw, t1 = (ww - fw) / uw;
      const T reach0 = tolerant ? (-widen - fw) / uw : t0;
      const T reach1 = tolerant ? (ww + widen - fw) / uw : t1;
      // u.w > 0 crosses the base plane first; u.w < 0 (or NaN, then t0, t1 are NaN and
      // empty the clip) the top plane.
      if (uw > T(0)) {
        clip.front(t0, reach0, cylinder_base_cap);
        clip.back(t1, reach1, cylinder_top_cap);
      } else {
        clip.front(t1, reach1, cylinder_top_cap);
        clip.back(t0, reach0, cylinder_base_cap);
      }
      if (clip.empty) return {};
    }
  }

  // The infinite cylinder |m + t n|^2 <= r^2 w.w: the cross products remove the axial
  // component without dividing by w.w.
  const geom::Vec3<T> m = cross(f, w), n = cross(u, w);
  const T a = dot(n, n), b = dot(m, n), mm = dot(m, m), ww = dot(w, w);
  const T c = mm - cylinder.radius * cylinder.radius * ww;
  const T grown_radius = cylinder.radius * (T(1) + bounds.edge);  // the rim tolerance
  const T c_reach = tolerant ? mm - grown_radius * grown_radius * ww : c;
  if (a == T(0)) {
    if (!(c_reach <= T(0))) return {};  // parallel to the axis, outside the cylinder (or NaN)
  } else {
    const T discriminant = b * b - a * c;
    const T discriminant_reach = tolerant ? b * b - a * c_reach : discriminant;
    if (!(discriminant_reach >= T(0))) return {};  // the line misses the infinite cylinder
    // a > 0 and s >= 0: the first root is the smaller, also after rounding. Where only
    // the grown radius reaches the line, both parameters are the closest approach.
    using std::max, std::sqrt;
    const T s = sqrt(max(discriminant, T(0)));
    const T s_reach = tolerant ? sqrt(discriminant_reach) : s;
    clip.front((-b - s) / a, (-b - s_reach) / a, cylinder_side);
    clip.back((-b + s) / a, (-b + s_reach) / a, cylinder_side);
    if (clip.empty) return {};
  }

  // The seed's final step: alpha = fmax > 0 ? fmax : bmin.
  if constexpr (defect == CylinderDefect::exit_point) {
    if (clip.bmin > bounds.t_min)
      return finite_or_miss(CylinderHit<T>{true, clip.bmin, clip.back_part});
    return {};
  }
  if (clip.fmax > bounds.t_min)
    return finite_or_miss(CylinderHit<T>{true, clip.fmax, clip.front_part});
  if constexpr (defect == CylinderDefect::no_inside) return {};
  if (clip.bmin > bounds.t_min)
    return finite_or_miss(CylinderHit<T>{true, clip.bmin, clip.back_part});
  return {};
}

// Claims, checked by property tests, fuzz targets and every campaign (claim.hpp; for
// the cylinder the margins are those of oracle/cylinder_verdict.hpp). t_accuracy_running:
// the t bound is the kernel's running error bound (kernels/running_error.hpp), along the
// part (side or cap) the kernel's own comparisons choose.
inline constexpr Claim cylinder_slab_claims[] = {
    claims::finite_output, claims::generic_decisions, claims::inside_origin,
    claims::nearest_root,  claims::t_positive,        claims::grid_decisions,
    claims::grid_values,   claims::grid_boundaries,   claims::t_accuracy_running};

}  // namespace rayrobust::kernels
