// The ray-box variants (see registry.hpp).
#pragma once

#include "rayrobust/kernels/aabb.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

inline constexpr BoundedVariant<AabbHit, geom::Aabb> aabb_variants[] = {
    {"aabb.slab", RAYROBUST_KERNEL(aabb_slab), aabb_slab_claims},
    {"aabb.textbook", RAYROBUST_PLAIN(aabb_textbook), aabb_published_claims},
    {"aabb.williams", RAYROBUST_PLAIN(aabb_williams), aabb_published_claims},
    {"aabb.minmax_std", RAYROBUST_PLAIN(aabb_minmax_std), aabb_published_claims},
    {"aabb.minmax_fmin", RAYROBUST_PLAIN(aabb_minmax_fmin), aabb_published_claims},
    {"aabb.pbrt", RAYROBUST_PLAIN(aabb_pbrt), aabb_pbrt_claims},
    {"aabb.pbrt_invdir", RAYROBUST_PLAIN(aabb_pbrt_invdir), aabb_pbrt_claims},
    {"aabb.robust", RAYROBUST_PLAIN(aabb_robust), aabb_conservative_claims},
};

inline constexpr BoundedVariant<AabbHit, geom::Aabb> aabb_wrong_variants[] = {
    {"aabb.wrong.no_far_test", RAYROBUST_DEFECT(aabb_slab, AabbDefect::no_far_test),
     aabb_slab_claims, "aabb.slab", "the t_far > 0 test forgotten: a box behind the ray is hit",
     "generic_decisions"},
    {"aabb.wrong.near_only", RAYROBUST_DEFECT(aabb_slab, AabbDefect::near_only), aabb_slab_claims,
     "aabb.slab", "t_near reported whatever its sign: from inside, the entry behind the origin",
     "nearest_root"},
    {"aabb.wrong.uncorrected_far", RAYROBUST_PLAIN(aabb_robust_uncorrected),
     aabb_conservative_claims, "aabb.robust",
     "aabb.robust without Ize's 1 + 2 gamma(3) on the far parameter: a ray touching an edge "
     "is lost to rounding",
     "conservative"},
};

}  // namespace rayrobust::kernels
