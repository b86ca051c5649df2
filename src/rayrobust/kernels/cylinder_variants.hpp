// The ray-cylinder variants (see registry.hpp).
#pragma once

#include "rayrobust/kernels/cylinder.hpp"
#include "rayrobust/kernels/cylinder_wrong.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

template <class T>
using CylinderKernel = CylinderHit<T> (*)(const geom::Ray<T>&, const geom::Cylinder<T>&);
using CylinderVariant = Variant<CylinderKernel>;
template <class T>
using CylinderBoundedKernel = CylinderHit<T> (*)(const geom::Ray<T>&, const geom::Cylinder<T>&,
                                                 const Bounds<T>&);

inline constexpr CylinderVariant cylinder_variants[] = {
    {"cylinder.slab", RAYROBUST_BOTH(cylinder_slab), cylinder_slab_claims},
};

// The same kernel taking Bounds (t_min, edge tolerance, conservative slabs): what
// epsilon policies run. The wrong variants have no bounded form.
inline constexpr Variant<CylinderBoundedKernel> cylinder_bounded_variants[] = {
    {"cylinder.slab", RAYROBUST_BOTH(cylinder_slab), {}},
};

inline constexpr CylinderVariant cylinder_wrong_variants[] = {
    {"cylinder.wrong.infinite", RAYROBUST_BOTH(wrong::cylinder_infinite), cylinder_slab_claims,
     "cylinder.slab", "the caps never tested: the infinite cylinder", "generic_decisions"},
    {"cylinder.wrong.seed_back_test", RAYROBUST_BOTH(wrong::cylinder_seed_back_test),
     cylinder_slab_claims, "cylinder.slab",
     "the seed's printed back test (alpha > bmin for alpha < fmax)", "generic_decisions"},
    {"cylinder.wrong.exit_point", RAYROBUST_BOTH(wrong::cylinder_exit_point), cylinder_slab_claims,
     "cylinder.slab", "the leaving point returned from outside", "nearest_root"},
    {"cylinder.wrong.no_inside", RAYROBUST_BOTH(wrong::cylinder_no_inside), cylinder_slab_claims,
     "cylinder.slab", "only the entering point: a ray starting inside misses", "inside_origin"},
};

}  // namespace rayrobust::kernels
