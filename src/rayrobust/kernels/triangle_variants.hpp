// The ray-triangle variants (see registry.hpp).
#pragma once

#include "rayrobust/kernels/triangle.hpp"
#include "rayrobust/kernels/triangle_wrong.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

using TriangleVariant = BoundedVariant<TriangleHit, geom::Triangle>;
template <class T>
using TriangleKernel = TriangleVariant::Kernel<T>;

inline constexpr TriangleVariant triangle_variants[] = {
    {"triangle.buss", RAYROBUST_KERNEL(buss), buss_claims},
    {"triangle.moller_trumbore", RAYROBUST_KERNEL(moller_trumbore), moller_trumbore_claims},
    {"triangle.woop_watertight", RAYROBUST_KERNEL(woop_watertight), woop_watertight_claims},
};

inline constexpr TriangleVariant triangle_wrong_variants[] = {
    {"triangle.wrong.buss_sign_error", RAYROBUST_PLAIN(wrong::buss_sign_error), buss_claims,
     "triangle.buss", "u_gamma computed with the wrong sign", "generic_decisions"},
    {"triangle.wrong.buss_no_parallel_check", RAYROBUST_PLAIN(wrong::buss_no_parallel_check),
     buss_claims, "triangle.buss", "no test for u.n == 0; rejections written as x < 0",
     "finite_output"},
    {"triangle.wrong.moller_trumbore_no_t_check",
     RAYROBUST_PLAIN(wrong::moller_trumbore_no_t_check), moller_trumbore_claims,
     "triangle.moller_trumbore", "the t > 0 test forgotten", "generic_decisions"},
    {"triangle.wrong.woop_strict_edge", RAYROBUST_PLAIN(wrong::woop_strict_edge),
     woop_watertight_claims, "triangle.woop_watertight",
     "strict <= 0 instead of < 0 on the edge opposite v2", "watertight"},
    {"triangle.wrong.woop_strict_edge_v0", RAYROBUST_PLAIN(wrong::woop_strict_edge_v0),
     woop_watertight_claims, "triangle.woop_watertight",
     "strict <= 0 instead of < 0 on the edge opposite v0, where no shared edge sat before the "
     "vertex order was drawn",
     "watertight"},
    {"triangle.wrong.woop_edge_from_vertex", RAYROBUST_PLAIN(wrong::woop_edge_from_vertex),
     woop_watertight_claims, "triangle.woop_watertight",
     "each edge function as (b - a) x (0 - a) from the edge's first vertex: a shared edge rounds "
     "differently in its two triangles",
     "watertight"},
    {"triangle.wrong.moller_trumbore_det_epsilon",
     RAYROBUST_DEFECT(moller_trumbore, MollerTrumboreDefect::det_epsilon), moller_trumbore_claims,
     "triangle.moller_trumbore", "the published absolute epsilon 1e-6 on the determinant",
     "scaled_decisions"},
    {"triangle.wrong.moller_trumbore_baked_tmin",
     RAYROBUST_DEFECT(moller_trumbore, MollerTrumboreDefect::baked_tmin), moller_trumbore_claims,
     "triangle.moller_trumbore", "t > 1e-4 instead of t > 0: near hits lost", "generic_decisions"},
    {"triangle.wrong.moller_trumbore_t_scaled",
     RAYROBUST_DEFECT(moller_trumbore, MollerTrumboreDefect::t_scaled), moller_trumbore_claims,
     "triangle.moller_trumbore", "t off by a relative 1e-6 (float) or 1e-12 (double)",
     "t_accuracy"},
    {"triangle.wrong.moller_trumbore_reciprocal_t",
     RAYROBUST_DEFECT(moller_trumbore, MollerTrumboreDefect::reciprocal_t), moller_trumbore_claims,
     "triangle.moller_trumbore",
     "t times 1/det with no finite test: a subnormal determinant gives a hit at t = inf",
     "finite_output"},
    {"triangle.wrong.moller_trumbore_b_order",
     RAYROBUST_DEFECT(moller_trumbore, MollerTrumboreDefect::b_order), moller_trumbore_claims,
     "triangle.moller_trumbore", "the barycentrics returned as {b1, b0, b2}", "b_accuracy"},
};

}  // namespace rayrobust::kernels
