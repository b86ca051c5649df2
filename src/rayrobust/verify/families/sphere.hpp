// The sphere family: a ray and a sphere. Its cases, classes, generators and spec.
#pragma once

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <string_view>

#include "oracle/sphere_oracle.hpp"
#include "rayrobust/geom/sphere.hpp"
#include "rayrobust/verify/primitive_spec.hpp"

namespace rayrobust::verify {

namespace secondary {
struct SphereSurface;
}

struct SphereSpec;

template <fp::Scalar T>
struct SphereCase {
  using Spec = SphereSpec;
  geom::Ray<T> ray;
  geom::Sphere<T> sphere;
};

inline constexpr std::string_view sphere_classes[] = {
    "generic",        // origin a few radii away, aim in or near the sphere
    "grazing",        // normalised discriminant 2^-60 .. 2^0 either side, exact tangents
    "inside_origin",  // the origin inside, near the surface from inside, exactly on it
    "far_origin",     // the origin 10^1 .. 10^8 radii from the sphere (strata)
    "extreme_scale",  // the case scaled by 2^-60 .. 2^60, and into the subnormals
    "near_overflow",  // scaled so that products of degree 1, 2 or 3 of its coordinates come
                      // within a few binades of overflow, or past it
    "grid",           // a lattice sphere and an axis or diagonal ray: every operation exact
};

struct SphereSpec
    : PrimitiveSpec<SphereSpec, SphereCase, oracle::SphereVerdict, kernels::SphereHit> {
  static constexpr std::string_view name = "sphere";
  static constexpr auto& generated_classes = sphere_classes;
  static constexpr auto& classes = with_secondary<sphere_classes>;  // verify/secondary/
  static constexpr auto& variants = kernels::sphere_variants;
  static constexpr auto& wrong_variants = kernels::sphere_wrong_variants;
  static constexpr auto& running_kernels = kernels::sphere_running_kernels;  // t_accuracy_running

  // Policies apply to the secondary class only (primary sphere rays are not swept).
  static bool policy_applies(policy::Kind k, std::string_view cls) {
    return cls == "secondary" &&
           std::ranges::find(policy::secondary_kinds, k) != std::end(policy::secondary_kinds);
  }

  using Surface = secondary::SphereSurface;  // the secondary class (verify/secondary/sphere.hpp)

  template <fp::Scalar T>  // sphere_generators.cpp
  static Case<T> generate(std::uint64_t seed, std::string_view cls, std::uint64_t index);
  template <class C>
  static auto& primitive(C& c) {
    return c.sphere;
  }
  static constexpr std::string_view primitive_key = "sphere";
  static constexpr std::string_view other_key = "other_root";
  template <class P, class F>
  static void fields(P& s, F&& f) {
    f("centre", s.centre);
    f("radius", s.radius);
  }
  static constexpr auto oracle = &oracle::judge_sphere;
  static void verdict_json(const Verdict& v, nlohmann::json& j) { j["root"] = v.root; }
  static void describe_decision(const Verdict& v, std::ostream& out) {
    if (v.decision == oracle::Decision::hit)
      out << ", root " << (v.root == 1 ? "near" : "far (origin inside)");
  }
  static void describe_exact(const Verdict& v, std::ostream& out) {
    if (!v.x_exact.empty())
      out << "; roots X -+ sqrt(Z), X = " << v.x_exact << ", Z = " << v.z_exact;
  }
};

}  // namespace rayrobust::verify
