// The quadric family: a ray and a quadric surface given by its ten coefficients. Its cases,
// classes, generators and spec.
#pragma once

#include <cstdint>
#include <string_view>

#include "oracle/quadric_oracle.hpp"
#include "rayrobust/geom/quadric.hpp"
#include "rayrobust/verify/primitive_spec.hpp"

namespace rayrobust::verify {

struct QuadricSpec;

template <fp::Scalar T>
struct QuadricCase {
  using Spec = QuadricSpec;
  geom::Ray<T> ray;
  geom::Quadric<T> quadric;
};

inline constexpr std::string_view quadric_classes[] = {
    "generic",        // ellipsoids, hyperboloids, cones, paraboloids, planes; aim near them
    "grazing",        // normalised discriminant 2^-60 .. 2^0 either side, exact tangents
    "inside_origin",  // the origin inside an ellipsoid, near its surface, exactly on it
    "far_origin",     // the origin 10^1 .. 10^8 sizes from the quadric (strata)
    "extreme_scale",  // coordinates and coefficients scaled by 2^-60 .. 2^60, subnormals
    "near_overflow",  // the largest coefficient within 2^-8 .. 2^-32 of overflow
    "degenerate",     // a == 0 exactly, a tiny, rays along cylinders and cone generators
    "grid",           // a lattice quadric through a lattice point of the ray: exact roots
};

inline constexpr const char* coefficient_names[] = {"A", "B", "C", "D", "E",
                                                    "F", "G", "H", "J", "K"};

struct QuadricSpec
    : PrimitiveSpec<QuadricSpec, QuadricCase, oracle::QuadricVerdict, kernels::QuadricHit> {
  static constexpr std::string_view name = "quadric";
  static constexpr auto& classes = quadric_classes;
  static constexpr auto& variants = kernels::quadric_variants;
  static constexpr auto& wrong_variants = kernels::quadric_wrong_variants;
  static constexpr auto& running_kernels = kernels::quadric_running_kernels;  // t_accuracy_running

  template <fp::Scalar T>  // quadric_generators.cpp
  static Case<T> generate(std::uint64_t seed, std::string_view cls, std::uint64_t index);
  template <class C>
  static auto& primitive(C& c) {
    return c.quadric;
  }
  static constexpr std::string_view primitive_key = "quadric";
  static constexpr std::string_view other_key = "other_root";
  template <class P, class F>
  static void fields(P& q, F&& f) {
    for (std::size_t i = 0; i < geom::Quadric<double>::size; ++i) f(coefficient_names[i], q[i]);
  }
  static constexpr auto oracle = &oracle::judge_quadric;
  // An exact hit whose t rounds to infinity in T (a nearly vanishing a sends the far
  // root beyond the largest T) has no finite answer: finite_or_miss makes every kernel
  // report a miss, and either answer is accepted.
  static constexpr bool unrepresentable_t_is_boundary = true;
  static void verdict_json(const Verdict& v, nlohmann::json& j) { j["root"] = v.root; }
  static void describe_decision(const Verdict& v, std::ostream& out) {
    if (v.decision == oracle::Decision::hit) out << ", root " << v.root;
  }
  static void describe_exact(const Verdict& v, std::ostream& out) {
    if (!v.a_exact.empty())
      out << "; a t^2 + b t + c with a = " << v.a_exact << ", b = " << v.b_exact
          << ", c = " << v.c_exact;
  }
};

}  // namespace rayrobust::verify
