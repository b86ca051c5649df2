// The one list of kernel variants, named `family.variant`. The CLI, campaigns, fuzz
// targets, tests and the report all read it, so a variant is added in one line.
// Deliberately wrong variants sit in a list of their own: they never enter the
// default campaign, and each names the claim the verifier must find broken.
#pragma once

#include <span>
#include <string_view>
#include <type_traits>

#include "rayrobust/kernels/sphere.hpp"
#include "rayrobust/kernels/sphere_wrong.hpp"
#include "rayrobust/kernels/triangle.hpp"
#include "rayrobust/kernels/triangle_wrong.hpp"

namespace rayrobust::kernels {

// What every variant states about itself, whatever its family.
struct VariantInfo {
  std::string_view name;
  std::span<const Claim> claims;
  // For deliberately wrong variants: the correct variant it imitates, its
  // defect, and the claim (of the imitated variant) the verifier must find broken.
  std::string_view imitates{};
  std::string_view defect{};
  std::string_view breaks{};

  constexpr bool deliberately_wrong() const { return !imitates.empty(); }
  constexpr std::string_view family() const { return name.substr(0, name.find('.')); }
};

// A variant of one family: its kernel for float and for double, and its info.
template <template <class> class KernelPtr>
struct Variant {
  std::string_view name;
  KernelPtr<float> kernel_float;
  KernelPtr<double> kernel_double;
  std::span<const Claim> claims;
  std::string_view imitates{};
  std::string_view defect{};
  std::string_view breaks{};

  template <class T>
  constexpr KernelPtr<T> kernel() const {
    if constexpr (std::is_same_v<T, float>) {
      return kernel_float;
    } else {
      return kernel_double;
    }
  }
  constexpr bool deliberately_wrong() const { return !imitates.empty(); }
  constexpr VariantInfo info() const { return {name, claims, imitates, defect, breaks}; }
};

template <class T>
using TriangleKernel = TriangleHit<T> (*)(const geom::Ray<T>&, const geom::Triangle<T>&);
using TriangleVariant = Variant<TriangleKernel>;

template <class T>
using SphereKernel = SphereHit<T> (*)(const geom::Ray<T>&, const geom::Sphere<T>&);
using SphereVariant = Variant<SphereKernel>;

#define RAYROBUST_BOTH(f) &f<float>, &f<double>

inline constexpr TriangleVariant triangle_variants[] = {
    {"triangle.buss", RAYROBUST_BOTH(buss), buss_claims},
    {"triangle.moller_trumbore", RAYROBUST_BOTH(moller_trumbore), moller_trumbore_claims},
    {"triangle.woop_watertight", RAYROBUST_BOTH(woop_watertight), woop_watertight_claims},
};

inline constexpr TriangleVariant triangle_wrong_variants[] = {
    {"triangle.wrong.buss_sign_error", RAYROBUST_BOTH(wrong::buss_sign_error), buss_claims,
     "triangle.buss", "u_gamma computed with the wrong sign", "generic_decisions"},
    {"triangle.wrong.buss_no_parallel_check", RAYROBUST_BOTH(wrong::buss_no_parallel_check),
     buss_claims, "triangle.buss", "no test for u.n == 0; rejections written as x < 0",
     "finite_output"},
    {"triangle.wrong.moller_trumbore_no_t_check",
     RAYROBUST_BOTH(wrong::moller_trumbore_no_t_check), moller_trumbore_claims,
     "triangle.moller_trumbore", "the t > 0 test forgotten", "generic_decisions"},
    {"triangle.wrong.woop_strict_edge", RAYROBUST_BOTH(wrong::woop_strict_edge),
     woop_watertight_claims, "triangle.woop_watertight",
     "strict <= 0 instead of < 0 on the edge opposite v2", "watertight"},
};

inline constexpr SphereVariant sphere_variants[] = {
    {"sphere.buss", RAYROBUST_BOTH(sphere_buss), sphere_buss_claims},
    {"sphere.naive", RAYROBUST_BOTH(sphere_naive), sphere_naive_claims},
    {"sphere.press", RAYROBUST_BOTH(sphere_press), sphere_press_claims},
    {"sphere.hearn_baker", RAYROBUST_BOTH(sphere_hearn_baker), sphere_hearn_baker_claims},
    {"sphere.hearn_baker_press", RAYROBUST_BOTH(sphere_hearn_baker_press),
     sphere_hearn_baker_press_claims},
};

inline constexpr SphereVariant sphere_wrong_variants[] = {
    {"sphere.wrong.naive_no_inside", RAYROBUST_BOTH(wrong::sphere_naive_no_inside),
     sphere_naive_claims, "sphere.naive", "only the near root: a ray starting inside misses",
     "inside_origin"},
    {"sphere.wrong.press_far_root", RAYROBUST_BOTH(wrong::sphere_press_far_root),
     sphere_press_claims, "sphere.press", "the larger positive root returned", "nearest_root"},
    {"sphere.wrong.buss_sign_error", RAYROBUST_BOTH(wrong::sphere_buss_sign_error),
     sphere_buss_claims, "sphere.buss", "alpha computed with the wrong sign",
     "generic_decisions"},
};

#undef RAYROBUST_BOTH

}  // namespace rayrobust::kernels
