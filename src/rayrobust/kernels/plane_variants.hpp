// The ray-plane (`plane`) and line-plane (`line`) variants (see registry.hpp).
#pragma once

#include "rayrobust/kernels/plane.hpp"
#include "rayrobust/kernels/plane_wrong.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

using PlaneKernels = KernelTypes<PlaneHit, geom::Plane>;
template <class T>
using PlaneKernel = PlaneKernels::Plain<T>;
using PlaneVariant = Variant<PlaneKernels::Plain>;

inline constexpr PlaneVariant plane_variants[] = {
    {"plane.ray", RAYROBUST_PLAIN(plane_ray), plane_ray_claims},
    {"plane.signs", RAYROBUST_PLAIN(plane_ray_signs), plane_ray_signs_claims},
};

inline constexpr PlaneVariant plane_wrong_variants[] = {
    {"plane.wrong.stray_branch", RAYROBUST_PLAIN(wrong::plane_stray_branch), plane_ray_claims,
     "plane.ray", "the seed's stray hit in the alpha < 0 branch: a hit behind the origin",
     "generic_decisions"},
    {"plane.wrong.no_parallel_check", RAYROBUST_PLAIN(wrong::plane_no_parallel_check),
     plane_ray_claims, "plane.ray",
     "no u.n == 0 test and no finite guard: a parallel ray hits at t = inf", "finite_output"},
};

inline constexpr PlaneVariant line_variants[] = {
    {"line.plane", RAYROBUST_PLAIN(line_plane), line_plane_claims},
};

inline constexpr PlaneVariant line_wrong_variants[] = {
    {"line.wrong.as_ray", RAYROBUST_PLAIN(wrong::line_as_ray), line_plane_claims, "line.plane",
     "the line treated as a ray: t < 0 rejected", "generic_decisions"},
    {"line.wrong.offset_sign", RAYROBUST_PLAIN(wrong::line_offset_sign), line_plane_claims,
     "line.plane", "the offset's sign flipped: the mirror plane x.n = -d is hit", "plane_point"},
};

}  // namespace rayrobust::kernels
