// The aabb family: a ray and an axis-aligned box. Its cases, classes, generators and spec.
#pragma once

#include <cstdint>
#include <string_view>

#include "oracle/aabb_verdict.hpp"
#include "rayrobust/geom/aabb.hpp"
#include "rayrobust/verify/primitive_spec.hpp"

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

struct AabbSpec : PrimitiveSpec<AabbSpec, AabbCase, oracle::AabbVerdict, kernels::AabbHit> {
  static constexpr std::string_view name = "aabb";
  static constexpr auto& classes = aabb_classes;
  static constexpr auto& variants = kernels::aabb_variants;
  static constexpr auto& wrong_variants = kernels::aabb_wrong_variants;

  // The conservative far parameter where t_near and t_far nearly meet (rays grazing an
  // edge or a face, and parallel to a face); t_min where origins sit on or near the
  // surface (a t_min skips the contact at the origin, and must still find the exit).
  static bool policy_applies(policy::Kind k, std::string_view cls) {
    using policy::Kind;
    if (k == Kind::conservative)
      return cls == "grazing" || cls == "parallel_plane" || cls == "face_plane" ||
             cls == "edge_corner";
    if (k == Kind::tmin_abs || k == Kind::tmin_rel) return cls == "inside_origin";
    return false;
  }
  template <fp::Scalar T>  // aabb_generators.cpp
  static Case<T> generate(std::uint64_t seed, std::string_view cls, std::uint64_t index);
  template <class C>
  static auto& primitive(C& c) {
    return c.box;
  }
  // A hit whose exact t rounds to infinity in T (a tiny u) has no finite answer; the
  // slab kernel reports a miss (finite_output), which is accepted.
  static constexpr bool unrepresentable_t_is_boundary = true;
  // The counters of conservative for every kernel and class, claimed or not
  // (family_impl.hpp): the face-plane and edge touches each published form loses.
  static constexpr bool measures_culling = true;
  static constexpr std::string_view primitive_key = "box";
  static constexpr std::string_view other_key = "other_end";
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
  static void describe_exact(const Verdict& v, std::ostream& out) {
    if (!v.lo_exact.empty())
      out << "; the line is inside on [" << v.lo_exact << ", " << v.hi_exact << "]";
  }
};

}  // namespace rayrobust::verify
