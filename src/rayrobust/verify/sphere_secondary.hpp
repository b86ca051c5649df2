// The `secondary` class of the sphere family, after the triangle's
// (triangle_secondary.hpp): a primary ray hits a sphere from outside, a secondary ray
// (reflection, shadow ray to a point light above the local horizon, or transmission
// into the sphere) is spawned from the float hit point under an epsilon policy, and the
// outcome says whether the policy defended it. Unlike a plane, a sphere has a genuine
// second hit for transmission: the far side.
//
// Hit points: p = o + t d for the policies that keep the origin (none, tmin_*), with the
// normal (p - c) / |p - c|; for the offsetting policies pbrt-v4's reprojection
// (Sphere::Intersect / InteractionFromIntersection: p_local = p - c scaled by
// r / |p_local|, error gamma(5) |p_local| per coordinate) with normal p_local / r, both
// flipped to the side the secondary ray leaves for (out for reflection and shadow rays,
// in for transmission).
//
// Outcomes (per case, kernel and policy point):
//  - self_hit: the nearest hit the secondary ray reports on the sphere is not a genuine
//    one. Reflection and shadow rays leave a convex surface from outside and have no
//    genuine hit on it: any hit (before the light) is a self-hit. Transmission: a hit
//    whose t is nearer to the exact near root (the spawn point) than to the exact far
//    root of the spawned float ray as given (oracle::judge_sphere).
//  - lost_contact: the case has a nearby surface S2 (a concentric shell: inside, at
//    r - delta, for transmission; enclosing, at r + delta, for reflection and shadow
//    rays), the exact ray from the computed hit point p in the computed direction meets
//    S2 at its genuine root (entering the inner shell, leaving the enclosing one, before
//    the light), and the defended ray does not report that root first. Transmission
//    without S2: the far side of the sphere is the genuine hit, and a ray that reports
//    no hit on it has lost contact.
//  - correct_hit: the genuine hit reported first (S2's genuine root; for transmission
//    without S2 the far side); correct_miss: nothing reported where there is nothing to
//    hit; boundary: the exact ray from p does not meet S2 at its genuine root (p lies
//    past S2 by its own error): either answer is accepted.
// Margin bucket: log2(delta / scale) with S2, no_margin_bucket without. Strata: as the
// triangle's (secondary_strata.hpp).
//
// Counters: origin_not_past_surface (the exact side of the defended origin, relative
// to the side the ray leaves for, is not strictly that side); for offset_error_bound
// (and its wrong twin) bound_checked and bound_misses_sphere (the exact check that the
// error box meets the sphere).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/sphere.hpp"
#include "rayrobust/policy/policy.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/family.hpp"
#include "rayrobust/verify/secondary_strata.hpp"

namespace rayrobust::verify {

template <fp::Scalar T>
struct SphereSecondaryCase {
  geom::Sphere<T> surface;
  geom::Ray<T> primary;  // from outside, aimed at the surface; direction of unit length
  SpawnKind spawn = SpawnKind::reflect;
  geom::Vec3<T> light{};  // shadow rays
  NearbyKind nearby = NearbyKind::none;  // none, shell (transmission) or enclosing
  geom::Sphere<T> near_surface{};        // concentric with surface
  int scale_log2 = 0, distance_log2 = 0, delta_log2 = 0;
};

template <fp::Scalar T>
SphereSecondaryCase<T> generate_sphere_secondary(std::uint64_t seed, std::uint64_t index);

template <fp::Scalar T>
nlohmann::json sphere_secondary_case_json(const SphereSecondaryCase<T>& c, const CaseOrigin& origin);
bool is_sphere_secondary_case(const nlohmann::json& j);
void replay_sphere_secondary(const nlohmann::json& case_file, std::ostream& out);

// Cases [begin, end) for each named correct sphere variant under each policy point.
UnitResult run_sphere_secondary(std::uint64_t seed, const std::string& scalar,
                                std::uint64_t begin, std::uint64_t end,
                                const std::vector<std::string>& variant_names,
                                const std::vector<policy::Policy>& policies);

// What the kernel's primary hit gives every policy: the hit point both ways (o + t d,
// and reprojected with its error box), the normals and the secondary directions.
template <fp::Scalar T>
struct SphereSpawn {
  bool primary_hit = false;
  geom::Vec3<T> p_param{}, p_proj{}, err{};
  geom::Vec3<T> param_normal{}, proj_normal{};  // unit-ish, on the side the ray leaves for
  geom::Vec3<T> param_direction{}, proj_direction{};
  T param_t_max = 0, proj_t_max = 0;  // shadow rays: the distance to the light; else +inf
  int contact_param = 0, contact_proj = 0;  // exact: S2 met from p (1), not met (0); no S2 (-1)
};

template <fp::Scalar T>
struct SphereSpawnResult {
  geom::Ray<T> ray{};  // the defended secondary ray
  T t_min = 0, t_max = 0;
  bool hit_surface = false, self_hit = false, hit_near = false;
  T t_surface = 0, t_near = 0;
  Outcome outcome = Outcome::correct_miss;
  int origin_side = 0;  // exact: +1 strictly on the side the ray leaves for
};

template <fp::Scalar T>
SphereSpawn<T> spawn(const SphereSecondaryCase<T>& c, std::string_view variant);
template <fp::Scalar T>
SphereSpawnResult<T> defend(const SphereSecondaryCase<T>& c, const SphereSpawn<T>& s,
                            std::string_view variant, const policy::Policy& p);

// pbrt-v4's reprojection of a computed sphere hit point onto the surface, with its error
// bound (exposed for tests).
template <fp::Scalar T>
struct ReprojectedPoint {
  geom::Vec3<T> p, p_local, err;
};
template <fp::Scalar T>
ReprojectedPoint<T> reproject(const geom::Sphere<T>& s, const geom::Vec3<T>& p);

}  // namespace rayrobust::verify
