// Deliberately wrong ray-convex polyhedron variants. Each carries a single defect of a
// kind found in real code (the first one is printed in the seed); the verifier must
// flag every one of them by breaking the claim named in the registry. They are
// registered apart and never appear in the default campaign.
#pragma once

#include "rayrobust/kernels/convex.hpp"

namespace rayrobust::kernels::wrong {

// The seed's incremental form as printed (slides 17-22): the back-face branch tests
// `alpha < 0 || alpha > bmin` inside `alpha < bmin`, so its second half never fires.
// A back face met after the front face that decides fmax is never compared with fmax:
// a line that leaves before it enters is a hit at fmax whenever that front face comes
// first in the list (a false hit on ordinary misses).
template <class T>
constexpr ConvexHit<T> convex_seed_printed(const geom::Ray<T>& ray,
                                           const geom::ConvexPolyhedron<T>& poly) {
  return convex_kay_kajiya<T, ConvexDefect::seed_printed>(ray, poly);
}

// The front-face test written s <= 0, as in the seed's parallel case printed with <=:
// a face exactly parallel to the ray divides by zero. With the origin inside its
// half-space, alpha = +infinity exceeds bmin (false miss); outside it, -infinity is
// ignored (false hit).
template <class T>
constexpr ConvexHit<T> convex_parallel_as_front(const geom::Ray<T>& ray,
                                                const geom::ConvexPolyhedron<T>& poly) {
  return convex_kay_kajiya<T, ConvexDefect::parallel_as_front>(ray, poly);
}

// Only the entering alpha, as in renderers that trace only from outside: a ray whose
// origin is inside misses.
template <class T>
constexpr ConvexHit<T> convex_outside_only(const geom::Ray<T>& ray,
                                           const geom::ConvexPolyhedron<T>& poly) {
  return convex_kay_kajiya<T, ConvexDefect::outside_only>(ray, poly);
}

}  // namespace rayrobust::kernels::wrong
