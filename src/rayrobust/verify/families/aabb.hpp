// The aabb family: a ray and an axis-aligned box. Its cases, classes, generators and spec.
#pragma once

#include <cstdint>
#include <string_view>

#include "oracle/aabb_verdict.hpp"
#include "rayrobust/geom/aabb.hpp"
#include "rayrobust/verify/bounding_volume_spec.hpp"

namespace rayrobust::verify {

struct AabbSpec;

template <fp::Scalar T>
struct AabbCase {
  using Spec = AabbSpec;
  geom::Ray<T> ray;
  geom::Aabb<T> box;
};

inline constexpr std::string_view aabb_classes[] = {
    "generic",         // origin a few sizes away, aim in or near the box
    "grazing",         // passing 2^-60 .. 2^0 sizes from an edge or a face, exact touches
    "parallel_plane",  // parallel to a face: exactly in its plane (0 * inf), or off it
    "inside_origin",   // the origin inside, near the surface from inside, exactly on it
    "far_origin",      // the origin 10^1 .. 10^8 sizes away (strata)
    "extreme_scale",   // the case scaled by 2^-60 .. 2^60, and into the subnormals
    "near_overflow",   // scaled so that products of degree 1, 2 or 3 of its coordinates
                       // come within a few binades of overflow, or past it
    "grid",            // a lattice box and ray: every slab parameter one exact division
    "face_plane",      // every ray exactly in a face's plane (u_k == +-0): across, beside,
                       // or from the face itself
    "edge_corner",     // every ray exactly through an edge or a vertex: grazing there, or
                       // entering through it
    "flat_box",        // boxes flat in 1 to 3 axes (lo_k == hi_k), rays aimed at them
};

// Policies, culling counters, the overflowing t and the exact interval's words:
// BoundingVolumeSpec's.
struct AabbSpec : BoundingVolumeSpec<AabbSpec, AabbCase, oracle::AabbVerdict, kernels::AabbHit> {
  static constexpr std::string_view name = "aabb";
  static constexpr auto& classes = aabb_classes;
  static constexpr auto& variants = kernels::aabb_variants;
  static constexpr auto& wrong_variants = kernels::aabb_wrong_variants;

  template <fp::Scalar T>  // aabb_generators.cpp
  static Case<T> generate(std::uint64_t seed, std::string_view cls, std::uint64_t index);
  template <class C>
  static auto& primitive(C& c) {
    return c.box;
  }
  static constexpr std::string_view primitive_key = "box";
  template <class P, class F>
  static void fields(P& b, F&& f) {
    f("lo", b.lo);
    f("hi", b.hi);
  }
  static constexpr auto oracle = &oracle::judge_aabb;
  // The accuracy claim t_accuracy: the kernel's derived bound (kernels/aabb.hpp), the same
  // for every case.
  template <fp::Scalar T>
  static std::uint64_t t_error_bound(const Case<T>&, const Truth&, const Answer<T>&) {
    return kernels::aabb_slab_t_error_ulps<T>();
  }
  static void verdict_json(const Verdict& v, nlohmann::json& j) {
    j["axis"] = v.axis;
    j["entering"] = v.entering;
  }
  static void describe_decision(const Verdict& v, std::ostream& out) {
    static constexpr const char* axes[] = {"x", "y", "z"};
    if (v.decision == oracle::Decision::hit)
      out << (v.entering ? ", entering" : ", leaving (origin inside)") << " through a "
          << axes[v.axis] << " face";
  }
};

}  // namespace rayrobust::verify
