// The `secondary` class of the triangle family: a primary ray hits a triangle, a
// secondary ray (reflection, shadow ray to a point light, or transmission into a closed
// object) is spawned from the float hit point under an epsilon policy, and the
// outcome says whether the policy defended it.
//
// Outcomes (per case, kernel and policy point; the nearest hit reported wins):
//  - self_hit: the nearest hit the secondary ray reports is the triangle it left. A
//    line meets a plane once, at the spawn point, so a ray leaving a flat primitive
//    has no genuine hit on it: every such report is a self-hit. Whether the spawned
//    origin, exactly as given, lies past the plane is counted apart
//    (counter origin_not_past_plane, the exact side of the float origin).
//  - lost_contact: the case has a nearby surface S2 (a parallel surface at exact
//    distance delta on the side the ray leaves for; a thin shell behind, for
//    transmission; a wall meeting the triangle's edge line at a corner, delta from the
//    hit point, between it and the light, for shadow rays), the exact ray from the
//    computed hit point p in the computed direction (the float values as given, before
//    any policy) meets S2, and the defended ray reports no hit on it.
//  - correct_hit: S2 reported where contact is genuine; correct_miss: nothing reported
//    where there is nothing to hit; boundary: the exact ray from p does not meet S2
//    (delta below the hit point's own error): either answer is accepted.
// Margin bucket: log2(delta / scale) for cases with S2, no_margin_bucket ("none")
// without. Strata: the scene scale 2^-20 .. 2^30 and the distance from the origin.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/triangle.hpp"
#include "rayrobust/policy/policy.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/family.hpp"
#include "rayrobust/verify/secondary_strata.hpp"

namespace rayrobust::verify {


template <fp::Scalar T>
struct TriangleSecondaryCase {
  geom::Triangle<T> surface;
  geom::Ray<T> primary;  // aimed at the surface's interior; direction of unit length
  SpawnKind spawn = SpawnKind::reflect;
  geom::Vec3<T> light{};  // shadow rays
  NearbyKind nearby = NearbyKind::none;
  geom::Triangle<T> near_surface{};
  int scale_log2 = 0, distance_log2 = 0, delta_log2 = 0;
};

template <fp::Scalar T>
TriangleSecondaryCase<T> generate_triangle_secondary(std::uint64_t seed, std::uint64_t index);

template <fp::Scalar T>
nlohmann::json secondary_case_json(const TriangleSecondaryCase<T>& c, const CaseOrigin& origin);
bool is_secondary_case(const nlohmann::json& j);
void replay_triangle_secondary(const nlohmann::json& case_file, std::ostream& out);

// Cases [begin, end) for each named correct triangle variant under each policy point.
UnitResult run_triangle_secondary(std::uint64_t seed, const std::string& scalar,
                                  std::uint64_t begin, std::uint64_t end,
                                  const std::vector<std::string>& variant_names,
                                  const std::vector<policy::Policy>& policies);

// What the kernel's primary hit gives every policy: the hit point both ways (o + t d,
// and from the barycentrics with pbrt-v4's error box), the unit normal and the
// secondary direction.
template <fp::Scalar T>
struct Spawn {
  bool primary_hit = false;
  geom::Vec3<T> p_param{}, p_bary{}, err{};
  geom::Vec3<T> normal{};  // unit geometric normal, on the side the secondary ray leaves for
  geom::Vec3<T> param_direction{}, bary_direction{};  // from p_param, from p_bary (shadow rays differ)
  T param_t_max = 0, bary_t_max = 0;  // shadow rays: the distance to the light; else +inf
  int contact_param = 0, contact_bary = 0;  // exact: S2 met from p (1), not met (0); no S2 (-1)
};

// What one policy point did with one case.
template <fp::Scalar T>
struct SpawnResult {
  geom::Ray<T> ray{};  // the defended secondary ray
  T t_min = 0, t_max = 0;
  bool hit_surface = false, hit_near = false;
  T t_surface = 0, t_near = 0;
  Outcome outcome = Outcome::correct_miss;
  int origin_side = 0;  // exact: +1 strictly past the plane on the side the ray leaves for
};

template <fp::Scalar T>
Spawn<T> spawn(const TriangleSecondaryCase<T>& c, std::string_view variant);
template <fp::Scalar T>
SpawnResult<T> defend(const TriangleSecondaryCase<T>& c, const Spawn<T>& s,
                      std::string_view variant, const policy::Policy& p);

}  // namespace rayrobust::verify
