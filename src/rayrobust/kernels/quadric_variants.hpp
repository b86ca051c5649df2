// The ray-quadric variants (see registry.hpp).
#pragma once

#include "rayrobust/kernels/quadric.hpp"
#include "rayrobust/kernels/quadric_wrong.hpp"
#include "rayrobust/kernels/running_error.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

inline constexpr PlainVariant<QuadricHit, geom::Quadric> quadric_variants[] = {
    {"quadric.naive", RAYROBUST_PLAIN(quadric_naive), quadric_naive_claims},
    {"quadric.stable", RAYROBUST_PLAIN(quadric_stable), quadric_stable_claims},
};

// The correct kernels evaluated on Running: their t bounds (t_accuracy_running).
inline constexpr RunningKernel<QuadricHit, geom::Quadric> quadric_running_kernels[] = {
    {"quadric.naive", RAYROBUST_RUNNING_PLAIN(quadric_naive)},
    {"quadric.stable", RAYROBUST_RUNNING_PLAIN(quadric_stable)},
};

inline constexpr PlainVariant<QuadricHit, geom::Quadric> quadric_wrong_variants[] = {
    {"quadric.wrong.naive_no_linear", RAYROBUST_PLAIN(wrong::quadric_naive_no_linear),
     quadric_naive_claims, "quadric.naive", "no a == 0 branch: planes are missed",
     "generic_decisions"},
    {"quadric.wrong.stable_far_root", RAYROBUST_PLAIN(wrong::quadric_stable_far_root),
     quadric_stable_claims, "quadric.stable", "q / a taken as the smaller root", "nearest_root"},
    {"quadric.wrong.naive_b_sign", RAYROBUST_PLAIN(wrong::quadric_naive_b_sign),
     quadric_naive_claims, "quadric.naive", "b computed with the wrong sign", "generic_decisions"},
};

}  // namespace rayrobust::kernels
