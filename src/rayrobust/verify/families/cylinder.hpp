// The cylinder family: a ray and a finite cylinder (the seed's infinite cylinder cut by a slab).
// Its cases, classes, generators and spec.
#pragma once

#include <cstdint>
#include <string_view>

#include "oracle/cylinder_oracle.hpp"
#include "rayrobust/geom/cylinder.hpp"
#include "rayrobust/verify/primitive_spec.hpp"

namespace rayrobust::verify {

struct CylinderSpec;

template <fp::Scalar T>
struct CylinderCase {
  using Spec = CylinderSpec;
  geom::Ray<T> ray;
  geom::Cylinder<T> cylinder;
};

inline constexpr std::string_view cylinder_classes[] = {
    "generic",         // origin a few sizes away, aim in or near the cylinder
    "grazing",         // nearly tangent to the side: D in 2^-60 .. 2^0 either side, exact tangents
    "parallel_plane",  // nearly parallel to a cap: exactly parallel, in the cap's plane
    "near_edge",       // aimed exactly at a rim point, then offset
    "inside_origin",   // the origin inside, near the surface from inside, exactly on it
    "far_origin",      // the origin 10^1 .. 10^8 sizes away (strata)
    "extreme_scale",   // the case scaled by 2^-60 .. 2^60, and into the subnormals
    "grid",            // a lattice cylinder and a ray through a lattice side point: exact
};

struct CylinderSpec
    : PrimitiveSpec<CylinderSpec, CylinderCase, oracle::CylinderVerdict, kernels::CylinderHit> {
  static constexpr std::string_view name = "cylinder";
  static constexpr auto& classes = cylinder_classes;
  static constexpr auto& variants = kernels::cylinder_variants;
  static constexpr auto& wrong_variants = kernels::cylinder_wrong_variants;

  // The slab policies (conservative far parameter, rim and cap tolerance) where
  // decisions turn on nearly equal parameters: rays grazing the side, nearly parallel
  // to a cap, and aimed at the rim.
  static bool policy_applies(policy::Kind k, std::string_view cls) {
    if (k != policy::Kind::conservative && k != policy::Kind::edge_tolerance) return false;
    return cls == "grazing" || cls == "parallel_plane" || cls == "near_edge";
  }
  template <fp::Scalar T>  // cylinder_generators.cpp
  static Case<T> generate(std::uint64_t seed, std::string_view cls, std::uint64_t index);
  template <class C>
  static auto& primitive(C& c) {
    return c.cylinder;
  }
  static constexpr std::string_view primitive_key = "cylinder";
  static constexpr std::string_view other_key = "other_end";
  template <class P, class F>
  static void fields(P& c, F&& f) {
    f("base", c.base);
    f("axis", c.axis);
    f("radius", c.radius);
  }
  static constexpr auto oracle = &oracle::judge_cylinder;
  template <class A>
  static void answer_extras_json(const A& a, nlohmann::json& j) {
    j["part"] = a.part;
  }
  static void verdict_json(const Verdict& v, nlohmann::json& j) { j["part"] = v.part; }
  static void describe_decision(const Verdict& v, std::ostream& out) {
    static constexpr const char* parts[] = {"side", "base cap", "top cap"};
    if (v.decision == oracle::Decision::hit) out << ", through the " << parts[v.part];
  }
  static void describe_exact(const Verdict& v, std::ostream& out) {
    if (!v.x_exact.empty())
      out << "; side roots X -+ sqrt(Z), X = " << v.x_exact << ", Z = " << v.z_exact;
  }
};

}  // namespace rayrobust::verify
