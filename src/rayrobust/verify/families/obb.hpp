// The obb family: a ray and an oriented box. Its cases, classes, generators and spec.
#pragma once

#include <cstdint>
#include <string_view>

#include "oracle/obb_verdict.hpp"
#include "rayrobust/geom/obb.hpp"
#include "rayrobust/verify/bounding_volume_spec.hpp"

namespace rayrobust::verify {

struct ObbSpec;

template <fp::Scalar T>
struct ObbCase {
  using Spec = ObbSpec;
  geom::Ray<T> ray;
  geom::Obb<T> box;
};

inline constexpr std::string_view obb_classes[] = {
    "generic",         // a randomly rotated box, the origin a few sizes away, aimed in or near
    "grazing",         // passing 2^-60 .. 2^0 sizes outside or inside an edge of a rotated box
    "parallel_plane",  // nearly parallel to a face (a_i . u = 2^-k |u|), 2^-60 .. 2^0 off its plane
    "inside_origin",   // the origin inside, 2^-60 .. 2^0 inside a face, or exactly on one
    "far_origin",      // the origin 10^1 .. 10^8 sizes away (strata)
    "far_box",         // box and ray 2^10 .. 2^40 sizes from the coordinate origin (p - c cancels)
    "extreme_scale",   // the case's lengths scaled by 2^-60 .. 2^60, and into the subnormals
    "near_overflow",   // lengths scaled so that the rotation's products come near overflow
    "grid",            // a lattice box with signed-permutation axes: every operation exact
    "face_plane",      // exactly in a rotated face's plane (a_i . u == 0, a_i . (p - c) == e_i)
    "edge_corner",     // exactly through a point of a rotated box's edge, or a vertex
    "flat_box",        // half extents 0 on 1 to 3 axes, rays aimed at the flat box
};

// Policies, culling counters, the overflowing t and the exact interval's words:
// BoundingVolumeSpec's.
struct ObbSpec : BoundingVolumeSpec<ObbSpec, ObbCase, oracle::ObbVerdict, kernels::ObbHit> {
  static constexpr std::string_view name = "obb";
  static constexpr auto& classes = obb_classes;
  static constexpr auto& variants = kernels::obb_variants;
  static constexpr auto& wrong_variants = kernels::obb_wrong_variants;

  template <fp::Scalar T>  // obb_generators.cpp
  static Case<T> generate(std::uint64_t seed, std::string_view cls, std::uint64_t index);
  template <class C>
  static auto& primitive(C& c) {
    return c.box;
  }
  static constexpr std::string_view primitive_key = "box";
  template <class P, class F>
  static void fields(P& b, F&& f) {
    f("centre", b.centre);
    f("axis0", b.axis[0]);
    f("axis1", b.axis[1]);
    f("axis2", b.axis[2]);
    f("half", b.half);
  }
  static constexpr auto oracle = &oracle::judge_obb;
  static void verdict_json(const Verdict& v, nlohmann::json& j) {
    j["axis"] = v.slab;
    j["entering"] = v.entering;
  }
  static void describe_decision(const Verdict& v, std::ostream& out) {
    if (v.decision == oracle::Decision::hit)
      out << (v.entering ? ", entering" : ", leaving (origin inside)") << " through a face of axis "
          << v.slab;
  }
};

}  // namespace rayrobust::verify
