// The `secondary` class, over any surface: a primary ray hits the surface, a secondary
// ray (reflection, shadow ray to a point light, or transmission) is spawned from the
// kernel's float hit point under an epsilon policy, and the outcome says whether the
// policy defended it. Spawning, defending, the run loop, the case file and the replay
// are written once here (driver.hpp), as pbrt-v4 spawns every shape's rays with one
// OffsetRayOrigin(Point3fi, n, w); a surface (secondary/triangle.hpp,
// secondary/sphere.hpp) gives only what is its own.
//
// Hit points: p = o + t d for the policies that keep the origin (none, tmin_*); for the
// offsetting policies the surface's own hit point with its error box (pbrt-v4's
// Point3fi: a triangle's barycentric point, a sphere's reprojection), each with the
// surface's normal there, flipped to the side the secondary ray leaves for.
//
// Outcomes (per case, kernel and policy point; the nearest hit reported wins):
//  - self_hit: the nearest hit the secondary ray reports is on the surface it left and
//    is not a genuine one (the surface decides: every hit on a flat primitive, a hit near
//    the spawn root on a sphere);
//  - lost_contact: the case has a nearby surface S2, the exact ray from the computed hit
//    point in the computed direction (the float values as given, before any policy)
//    meets S2 where contact is genuine, and the defended ray does not report it; for a
//    surface with a genuine far side (a sphere), a transmitted ray without S2 that does
//    not report the far side;
//  - correct_hit: the genuine hit reported first; correct_miss: nothing reported where
//    there is nothing to hit; boundary: the exact ray from p does not meet S2 (p lies
//    past it by its own error): either answer is accepted.
// Margin bucket: log2(delta / scale) with S2, no_margin_bucket without. Strata:
// secondary/strata.hpp.
//
// A Surface hook type gives (see TriangleSurface and SphereSurface):
//   name, Primitive<T>, variants (the family's, spawned from through their bounded forms),
//   nearby_kinds, far_side_genuine,
//   the case-file keys primitive_key, near_key and case_marker, boxed_label (the replay's
//   name of its hit point), counters (the names of its tally counters, by role);
//   generate<T>(seed, index); hit_point(case, hit, p_param) (the error-boxed point and
//   the normals); magnitude(case, p_param) (for tmin_rel); contact(case, origin, dir,
//   t_max) (exact: S2 met); self_hit(case, ray, t) and genuine_near(case, ray, t) (exact:
//   is a reported hit the wrong one); origin_side(case, origin, dir) (exact);
//   count_error_box(tally, case, spawn); primitive_json, primitive_from, points (the
//   coordinates the exact checks read) and check_extent (what else must be finite).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "rayrobust/geom/ray.hpp"
#include "rayrobust/policy/policy.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/family.hpp"
#include "rayrobust/verify/secondary/strata.hpp"

namespace rayrobust::verify::secondary {

// The names of a surface's counters in a tally (results.json), by role, so that readers
// (the report, claims) find them by field, whatever the surface calls them.
struct Counters {
  std::string_view primary_missed = "primary_missed";
  std::string_view origin_not_past = "";  // origins not strictly on the side the ray leaves for
  std::string_view bound_checked = "bound_checked";  // hit points whose error box was checked
  std::string_view bound_contains_exact_hit =
      "";                                      // boxes holding the exact hit ("" if not counted)
  std::string_view bound_misses_surface = "";  // boxes that miss the surface
};

template <class Surface, fp::Scalar T>
struct Case {
  using Primitive = typename Surface::template Primitive<T>;
  Primitive surface{};
  geom::Ray<T> primary{};  // aimed at the surface (from outside a sphere); unit direction
  SpawnKind spawn = SpawnKind::reflect;
  geom::Vec3<T> light{};  // shadow rays
  NearbyKind nearby = NearbyKind::none;
  Primitive near_surface{};
  int scale_log2 = 0, distance_log2 = 0, delta_log2 = 0;
};

// A surface's hit point (Surface::hit_point): the point, its error box (pbrt-v4's
// Point3fi), the surface's normal there, and the normal at the unprojected o + t d.
template <fp::Scalar T>
struct HitPoint {
  geom::Vec3<T> p, err, normal, param_normal;
};

// A hit point a secondary ray can leave from, with what it leaves along.
template <fp::Scalar T>
struct SpawnPoint {
  geom::Vec3<T> p{};
  geom::Vec3<T> normal{};     // unit, on the side the secondary ray leaves for
  geom::Vec3<T> direction{};  // the secondary direction from p
  T t_max = 0;                // shadow rays: the distance to the light; else +inf
  int contact = 0;            // exact: S2 met from p (1), not met (0); no S2 (-1)
};

// What the kernel's primary hit gives every policy: the hit point both ways.
template <fp::Scalar T>
struct Spawn {
  bool primary_hit = false;
  SpawnPoint<T> param;  // o + t d
  SpawnPoint<T> boxed;  // the surface's hit point, within the error box `err`
  geom::Vec3<T> err{};
  // The point a policy spawns from: the boxed one for the policies that offset origins.
  const SpawnPoint<T>& under(const policy::Policy& p) const {
    return policy::offsets_origin(p.kind) ? boxed : param;
  }
};

// What one policy point did with one case.
template <fp::Scalar T>
struct SpawnResult {
  geom::Ray<T> ray{};  // the defended secondary ray
  T t_min = 0, t_max = 0;
  bool hit_surface = false, self_hit = false, hit_near = false;
  T t_surface = 0, t_near = 0;
  Outcome outcome = Outcome::correct_miss;
  int origin_side = 0;  // exact: +1 strictly on the side the ray leaves for
  // The kernel's hits (with a t) under the policy's t_min, and those at t <= t_min (the
  // claim tmin_respected).
  int t_min_checked = 0, t_min_violated = 0;
};

// Case `index` of the class: a pure function of (seed, surface, index).
template <class Surface, fp::Scalar T>
Case<Surface, T> generate(std::uint64_t seed, std::uint64_t index);
template <class Surface, fp::Scalar T>
Spawn<T> spawn(const Case<Surface, T>& c, std::string_view variant);
template <class Surface, fp::Scalar T>
SpawnResult<T> defend(const Case<Surface, T>& c, const Spawn<T>& s, std::string_view variant,
                      const policy::Policy& p);
template <class Surface, fp::Scalar T>
nlohmann::json case_to_json(const Case<Surface, T>& c, const CaseOrigin& origin);

// The entry points of the families (explicitly instantiated for both surfaces). Cases
// [begin, end) for each named variant (bounded forms only) under each policy point.
template <class Surface>
UnitResult run_unit(std::uint64_t seed, const std::string& scalar, std::uint64_t begin,
                    std::uint64_t end, const std::vector<std::string>& variant_names,
                    const std::vector<policy::Policy>& points);
template <class Surface>
nlohmann::json case_json(std::uint64_t seed, std::uint64_t index, const std::string& scalar);
template <class Surface>
bool is_case(const nlohmann::json& case_file);
template <class Surface>
void replay(const nlohmann::json& case_file, std::ostream& out);

}  // namespace rayrobust::verify::secondary
