// The ray-sphere variants (see registry.hpp).
#pragma once

#include "rayrobust/kernels/sphere.hpp"
#include "rayrobust/kernels/sphere_wrong.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

using SphereKernels = KernelTypes<SphereHit, geom::Sphere>;
template <class T>
using SphereKernel = SphereKernels::Plain<T>;
using SphereVariant = Variant<SphereKernels::Plain, SphereKernels::Bounded>;

inline constexpr SphereVariant sphere_variants[] = {
    {"sphere.buss", RAYROBUST_KERNEL(sphere_buss), sphere_buss_claims},
    {"sphere.naive", RAYROBUST_KERNEL(sphere_naive), sphere_naive_claims},
    {"sphere.press", RAYROBUST_KERNEL(sphere_press), sphere_press_claims},
    {"sphere.hearn_baker", RAYROBUST_KERNEL(sphere_hearn_baker), sphere_hearn_baker_claims},
    {"sphere.hearn_baker_press", RAYROBUST_KERNEL(sphere_hearn_baker_press),
     sphere_hearn_baker_press_claims},
};

inline constexpr SphereVariant sphere_wrong_variants[] = {
    {"sphere.wrong.naive_no_inside", RAYROBUST_PLAIN(wrong::sphere_naive_no_inside),
     sphere_naive_claims, "sphere.naive", "only the near root: a ray starting inside misses",
     "inside_origin"},
    {"sphere.wrong.press_far_root", RAYROBUST_PLAIN(wrong::sphere_press_far_root),
     sphere_press_claims, "sphere.press", "the larger positive root returned", "nearest_root"},
    {"sphere.wrong.buss_sign_error", RAYROBUST_PLAIN(wrong::sphere_buss_sign_error),
     sphere_buss_claims, "sphere.buss", "alpha computed with the wrong sign", "generic_decisions"},
};

}  // namespace rayrobust::kernels
