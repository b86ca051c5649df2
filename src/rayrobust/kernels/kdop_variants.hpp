// The ray-k-DOP variants (see registry.hpp).
#pragma once

#include "rayrobust/kernels/kdop.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

inline constexpr BoundedVariant<KdopHit, geom::Kdop> kdop_variants[] = {
    {"kdop.slab", RAYROBUST_KERNEL(kdop_slab), slab_set_claims},
    {"kdop.robust", RAYROBUST_PLAIN(kdop_robust), enclosed_slab_claims},
};

inline constexpr BoundedVariant<KdopHit, geom::Kdop> kdop_wrong_variants[] = {
    {"kdop.wrong.unrounded_diagonals", RAYROBUST_PLAIN(kdop_robust_unrounded_diagonals),
     enclosed_slab_claims, "kdop.robust",
     "kdop.robust with the diagonal normals' rounded dot products taken as exact: a ray in a "
     "diagonal face's plane is lost to their rounding",
     "conservative"},
};

}  // namespace rayrobust::kernels
