// The ray-plane (`plane`) and line-plane (`line`) variants (see registry.hpp).
#pragma once

#include "rayrobust/kernels/plane.hpp"
#include "rayrobust/kernels/plane_wrong.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

inline constexpr PlainVariant<PlaneHit, geom::Plane> plane_variants[] = {
    {"plane.ray", RAYROBUST_PLAIN(plane_ray), plane_ray_claims},
    {"plane.signs", RAYROBUST_PLAIN(plane_ray_signs), plane_ray_claims},
};

inline constexpr PlainVariant<PlaneHit, geom::Plane> plane_wrong_variants[] = {
    {"plane.wrong.stray_branch", RAYROBUST_PLAIN(wrong::plane_stray_branch), plane_ray_claims,
     "plane.ray", "the seed's stray hit in the alpha < 0 branch: a hit behind the origin",
     "generic_decisions"},
    {"plane.wrong.no_parallel_check", RAYROBUST_PLAIN(wrong::plane_no_parallel_check),
     plane_ray_claims, "plane.ray",
     "no u.n == 0 test and no finite guard: a parallel ray hits at t = inf", "finite_output"},
};

inline constexpr PlainVariant<PlaneHit, geom::Plane> line_variants[] = {
    {"line.plane", RAYROBUST_PLAIN(line_plane), plane_claims},
};

inline constexpr PlainVariant<PlaneHit, geom::Plane> line_wrong_variants[] = {
    {"line.wrong.as_ray", RAYROBUST_PLAIN(wrong::line_as_ray), plane_claims, "line.plane",
     "the line treated as a ray: t < 0 rejected", "generic_decisions"},
    {"line.wrong.offset_sign", RAYROBUST_PLAIN(wrong::line_offset_sign), plane_claims, "line.plane",
     "the offset's sign flipped: the mirror plane x.n = -d is hit", "plane_point"},
};

}  // namespace rayrobust::kernels
