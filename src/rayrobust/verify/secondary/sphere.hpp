// The `secondary` class of the sphere family (secondary.hpp): what a sphere gives the
// one secondary-ray driver. Unlike a plane, a sphere has a genuine second hit for
// transmission: the far side.
//
//  - Hit point: pbrt-v4's reprojection (Sphere::Intersect / InteractionFromIntersection:
//    p_local = p - c scaled by r / |p_local|, error gamma(5) |p_local| per coordinate,
//    plus the return to the scene) with normal p_local / r; the unprojected p = o + t d
//    with normal (p - c) / |p - c|. Out for reflection and shadow rays, in for
//    transmission.
//  - self_hit: reflection and shadow rays leave a convex surface from outside and have
//    no genuine hit on it: any hit (before the light) is a self-hit. Transmission: a hit
//    whose t is nearer to the exact near root (the spawn point) than to the exact far
//    root of the spawned float ray as given (oracle::judge_sphere).
//  - Nearby surfaces S2: concentric shells, inside at r - delta for transmission (the
//    genuine contact enters it), enclosing at r + delta for reflection and shadow rays
//    (the genuine contact leaves it, before the light).
//  - Counters: origin_not_past_surface; for offset_error_bound and its wrong twin
//    bound_misses_sphere (the exact check that the error box meets the sphere).
#pragma once

#include <array>

#include "rayrobust/geom/sphere.hpp"
#include "rayrobust/kernels/sphere_variants.hpp"
#include "rayrobust/verify/secondary/secondary.hpp"
#include "rayrobust/verify/tally.hpp"

namespace rayrobust::verify::secondary {

// pbrt-v4's reprojection of a computed sphere hit point onto the surface, with its error
// bound (exposed for tests).
template <fp::Scalar T>
struct ReprojectedPoint {
  geom::Vec3<T> p, p_local, err;
};
template <fp::Scalar T>
ReprojectedPoint<T> reproject(const geom::Sphere<T>& s, const geom::Vec3<T>& p);

struct SphereSurface {
  static constexpr std::string_view name = "sphere";
  template <class T>
  using Primitive = geom::Sphere<T>;
  static constexpr auto& variants = kernels::sphere_variants;
  static constexpr NearbyKind nearby_kinds[] = {NearbyKind::shell, NearbyKind::enclosing};
  static constexpr bool far_side_genuine = true;
  static constexpr const char* primitive_key = "sphere";
  static constexpr const char* near_key = "near_sphere";
  // Primary sphere cases have a "sphere" too: only secondary ones have a "spawn".
  static constexpr const char* case_marker = "spawn";
  static constexpr const char* boxed_label = "reprojected";
  static constexpr Counters counters{.origin_not_past = "origin_not_past_surface",
                                     .bound_misses_surface = "bound_misses_sphere"};

  template <class T>
  static Case<SphereSurface, T> generate(std::uint64_t seed, std::uint64_t index);
  template <class T>
  static HitPoint<T> hit_point(const Case<SphereSurface, T>& c, const kernels::SphereHit<T>& h,
                               const geom::Vec3<T>& p_param);
  template <class T>
  static T magnitude(const Case<SphereSurface, T>& c, const geom::Vec3<T>& p_param);
  template <class T>
  static int contact(const Case<SphereSurface, T>& c, const geom::Vec3<T>& origin,
                     const geom::Vec3<T>& dir, T t_max);
  template <class T>
  static bool self_hit(const Case<SphereSurface, T>& c, const geom::Ray<T>& ray, T t);
  template <class T>
  static bool genuine_near(const Case<SphereSurface, T>& c, const geom::Ray<T>& ray, T t);
  template <class T>
  static int origin_side(const Case<SphereSurface, T>& c, const geom::Vec3<T>& origin,
                         const geom::Vec3<T>& dir);
  template <class T>
  static void count_error_box(Tally& tally, const Case<SphereSurface, T>& c, const Spawn<T>& s);
  template <class T>
  static nlohmann::json primitive_json(const geom::Sphere<T>& s);
  template <class T>
  static geom::Sphere<T> primitive_from(const nlohmann::json& j, const char* key);
  template <class T>
  static std::array<geom::Vec3<T>, 1> points(const geom::Sphere<T>& s) {
    return {s.centre};
  }
  template <class T>
  static void check_extent(const Case<SphereSurface, T>& c);
};

}  // namespace rayrobust::verify::secondary
