// The ray-cylinder variants (see registry.hpp).
#pragma once

#include "rayrobust/kernels/cylinder.hpp"
#include "rayrobust/kernels/cylinder_wrong.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

using CylinderKernels = KernelTypes<CylinderHit, geom::Cylinder>;
template <class T>
using CylinderKernel = CylinderKernels::Plain<T>;
using CylinderVariant = Variant<CylinderKernels::Plain, CylinderKernels::Bounded>;

inline constexpr CylinderVariant cylinder_variants[] = {
    {"cylinder.slab", RAYROBUST_KERNEL(cylinder_slab), cylinder_slab_claims},
};

inline constexpr CylinderVariant cylinder_wrong_variants[] = {
    {"cylinder.wrong.infinite", RAYROBUST_PLAIN(wrong::cylinder_infinite), cylinder_slab_claims,
     "cylinder.slab", "the caps never tested: the infinite cylinder", "generic_decisions"},
    {"cylinder.wrong.seed_back_test", RAYROBUST_PLAIN(wrong::cylinder_seed_back_test),
     cylinder_slab_claims, "cylinder.slab",
     "the seed's printed back test (alpha > bmin for alpha < fmax)", "generic_decisions"},
    {"cylinder.wrong.exit_point", RAYROBUST_PLAIN(wrong::cylinder_exit_point), cylinder_slab_claims,
     "cylinder.slab", "the leaving point returned from outside", "nearest_root"},
    {"cylinder.wrong.no_inside", RAYROBUST_PLAIN(wrong::cylinder_no_inside), cylinder_slab_claims,
     "cylinder.slab", "only the entering point: a ray starting inside misses", "inside_origin"},
};

}  // namespace rayrobust::kernels
