// Deliberately wrong ray-cylinder variants. Each carries a single defect of a kind found
// in real code (or printed in the seed); the verifier must flag every one of them by
// breaking the claim named in the registry. They are registered apart and never appear
// in the default campaign.
#pragma once

#include "rayrobust/kernels/cylinder.hpp"

namespace rayrobust::kernels::wrong {

// The caps never tested: the infinite cylinder. Rays passing above or below the caps
// through the infinite cylinder are false hits; rays entering through a cap are hit at
// the side instead (a t too large or too small).
template <class T>
constexpr CylinderHit<T> cylinder_infinite(const geom::Ray<T>& ray, const geom::Cylinder<T>& c) {
  return cylinder_slab<T, CylinderDefect::ignore_slab>(ray, c);
}

// The seed's printed back-face test, `if (alpha < 0 || alpha > bmin)` inside
// `if (alpha < bmin)`: a back parameter before fmax is accepted, so a ray that leaves
// the infinite cylinder before it enters the slab (passing the cylinder outside its
// caps, diagonally) is a false hit.
template <class T>
constexpr CylinderHit<T> cylinder_seed_back_test(const geom::Ray<T>& ray,
                                                 const geom::Cylinder<T>& c) {
  return cylinder_slab<T, CylinderDefect::seed_back_test>(ray, c);
}

// The final choice with fmax and bmin swapped, alpha = bmin > 0 ? bmin : miss: from
// outside, the point where the ray leaves the solid, the far side.
template <class T>
constexpr CylinderHit<T> cylinder_exit_point(const geom::Ray<T>& ray, const geom::Cylinder<T>& c) {
  return cylinder_slab<T, CylinderDefect::exit_point>(ray, c);
}

// Only the entering point tried, as renderers that trace only from outside: a ray
// starting inside misses.
template <class T>
constexpr CylinderHit<T> cylinder_no_inside(const geom::Ray<T>& ray, const geom::Cylinder<T>& c) {
  return cylinder_slab<T, CylinderDefect::no_inside>(ray, c);
}

}  // namespace rayrobust::kernels::wrong
