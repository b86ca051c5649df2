// The kdop family: a ray and a k-DOP (k = 14, 18, 26). Its cases, classes, generators and
// spec.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "oracle/kdop_verdict.hpp"
#include "rayrobust/geom/kdop.hpp"
#include "rayrobust/verify/bounding_volume_spec.hpp"

namespace rayrobust::verify {

struct KdopSpec;

template <fp::Scalar T>
struct KdopCase {
  using Spec = KdopSpec;
  geom::Ray<T> ray;
  geom::Kdop<T> dop;
};

inline constexpr std::string_view kdop_classes[] = {
    "generic",         // the tight k-DOP of a random point cloud, the origin a few sizes away
    "grazing",         // 2^-60 .. 2^0 sizes outside or inside a point on two faces (an edge)
    "parallel_plane",  // nearly parallel to a diagonal face (n . u = 2^-k |n| |u|), near its plane
    "inside_origin",   // the origin inside, near the surface, or exactly on a lattice face
    "far_origin",      // the origin 10^1 .. 10^8 sizes away (strata)
    "far_box",         // the k-DOP and ray 2^10 .. 2^40 sizes from the coordinate origin
    "extreme_scale",   // the case scaled by 2^-60 .. 2^60, and into the subnormals
    "near_overflow",   // scaled so that the sums n . p come near overflow
    "grid",            // a lattice k-DOP and ray: every sum exact, every parameter one division
    "face_plane",      // exactly in a face's plane (n_j . u == 0, n_j . p == hi_j), any face
    "edge_corner",     // exactly through a point on two or three faces of a lattice k-DOP
    "diagonal_edge",   // the k-DOP's own: exactly in a diagonal face's plane, or through the
                       // edge where two diagonal faces meet
    "flat_box",        // k-DOPs of a flat point set (one slab of zero width)
};

// Policies, culling counters, the overflowing t and the exact interval's words:
// BoundingVolumeSpec's.
struct KdopSpec : BoundingVolumeSpec<KdopSpec, KdopCase, oracle::KdopVerdict, kernels::KdopHit> {
  static constexpr std::string_view name = "kdop";
  static constexpr auto& classes = kdop_classes;
  static constexpr auto& variants = kernels::kdop_variants;
  static constexpr auto& wrong_variants = kernels::kdop_wrong_variants;

  template <fp::Scalar T>  // kdop_generators.cpp
  static Case<T> generate(std::uint64_t seed, std::string_view cls, std::uint64_t index);
  template <class C>
  static auto& primitive(C& c) {
    return c.dop;
  }
  static constexpr std::string_view primitive_key = "dop";
  // The slabs in use (none for a k other than 14, 18, 26).
  template <class P, class F>
  static void fields(P& d, F&& f) {
    for (std::size_t j = 0; j < geom::kdop_slab_count(d.k); ++j) {
      f("lo", d.lo[j]);
      f("hi", d.hi[j]);
    }
  }
  // {"k": 14, "lo": [...], "hi": [...]}, k / 2 hexadecimal offsets each.
  static void require_primitive(const nlohmann::json& j) {
    const auto& d = j.value("dop", nlohmann::json());
    if (!d.is_object()) throw CaseFormatError("missing object \"dop\"");
    if (!d.contains("k") || !d["k"].is_number_integer() ||
        geom::kdop_slab_count(d["k"].get<int>()) == 0)
      throw CaseFormatError("\"dop.k\" must be 14, 18 or 26");
    const std::size_t n = geom::kdop_slab_count(d["k"].get<int>());
    for (const char* key : {"lo", "hi"})
      if (!d.contains(key) || !d[key].is_array() || d[key].size() != n)
        throw CaseFormatError(std::string("\"dop.") + key + "\" must hold k / 2 offsets");
  }
  template <fp::Scalar T>
  static void primitive_to_json(const geom::Kdop<T>& d, nlohmann::json& j) {
    nlohmann::json lo = nlohmann::json::array(), hi = nlohmann::json::array();
    for (std::size_t i = 0; i < geom::kdop_slab_count(d.k); ++i) {
      lo.push_back(hex(d.lo[i]));
      hi.push_back(hex(d.hi[i]));
    }
    j["dop"] = {{"k", d.k}, {"lo", lo}, {"hi", hi}};
  }
  template <fp::Scalar T>
  static void primitive_from_json(const nlohmann::json& j, geom::Kdop<T>& d) {
    const auto& o = j["dop"];
    d.k = o["k"].get<int>();
    for (std::size_t i = 0; i < geom::kdop_slab_count(d.k); ++i) {
      d.lo[i] = scalar_from<T>(o["lo"][i], "dop.lo");
      d.hi[i] = scalar_from<T>(o["hi"][i], "dop.hi");
    }
  }
  static constexpr auto oracle = &oracle::judge_kdop;
  static void verdict_json(const Verdict& v, nlohmann::json& j) {
    j["slab"] = v.slab;
    j["entering"] = v.entering;
  }
  static void describe_decision(const Verdict& v, std::ostream& out) {
    if (v.decision == oracle::Decision::hit)
      out << (v.entering ? ", entering" : ", leaving (origin inside)") << " through slab "
          << v.slab;
  }
};

}  // namespace rayrobust::verify
