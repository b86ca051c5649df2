// The ray-oriented box variants (see registry.hpp).
#pragma once

#include "rayrobust/kernels/obb.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

inline constexpr BoundedVariant<ObbHit, geom::Obb> obb_variants[] = {
    {"obb.slab", RAYROBUST_KERNEL(obb_slab), slab_set_claims},
    {"obb.projected", RAYROBUST_PLAIN(obb_projected), obb_projected_claims},
    {"obb.robust", RAYROBUST_PLAIN(obb_robust), enclosed_slab_claims},
};

inline constexpr BoundedVariant<ObbHit, geom::Obb> obb_wrong_variants[] = {
    {"obb.wrong.unrotated_error", RAYROBUST_PLAIN(obb_robust_unrotated_error), enclosed_slab_claims,
     "obb.robust",
     "obb.robust with the rotated ray taken as exact: only the slab division's rounding is "
     "covered, and a ray in a rotated face's plane is lost to the rotation's",
     "conservative"},
};

}  // namespace rayrobust::kernels
