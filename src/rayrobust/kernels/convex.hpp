// Ray-convex polyhedron kernels, for any scalar T (float and double are registered).
//
// Contract: the ray is {p + t u : t > 0}, u of any length; the polyhedron is the closed
// set {x : x . n_i <= d_i, i < count} (geom/convex.hpp), possibly unbounded or empty.
// The result is the nearest t > 0 at which the ray meets the polyhedron's surface: where
// it enters, or, when the origin is inside, where it leaves (an unbounded polyhedron the
// ray never leaves is a miss), with the index of that face (where several faces meet there,
// the lowest index: a face replaces the one kept only at a strictly larger entering, or
// smaller leaving, parameter; claimed on grid cases, grid_values). Every comparison is written
// so that a NaN is a miss; no epsilon is applied by default. The kernel also takes
// Bounds (t_min, a face tolerance, the conservative slab test: defined above the
// kernel). The exact semantics every kernel is judged by are in
// oracle/convex_verdict.hpp.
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
// Claims (at the end): finite_output, generic_decisions, inside_origin, nearest_root,
// parallel_decisions, overflow_no_false_hit and t_accuracy.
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
//    their products: such hits are reported as misses (finite_or_miss, and the test of g
//    and s), never as hits.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "rayrobust/geom/convex.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/kernels/bounds.hpp"
#include "rayrobust/kernels/claim.hpp"
#include "rayrobust/kernels/error_bound.hpp"
#include "rayrobust/kernels/hit.hpp"

