// The bsphere family: a ray and a bounding sphere, the closed ball, tested for culling. Its
// cases, classes, generators and spec. The primitive is the sphere family's (geom::Sphere,
// read as its ball) and so are the cases of every class but `degenerate`, bit for bit
// (bsphere_generators.cpp): the same rays, judged for the ball (oracle/bsphere_verdict.hpp).
#pragma once

#include <cstdint>
#include <string_view>

#include "oracle/bsphere_verdict.hpp"
#include "rayrobust/geom/sphere.hpp"
#include "rayrobust/verify/primitive_spec.hpp"

namespace rayrobust::verify {

struct BsphereSpec;

template <fp::Scalar T>
struct BsphereCase {
  using Spec = BsphereSpec;
  geom::Ray<T> ray;
  geom::Sphere<T> ball;
};

inline constexpr std::string_view bsphere_classes[] = {
    "generic",        // the sphere family's: origin a few radii away, aim in or near the ball
    "grazing",        // tangent rays at normalised discriminants 2^-60 .. 2^0, exact tangents
    "inside_origin",  // the origin inside, near the surface from inside, exactly on it
    "far_origin",     // the origin 10^1 .. 10^8 radii from the ball (strata)
    "extreme_scale",  // the case scaled by 2^-60 .. 2^60, and into the subnormals
    "near_overflow",  // products of degree 1, 2 or 3 of the coordinates near overflow
    "grid",           // a lattice ball and an axis or diagonal ray: every operation exact
    "degenerate",     // zero radius (a point): rays exactly through it, along its line
                      // behind, 2^-60 .. 2^0 off it, from it, and generic
};

struct BsphereSpec
    : PrimitiveSpec<BsphereSpec, BsphereCase, oracle::SphereVerdict, kernels::BsphereHit> {
  static constexpr std::string_view name = "bsphere";
  static constexpr auto& classes = bsphere_classes;
  static constexpr auto& variants = kernels::bsphere_variants;
  static constexpr auto& wrong_variants = kernels::bsphere_wrong_variants;

  // The conservative bounds where rounding decides: tangents, origins on or near the
  // surface, rays through a point.
  static bool policy_applies(policy::Kind k, std::string_view cls) {
    return k == policy::Kind::conservative &&
           (cls == "grazing" || cls == "inside_origin" || cls == "degenerate");
  }
  template <fp::Scalar T>  // bsphere_generators.cpp
  static Case<T> generate(std::uint64_t seed, std::string_view cls, std::uint64_t index);
  template <class C>
  static auto& primitive(C& c) {
    return c.ball;
  }
  // The counters of conservative for every kernel and class (family_impl.hpp): the meets
  // each plain form loses to rounding.
  static constexpr bool measures_culling = true;
  static constexpr std::string_view primitive_key = "ball";
  static constexpr std::string_view other_key = "other_root";
  template <class P, class F>
  static void fields(P& s, F&& f) {
    f("centre", s.centre);
    f("radius", s.radius);
  }
  static constexpr auto oracle = &oracle::judge_bsphere;

  // A reject test answers yes or no and computes no t (kernels/bsphere.hpp): a hit
  // answering a hit is correct, whatever the surface's t, and the answer is its decision.
  template <class Truth, fp::Scalar T>
  static CaseResult judge_hit(const Truth&, T) {
    return {Outcome::correct_hit};
  }
  template <class Answer>
  static nlohmann::json answer_json(const Answer& a) {
    return {{"hit", a.hit}};
  }

  static void verdict_json(const Verdict& v, nlohmann::json& j) { j["root"] = v.root; }
  static void describe_decision(const Verdict& v, std::ostream& out) {
    if (v.decision != oracle::Decision::hit) return;
    if (v.margin_bucket == oracle::zero_margin_bucket)
      out << ", touching (origin on the ball, a tangent ahead, or through the point)";
    else
      out << (v.root == 2 ? ", origin inside" : ", the ball ahead");
  }
  static void describe_exact(const Verdict& v, std::ostream& out) {
    if (!v.x_exact.empty())
      out << "; the surface's roots X -+ sqrt(Z), X = " << v.x_exact << ", Z = " << v.z_exact;
  }
};

}  // namespace rayrobust::verify
