// The ray-bilinear patch variants (see registry.hpp).
#pragma once

#include "rayrobust/kernels/bilinear.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

inline constexpr BoundedVariant<BilinearHit, geom::BilinearPatch> bilinear_variants[] = {
    {"bilinear.reshetov", RAYROBUST_KERNEL(bilinear_reshetov), bilinear_reshetov_claims},
    {"bilinear.two_triangles", RAYROBUST_KERNEL(bilinear_two_triangles),
     bilinear_two_triangles_claims},
};

inline constexpr BoundedVariant<BilinearHit, geom::BilinearPatch> bilinear_wrong_variants[] = {
    {"bilinear.wrong.no_v_test", RAYROBUST_DEFECT(bilinear_reshetov, BilinearDefect::no_v_test),
     bilinear_reshetov_claims, "bilinear.reshetov",
     "the test 0 <= v <= 1 forgotten: a ray crossing a rule line beyond the edges v = 0 or "
     "v = 1 is a hit",
     "generic_decisions"},
    {"bilinear.wrong.first_root", RAYROBUST_DEFECT(bilinear_reshetov, BilinearDefect::first_root),
     bilinear_reshetov_claims, "bilinear.reshetov",
     "the first root in the square kept, not the nearer: the far crossing of a twisted patch",
     "bilinear_nearest_root"},
};

}  // namespace rayrobust::kernels