namespace rayrobust::kernels {

template <class T>
struct ConvexHit {
  bool hit = false;
  T t{};
  int face = -1;  // the face entered (or left, from inside)
};

// The single defects of the deliberately wrong variants, each of a kind found in real
// code; `none` for the correct kernel. The registry (convex_variants.hpp) names the
// claim the verifier must find broken for each.
enum class ConvexDefect {
  none,
  // The seed's incremental form as printed (slides 17-22): the back-face branch tests
  // `alpha < 0 || alpha > bmin` inside `alpha < bmin`, so its second half never fires.
  // A back face met after the front face that decides fmax is never compared with fmax:
  // a line that leaves before it enters is a hit at fmax whenever that front face comes
  // first in the list (a false hit on ordinary misses).
  seed_printed,
  // The front-face test written s <= 0, as in the seed's parallel case printed with <=:
  // a face exactly parallel to the ray divides by zero. With the origin inside its
  // half-space, alpha = +infinity exceeds bmin (false miss); outside it, -infinity is
  // ignored (false hit).
  parallel_as_front,
  // Only the entering alpha, as in renderers that trace only from outside: a ray whose
  // origin is inside misses.
  outside_only,
};

// ---------------------------------------------------------------------------
// Bounds (kernels/bounds.hpp) change decisions only. Every comparison runs on each
// face's reach, its alpha widened by the bounds; t and the face come from the plain
// alphas (fmax, bmin), so a ray a tolerance accepts although fmax > bmin reports fmax,
// where it crosses the last front face's plane.
//  - edge = eps: face i accepts x.n_i <= d_i + eps (|d_i| + |p.n_i|). The gap g_i gains
//    eps times the magnitude its rounding error scales with (the first failure mode
//    above), so eps is a relative error, free of the coordinates' scale and of each
//    face's normalisation. A front face's reach is then earlier and a back face's later
//    by eps (|d_i| + |p.n_i|) / |s_i|; a parallel face accepts g_i >= -eps (|d_i| +
//    |p.n_i|).
//  - conservative: a back reach is multiplied by far_scale (Ize's 1 + 2 gamma(3))
//    whenever it is compared with a front one. Ize's bound holds for axis-aligned faces
//    (n_i = +-e_k: the dot products are exact and alpha carries two roundings); for
//    general faces the dot products add roundings and g_i cancels, and the campaign
//    measures what the factor buys.
//  - t_min: the ray is {t > t_min}: a back face before t_min is a miss, and the hit is
//    fmax if fmax > t_min, else bmin (the ray starts inside and leaves there).
// With Bounds{} the reach is the alpha, the scale 1 and t_min 0: the exact contract's
// code path and results, bit for bit.
// Measured (campaign seed, first 6000 cases of a class): conservative removes the few
// false misses at vertices and edges (float near_vertex 3 -> 0, double near_edge 3 -> 0)
// and more than doubles the false hits there (float near_edge 69 -> 159); for parallel
// faces it changes nothing, since their test has no far parameter.
template <class T, ConvexDefect defect = ConvexDefect::none>
constexpr ConvexHit<T> convex_kay_kajiya(const geom::Ray<T>& ray,
                                         const geom::ConvexPolyhedron<T>& poly,
                                         const Bounds<T>& bounds = {}) {
  const geom::Vec3<T>& p = ray.origin;
  const geom::Vec3<T>& u = ray.direction;
  constexpr T infinity = std::numeric_limits<T>::infinity();
  const T scale = far_scale(bounds);
  T fmax = -infinity, bmin = infinity;               // the line's interval: t and face
  T front_reach = -infinity, back_reach = infinity;  // the same widened: decisions
  int front = -1, back = -1;
  const std::size_t count = std::min(poly.count, poly.normal.size());
  for (std::size_t i = 0; i < count; ++i) {
    const T s = dot(u, poly.normal[i]);
    const T pn = dot(p, poly.normal[i]);
    // d - p.n < 0 exactly when p.n > d, also in IEEE arithmetic (a rounded difference is
    // zero only for equal operands), so this is the seed's parallel test.
    const T g = poly.offset[i] - pn;
    // An overflowed dot product or gap (or a NaN input) leaves the face no trustworthy
    // parameter: d - p . n overflows where p . n does although the exact gap is finite, and
    // the face then seems to impose nothing (measured before this test: false hits at
    // margins up to 2^-3 on near_overflow). The kernel answers a miss instead
    // (overflow_no_false_hit). With g and s finite, alpha and the reach are never NaN.
    if (!(std::isfinite(g) && std::isfinite(s))) return {};
    const T tolerance =
        bounds.edge > T(0) ? bounds.edge * (std::abs(poly.offset[i]) + std::abs(pn)) : T(0);
    const bool is_front = defect == ConvexDefect::parallel_as_front ? s <= T(0) : s < T(0);
    if (s == T(0) && !is_front) {
      if (!(g >= -tolerance)) return {};  // the whole line is outside this face (or NaN)
      continue;
    }
    const T alpha = g / s;
    // s < 0: the tolerance makes the front reach earlier; s > 0: the back reach later.
    const T reach = tolerance > T(0) ? (g + tolerance) / s : alpha;
    if (is_front) {
      if (reach > front_reach) {
        if (reach > back_reach * scale) return {};  // enters after leaving
        front_reach = reach;
      }
      if (alpha > fmax) {
        fmax = alpha;
        front = static_cast<int>(i);
      }
    } else {
      if (reach < back_reach) {
        // The seed prints alpha > bmin here, which cannot hold inside alpha < bmin: a
        // back face before the last front face then goes unchecked.
        const bool leaves_first =
            defect == ConvexDefect::seed_printed ? reach > back_reach : reach * scale < front_reach;
        if (reach < bounds.t_min || leaves_first) return {};  // behind the ray, or before entering
        back_reach = reach;
      }
      if (alpha < bmin) {
        bmin = alpha;
        back = static_cast<int>(i);
      }
    }
  }
  // Enter at fmax when it is ahead; otherwise the origin is inside and the ray leaves
  // at bmin (infinite for an unbounded polyhedron: finite_or_miss makes it a miss).
  if (fmax > bounds.t_min) return finite_or_miss(ConvexHit<T>{true, fmax, front});
  if (defect != ConvexDefect::outside_only && bmin > bounds.t_min)
    return finite_or_miss(ConvexHit<T>{true, bmin, back});
  return {};
}

// convex_kay_kajiya's t error, derived (the claim t_accuracy): a bound in ULPs of T on the
// distance between the kernel's t and the exact t correctly rounded, for one hit, or
// UINT64_MAX where none follows. Each face's parameter alpha_i is computed as the plane
// kernels compute theirs, with an error of at most E_i (error_bound::
// half_space_parameter_error: the origin's slack and the ray's sine to the face are its
// condition). Entering, t' = max of the computed front alphas and t = max of the exact
// ones; with f the face the kernel names and f* the oracle's, t' = alpha'_f >= alpha'_f*
// and t = alpha_f* >= alpha_f, so -E_f* <= t' - t <= E_f; leaving (the origin inside), the
// same with min. Hence |t' - t| <= max(E_f, E_f*), when both faces' sides of the ray are
// certain (else E is infinite) and the kernel enters where the oracle does (a computed
// front face where the oracle's is a back one, or the reverse: no bound).
template <class T>
std::uint64_t convex_kay_kajiya_t_error_ulps(const geom::Ray<T>& ray,
                                             const geom::ConvexPolyhedron<T>& poly, int face,
                                             int exact_face, bool exact_entering, double t_exact) {
  const auto count = static_cast<int>(std::min(poly.count, poly.normal.size()));
  if (face < 0 || face >= count || exact_face < 0 || exact_face >= count) return UINT64_MAX;
  const auto f = static_cast<std::size_t>(face), g = static_cast<std::size_t>(exact_face);
  if ((dot(ray.direction, poly.normal[f]) < T(0)) != exact_entering) return UINT64_MAX;
  const double error =
      std::max(error_bound::half_space_parameter_error(ray, poly.normal[f], poly.offset[f]),
               error_bound::half_space_parameter_error(ray, poly.normal[g], poly.offset[g]));
  return error_bound::ulps_of_absolute<T>(error, t_exact);
}

// Claims, checked by property tests, fuzz targets and every campaign.
inline constexpr Claim convex_kay_kajiya_claims[] = {
    claims::finite_output,         claims::generic_decisions,  claims::inside_origin,
    claims::nearest_root,          claims::parallel_decisions, claims::t_positive,
    claims::grid_decisions,        claims::grid_values,        claims::grid_boundaries,
    claims::overflow_no_false_hit, claims::t_accuracy};

}  // namespace rayrobust::kernels
