// The ray-convex polyhedron variants (see registry.hpp).
#pragma once

#include "rayrobust/kernels/convex.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

inline constexpr BoundedVariant<ConvexHit, geom::ConvexPolyhedron> convex_variants[] = {
    {"convex.kay_kajiya", RAYROBUST_KERNEL(convex_kay_kajiya), convex_kay_kajiya_claims},
};

inline constexpr BoundedVariant<ConvexHit, geom::ConvexPolyhedron> convex_wrong_variants[] = {
    {"convex.wrong.seed_printed", RAYROBUST_DEFECT(convex_kay_kajiya, ConvexDefect::seed_printed),
     convex_kay_kajiya_claims, "convex.kay_kajiya",
     "the back-face test as printed (alpha > bmin inside alpha < bmin)", "generic_decisions"},
    {"convex.wrong.parallel_as_front",
     RAYROBUST_DEFECT(convex_kay_kajiya, ConvexDefect::parallel_as_front), convex_kay_kajiya_claims,
     "convex.kay_kajiya", "s <= 0 taken as a front face: parallel faces divide by zero",
     "parallel_decisions"},
    {"convex.wrong.outside_only", RAYROBUST_DEFECT(convex_kay_kajiya, ConvexDefect::outside_only),
     convex_kay_kajiya_claims, "convex.kay_kajiya",
     "only the entering alpha: a ray starting inside misses", "inside_origin"},
};

}  // namespace rayrobust::kernels
