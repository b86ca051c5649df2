// Deliberately wrong ray-box variants. Each carries a single defect of a kind found in
// real code; the verifier must flag every one of them by breaking the claim named in
// the registry. They are registered apart and never appear in the default campaign.
#pragma once

#include "rayrobust/kernels/aabb.hpp"

namespace rayrobust::kernels::wrong {

// The t_far > 0 test forgotten, as in bounding-volume code that only asks whether the
// line meets the box: a box wholly behind the origin is hit, at a negative t_near (a
// false hit on ordinary misses). Breaks generic_decisions.
template <class T>
constexpr AabbHit<T> aabb_no_far_test(const geom::Ray<T>& ray, const geom::Aabb<T>& box) {
  return aabb_slab<T, AabbDefect::no_far_test>(ray, box);
}

// t_near reported whatever its sign, as in renderers that trace only from outside: a
// ray starting inside the box is given the entry point behind its origin (the other
// end of the interval). Breaks nearest_root on inside_origin cases.
template <class T>
constexpr AabbHit<T> aabb_near_only(const geom::Ray<T>& ray, const geom::Aabb<T>& box) {
  return aabb_slab<T, AabbDefect::near_only>(ray, box);
}

}  // namespace rayrobust::kernels::wrong
