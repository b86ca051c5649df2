// Ray-cylinder kernels, for any scalar T (float and double are registered).
//
// Contract: the ray is {p + t u : t > 0}, u of any length; the cylinder is the closed
// solid of geom/cylinder.hpp (base a, axis w, radius r): the infinite solid cylinder
// |(x - a) x w|^2 <= r^2 w.w intersected with the slab 0 <= (x - a).w <= w.w. The result
// is the nearest t > 0 at which the ray meets the solid's boundary: where it enters, or,
// from an origin inside, where it leaves; `part` says which surface: the side, the base
// cap ((x - a).w = 0) or the top cap ((x - a).w = w.w). Every comparison is written so
// that a NaN is a miss. No epsilon is applied. The exact semantics every kernel is
// judged by are in oracle/cylinder_verdict.hpp.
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

#include <cmath>
#include <limits>

#include "rayrobust/geom/cylinder.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/kernels/claim.hpp"

namespace rayrobust::kernels {

// The surface a hit lies on.
enum CylinderPart : int { cylinder_side = 0, cylinder_base_cap = 1, cylinder_top_cap = 2 };

template <class T>
struct CylinderHit {
  bool hit = false;
  T t{};
  int part = cylinder_side;
};

// A hit whose t is not finite (finite input can overflow) is reported as a miss: this
// makes finite_output true.
template <class T>
constexpr CylinderHit<T> finite_or_miss(const CylinderHit<T>& h) {
  using std::isfinite;
  if (!isfinite(h.t)) return {};
  return h;
}

// The single defects of the deliberately wrong variants (kernels/cylinder_wrong.hpp);
// `none` for the correct kernel.
enum class CylinderDefect {
  none,
  ignore_slab,      // the caps never tested: the infinite cylinder
  seed_back_test,   // the seed's printed back test, alpha < 0 || alpha > bmin
  exit_point,       // the final choice with fmax and bmin swapped
  no_inside,        // only fmax tried: an origin inside misses
};

// The front/back parameters folded in so far (the seed's incremental convex clip).
template <class T, CylinderDefect defect>
struct CylinderClip {
  T fmax = -std::numeric_limits<T>::infinity();
  T bmin = std::numeric_limits<T>::infinity();
  int front_part = cylinder_side, back_part = cylinder_side;
  bool empty = false;

  // `!(a <= b)` rather than `a > b`: a NaN parameter empties the clip.
  constexpr void front(T alpha, int part) {
    if (!(alpha <= fmax)) {
      if (!(alpha <= bmin)) empty = true;
      fmax = alpha;
      front_part = part;
    }
  }
  constexpr void back(T alpha, int part) {
    if (!(alpha >= bmin)) {
      // The seed prints `alpha > bmin` here, which never fires inside `alpha < bmin`:
      // the test that matters is alpha < fmax (a back surface before a front one).
      const bool before_front = defect == CylinderDefect::seed_back_test ? alpha > bmin : alpha < fmax;
      if (!(alpha >= T(0)) || before_front) empty = true;
      bmin = alpha;
      back_part = part;
    }
  }
};

template <class T, CylinderDefect defect = CylinderDefect::none>
constexpr CylinderHit<T> cylinder_slab(const geom::Ray<T>& ray, const geom::Cylinder<T>& cylinder) {
  const geom::Vec3<T>& u = ray.direction;
  const geom::Vec3<T>& w = cylinder.axis;
  const geom::Vec3<T> f = ray.origin - cylinder.base;
  CylinderClip<T, defect> clip;

  // The slab 0 <= s(t) <= w.w, s(t) = f.w + t u.w.
  if constexpr (defect != CylinderDefect::ignore_slab) {
    const T ww = dot(w, w), uw = dot(u, w), fw = dot(f, w);
    if (uw == T(0)) {
      if (!(fw >= T(0) && fw <= ww)) return {};  // parallel, outside the slab (or NaN)
    } else {
      const T t0 = -fw / uw, t1 = (ww - fw) / uw;
      // u.w > 0 crosses the base plane first; u.w < 0 (or NaN, then t0, t1 are NaN and
      // empty the clip) the top plane.
      if (uw > T(0)) {
        clip.front(t0, cylinder_base_cap);
        clip.back(t1, cylinder_top_cap);
      } else {
        clip.front(t1, cylinder_top_cap);
        clip.back(t0, cylinder_base_cap);
      }
      if (clip.empty) return {};
    }
  }

  // The infinite cylinder |m + t n|^2 <= r^2 w.w: the cross products remove the axial
  // component without dividing by w.w.
  const geom::Vec3<T> m = cross(f, w), n = cross(u, w);
  const T a = dot(n, n), b = dot(m, n);
  const T c = dot(m, m) - cylinder.radius * cylinder.radius * dot(w, w);
  if (a == T(0)) {
    if (!(c <= T(0))) return {};  // parallel to the axis, outside the cylinder (or NaN)
  } else {
    const T discriminant = b * b - a * c;
    if (!(discriminant >= T(0))) return {};  // the line misses the infinite cylinder
    const T s = std::sqrt(discriminant);
    // a > 0 and s >= 0: the first root is the smaller, also after rounding.
    clip.front((-b - s) / a, cylinder_side);
    clip.back((-b + s) / a, cylinder_side);
    if (clip.empty) return {};
  }

  // The seed's final step: alpha = fmax > 0 ? fmax : bmin.
  if constexpr (defect == CylinderDefect::exit_point) {
    if (clip.bmin > T(0)) return finite_or_miss(CylinderHit<T>{true, clip.bmin, clip.back_part});
    return {};
  }
  if (clip.fmax > T(0)) return finite_or_miss(CylinderHit<T>{true, clip.fmax, clip.front_part});
  if constexpr (defect == CylinderDefect::no_inside) return {};
  if (clip.bmin > T(0)) return finite_or_miss(CylinderHit<T>{true, clip.bmin, clip.back_part});
  return {};
}

// Claims, checked by property tests, fuzz targets and every campaign (claim.hpp; for
// the cylinder the margins are those of oracle/cylinder_verdict.hpp).
inline constexpr Claim cylinder_slab_claims[] = {claims::finite_output, claims::generic_decisions,
                                                 claims::inside_origin, claims::nearest_root};

}  // namespace rayrobust::kernels
