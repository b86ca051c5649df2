// The ray-cylinder variants (see registry.hpp).
#pragma once

#include "rayrobust/kernels/cylinder.hpp"
#include "rayrobust/kernels/running_error.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

inline constexpr BoundedVariant<CylinderHit, geom::Cylinder> cylinder_variants[] = {
    {"cylinder.slab", RAYROBUST_KERNEL(cylinder_slab), cylinder_slab_claims},
};

// The correct kernel evaluated on Running: its t bound (t_accuracy_running).
inline constexpr RunningKernel<CylinderHit, geom::Cylinder> cylinder_running_kernels[] = {
    {"cylinder.slab", RAYROBUST_RUNNING(cylinder_slab)},
};

inline constexpr BoundedVariant<CylinderHit, geom::Cylinder> cylinder_wrong_variants[] = {
    {"cylinder.wrong.infinite", RAYROBUST_DEFECT(cylinder_slab, CylinderDefect::ignore_slab),
     cylinder_slab_claims, "cylinder.slab", "the caps never tested: the infinite cylinder",
     "generic_decisions"},
    {"cylinder.wrong.seed_back_test",
     RAYROBUST_DEFECT(cylinder_slab, CylinderDefect::seed_back_test), cylinder_slab_claims,
     "cylinder.slab", "the seed's printed back test (alpha > bmin for alpha < fmax)",
     "generic_decisions"},
    {"cylinder.wrong.exit_point", RAYROBUST_DEFECT(cylinder_slab, CylinderDefect::exit_point),
     cylinder_slab_claims, "cylinder.slab", "the leaving point returned from outside",
     "nearest_root"},
    {"cylinder.wrong.no_inside", RAYROBUST_DEFECT(cylinder_slab, CylinderDefect::no_inside),
     cylinder_slab_claims, "cylinder.slab", "only the entering point: a ray starting inside misses",
     "inside_origin"},
};

}  // namespace rayrobust::kernels
