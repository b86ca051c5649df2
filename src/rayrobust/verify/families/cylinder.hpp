// The cylinder family: a ray and a finite cylinder (the seed's infinite cylinder cut by a slab).
// Its cases, classes, generators and spec.
#pragma once

#include <algorithm>
#include <cmath>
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
    "near_overflow",   // scaled so that products of degree 1, 2 or 3 of its coordinates
                       // come within a few binades of overflow, or past it
    "grid",            // a lattice cylinder and a ray through a lattice side point: exact
};

struct CylinderSpec
    : PrimitiveSpec<CylinderSpec, CylinderCase, oracle::CylinderVerdict, kernels::CylinderHit> {
  static constexpr std::string_view name = "cylinder";
  static constexpr auto& classes = cylinder_classes;
  static constexpr auto& variants = kernels::cylinder_variants;
  static constexpr auto& wrong_variants = kernels::cylinder_wrong_variants;
  static constexpr auto& running_kernels = kernels::cylinder_running_kernels;  // t_accuracy_running

  // The slab policies (conservative far parameter, rim and cap tolerance) where
  // decisions turn on nearly equal parameters: rays grazing the side, nearly parallel
  // to a cap, and aimed at the rim.
  static bool policy_applies(policy::Kind k, std::string_view cls) {
    if (k != policy::Kind::conservative && k != policy::Kind::edge_tolerance) return false;
    return cls == "grazing" || cls == "parallel_plane" || cls == "near_edge";
  }
  // The policy claim tolerance_widens: the kernel's rim and cap tolerance eps grows the
  // radius to r (1 + eps) and moves each cap out by eps |w| (kernels/cylinder.hpp). A ray
  // that the oracle finds entering the cylinder grown by half that (base a - eps/2 w, axis
  // (1 + eps) w, radius r (1 + eps/2), in double: rounded by 2^-53 of the coordinates, far
  // below eps / 2 at the case's moderate scale) must hit, when it is well conditioned: at
  // sines of at least 2^-4 to the axis and to the caps, the origin within 8 sizes of the base.
  template <fp::Scalar T>
  static bool tolerance_requires_hit(const Case<T>& c, const Truth&, double eps) {
    const auto ray = geom::convert<double>(c.ray);
    const auto cyl = geom::convert<double>(c.cylinder);
    const auto& u = ray.direction;
    const auto& w = cyl.axis;
    const double uu = dot(u, u), ww = dot(w, w), uw = dot(u, w);
    const auto f = ray.origin - cyl.base;
    const double size = std::max(cyl.radius, std::sqrt(ww));
    if (!(uu > 0 && ww > 0 && cyl.radius > 0) || !(dot(f, f) <= 64 * size * size)) return false;
    const double cos2 = uw * uw / (uu * ww);
    if (!(cos2 >= 0x1p-8 && 1 - cos2 >= 0x1p-8)) return false;
    const geom::Cylinder<double> grown{cyl.base - (0.5 * eps) * w, (1 + eps) * w,
                                       cyl.radius * (1 + 0.5 * eps)};
    oracle::Request request;
    request.t_float = false;  // t and the other end in double: entering iff other > t
    const auto v = oracle::judge_cylinder(ray, grown, request);
    return v.decision == oracle::Decision::hit && v.other_double > v.t_double;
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
