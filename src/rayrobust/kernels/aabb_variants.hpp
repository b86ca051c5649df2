// The ray-box variants (see registry.hpp).
#pragma once

#include "rayrobust/kernels/aabb.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

inline constexpr BoundedVariant<AabbHit, geom::Aabb> aabb_variants[] = {
    {"aabb.slab", RAYROBUST_KERNEL(aabb_slab), aabb_slab_claims},
};

inline constexpr BoundedVariant<AabbHit, geom::Aabb> aabb_wrong_variants[] = {
    {"aabb.wrong.no_far_test", RAYROBUST_DEFECT(aabb_slab, AabbDefect::no_far_test),
     aabb_slab_claims, "aabb.slab", "the t_far > 0 test forgotten: a box behind the ray is hit",
     "generic_decisions"},
    {"aabb.wrong.near_only", RAYROBUST_DEFECT(aabb_slab, AabbDefect::near_only), aabb_slab_claims,
     "aabb.slab", "t_near reported whatever its sign: from inside, the entry behind the origin",
     "nearest_root"},
};

}  // namespace rayrobust::kernels
