// The ray-bounding-sphere variants (see registry.hpp).
#pragma once

#include "rayrobust/kernels/bsphere.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

inline constexpr BoundedVariant<BsphereHit, geom::Sphere> bsphere_variants[] = {
    {"bsphere.discriminant", RAYROBUST_KERNEL(bsphere_discriminant), bsphere_claims},
    {"bsphere.projected", RAYROBUST_PLAIN(bsphere_projected), bsphere_claims},
    {"bsphere.cross", RAYROBUST_PLAIN(bsphere_cross), bsphere_claims},
    {"bsphere.robust", RAYROBUST_PLAIN(bsphere_robust), bsphere_conservative_claims},
};

inline constexpr BoundedVariant<BsphereHit, geom::Sphere> bsphere_wrong_variants[] = {
    {"bsphere.wrong.no_inside_test",
     RAYROBUST_DEFECT(bsphere_discriminant, BsphereDefect::no_inside_test), bsphere_claims,
     "bsphere.discriminant",
     "the origin-inside test forgotten: a ray leaving the ball from inside is culled",
     "inside_origin"},
    {"bsphere.wrong.strict_tangent",
     RAYROBUST_DEFECT(bsphere_discriminant, BsphereDefect::strict_tangent), bsphere_claims,
     "bsphere.discriminant", "the discriminant compared strictly: an exact tangent is culled",
     "grid_decisions"},
    {"bsphere.wrong.unbounded", RAYROBUST_PLAIN(bsphere_robust_unbounded),
     bsphere_conservative_claims, "bsphere.robust",
     "bsphere.robust without its error bounds: a tangent ray, or one from an origin on or just "
     "inside the surface, is lost to rounding",
     "conservative"},
};

}  // namespace rayrobust::kernels
