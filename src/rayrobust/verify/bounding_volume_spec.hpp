// What the bounding-volume families (aabb, obb, kdop: a ray clipped by pairs of parallel
// planes, for culling) share over PrimitiveSpec, written once: where the policies apply,
// that a t overflowing T is a boundary (their kernels report it as a miss), that every
// kernel is measured on the claim conservative, the other end's key and the exact interval
// in words. A family's spec derives from BoundingVolumeSpec<Spec, ...> as from
// PrimitiveSpec, and gives the rest (primitive, fields, oracle, verdict_json,
// describe_decision).
#pragma once

#include <ostream>
#include <string_view>

#include "rayrobust/policy/policy.hpp"
#include "rayrobust/verify/primitive_spec.hpp"

namespace rayrobust::verify {

template <class Spec, template <class> class CaseT, class VerdictT, template <class> class HitT>
struct BoundingVolumeSpec : PrimitiveSpec<Spec, CaseT, VerdictT, HitT> {
  // The conservative far parameter where near and far parameters nearly meet (rays grazing
  // an edge or a face, parallel to a face, in a face's plane, through an edge or a corner);
  // t_min where origins sit on or near the surface (a t_min skips the contact at the origin,
  // and must still find the exit).
  static bool policy_applies(policy::Kind k, std::string_view cls) {
    using policy::Kind;
    if (k == Kind::conservative)
      return cls == "grazing" || cls == "parallel_plane" || cls == "face_plane" ||
             cls == "edge_corner" || cls == "diagonal_edge";
    if (k == Kind::tmin_abs || k == Kind::tmin_rel) return cls == "inside_origin";
    return false;
  }
  // A hit whose exact t rounds to infinity in T (a tiny u) has no finite answer; the slab
  // kernels report a miss (finite_output), which is accepted.
  static constexpr bool unrepresentable_t_is_boundary = true;
  // The counters of conservative for every kernel and class, claimed or not
  // (family_impl.hpp): the face-plane and edge touches each form loses.
  static constexpr bool measures_culling = true;
  static constexpr std::string_view other_key = "other_end";
  static void describe_exact(const VerdictT& v, std::ostream& out) {
    if (!v.lo_exact.empty())
      out << "; the line is inside on [" << v.lo_exact << ", " << v.hi_exact << "]";
  }
};

}  // namespace rayrobust::verify
