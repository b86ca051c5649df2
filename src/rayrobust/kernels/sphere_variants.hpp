// The ray-sphere variants (see registry.hpp).
#pragma once

#include "rayrobust/kernels/running_error.hpp"
#include "rayrobust/kernels/sphere.hpp"
#include "rayrobust/kernels/sphere_wrong.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

inline constexpr BoundedVariant<SphereHit, geom::Sphere> sphere_variants[] = {
    {"sphere.buss", RAYROBUST_KERNEL(sphere_buss), sphere_claims},
    {"sphere.naive", RAYROBUST_KERNEL(sphere_naive), sphere_claims},
    {"sphere.press", RAYROBUST_KERNEL(sphere_press), sphere_claims},
    {"sphere.hearn_baker", RAYROBUST_KERNEL(sphere_hearn_baker), sphere_claims},
    {"sphere.hearn_baker_press", RAYROBUST_KERNEL(sphere_hearn_baker_press), sphere_claims},
};

// The correct kernels evaluated on Running: their t bounds (t_accuracy_running).
inline constexpr RunningKernel<SphereHit, geom::Sphere> sphere_running_kernels[] = {
    {"sphere.buss", RAYROBUST_RUNNING(sphere_buss)},
    {"sphere.naive", RAYROBUST_RUNNING(sphere_naive)},
    {"sphere.press", RAYROBUST_RUNNING(sphere_press)},
    {"sphere.hearn_baker", RAYROBUST_RUNNING(sphere_hearn_baker)},
    {"sphere.hearn_baker_press", RAYROBUST_RUNNING(sphere_hearn_baker_press)},
};

inline constexpr BoundedVariant<SphereHit, geom::Sphere> sphere_wrong_variants[] = {
    {"sphere.wrong.naive_no_inside", RAYROBUST_PLAIN(wrong::sphere_naive_no_inside), sphere_claims,
     "sphere.naive", "only the near root: a ray starting inside misses", "inside_origin"},
    {"sphere.wrong.press_far_root", RAYROBUST_PLAIN(wrong::sphere_press_far_root), sphere_claims,
     "sphere.press", "the larger positive root returned", "nearest_root"},
    {"sphere.wrong.buss_sign_error", RAYROBUST_PLAIN(wrong::sphere_buss_sign_error), sphere_claims,
     "sphere.buss", "alpha computed with the wrong sign", "generic_decisions"},
};

}  // namespace rayrobust::kernels
