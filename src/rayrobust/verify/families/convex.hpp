// The convex family: a ray and a convex polyhedron given as the intersection of up to 16
// half-spaces (the seed's Kay-Kajiya method). Its cases, classes, generators and spec.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>

#include "oracle/convex_oracle.hpp"
#include "rayrobust/geom/convex.hpp"
#include "rayrobust/verify/primitive_spec.hpp"

namespace rayrobust::verify {

struct ConvexSpec;

template <fp::Scalar T>
struct ConvexCase {
  using Spec = ConvexSpec;
  geom::Ray<T> ray;
  geom::ConvexPolyhedron<T> poly;
};

inline constexpr std::string_view convex_classes[] = {
    "generic",         // random polyhedra of 4..16 faces, origin a few sizes away
    "parallel_plane",  // rays 2^-60 .. 2^0 off a face's plane, exactly in it, parallel
    "near_edge",       // lattice polyhedra, aimed 2^-60 .. 2^0 off a point on an edge
    "near_vertex",     // ... off a vertex (exact hits on them included)
    "inside_origin",   // the origin inside, 2^-60 .. 2^0 inside a face, or on it
    "far_origin",      // the origin 10^1 .. 10^8 sizes away (strata)
    "extreme_scale",   // generic cases scaled by 2^-60 .. 2^60, and into the subnormals
    "near_overflow",   // scaled so that products of degree 1, 2 or 3 of its coordinates
                       // come within a few binades of overflow, or past it
    "grid",            // a lattice polyhedron and ray: every face parameter one division
};

struct ConvexSpec
    : PrimitiveSpec<ConvexSpec, ConvexCase, oracle::ConvexVerdict, kernels::ConvexHit> {
  static constexpr std::string_view name = "convex";
  static constexpr auto& classes = convex_classes;
  static constexpr auto& variants = kernels::convex_variants;
  static constexpr auto& wrong_variants = kernels::convex_wrong_variants;

  // The slab policies (conservative far parameter, face tolerance) where decisions
  // turn on nearly equal parameters: rays nearly parallel to a face, and aimed at edges
  // and vertices, where the parameters of two faces meet.
  static bool policy_applies(policy::Kind k, std::string_view cls) {
    if (k != policy::Kind::conservative && k != policy::Kind::edge_tolerance) return false;
    return cls == "parallel_plane" || cls == "near_edge" || cls == "near_vertex";
  }

  // The policy claim tolerance_widens: the kernel's face tolerance eps moves face i out by
  // eps (|d_i| + |p . n_i|) in its own units, p the ray's origin (kernels/convex.hpp). A ray
  // that the oracle finds entering the polyhedron with each face moved out by half that (in
  // double: rounded by 2^-53 of |d_i| + |p . n_i|, far below eps / 2 of it), at a margin of
  // at least eps / 32, must hit, when it is well conditioned: every face either parallel to
  // the ray exactly or at a sine of at least 2^-6 to it.
  template <fp::Scalar T>
  static bool tolerance_requires_hit(const Case<T>& c, const Truth&, double eps) {
    const auto v = judge_widened(c, 0.5 * eps, false);
    // Entering the half-widened polyhedron by more than a sixteenth of eps (its margin): a
    // face whose band is empty (d = p . n = 0: the plane through the coordinate origin and
    // the ray's origin) is not widened at all, and a ray at its boundary (the origin on
    // that plane, at a vertex) is the exact problem's boundary, not eps / 2 inside.
    return v && v->decision == oracle::Decision::hit && v->entering &&
           v->margin_bucket >= std::ilogb(eps) - 4;
  }
  // The policy claim tolerance_contained: a ray that the oracle finds missing the
  // polyhedron with each face moved out by 2 eps (|d_i| + |p_x n_ix| + |p_y n_iy| +
  // |p_z n_iz|), well conditioned as above, must not be hit. The kernel accepts what is
  // within eps (|d_i| + |p . n_i|) of face i as it computes it; its gap's rounding is at most
  // gamma(3) of that sum of magnitudes (which p . n's cancellation does not shrink: a face
  // through the origin's plane has |d| + |p . n| near 0, the sum not), so twice eps of the
  // sum holds both the tolerance and the rounding when eps >= 2^14 u.
  template <fp::Scalar T>
  static bool tolerance_forbids_hit(const Case<T>& c, const Truth&, double eps) {
    const auto v = judge_widened(c, 2 * eps, true);
    return v && v->decision == oracle::Decision::miss;
  }
  // The oracle's verdict on the case's polyhedron with face i moved out by
  // w (|d_i| + |p . n_i|), or by w (|d_i| + sum_k |p_k n_ik|) when `magnitudes` (in
  // double: rounded by 2^-52 of that, far below the claims' eps / 2 of it), or none where
  // the ray is not well conditioned (a face at a sine below 2^-6 to it that is not exactly
  // parallel, or u == 0) or the input is not finite.
  template <fp::Scalar T>
  static std::optional<oracle::ConvexVerdict> judge_widened(const Case<T>& c, double w,
                                                            bool magnitudes) {
    const auto ray = geom::convert<double>(c.ray);
    auto poly = geom::convert<double>(c.poly);
    const auto& u = ray.direction;
    const double uu = dot(u, u);
    if (!(uu > 0) || !std::isfinite(uu)) return std::nullopt;
    for (std::size_t i = 0; i < face_count(poly); ++i) {
      const auto& n = poly.normal[i];
      const double s = dot(u, n), nn = dot(n, n);
      if (s != 0 && !(s * s >= 0x1p-12 * uu * nn)) return std::nullopt;
      const auto& p = ray.origin;
      const double pn = magnitudes ? std::abs(p.x * n.x) + std::abs(p.y * n.y) + std::abs(p.z * n.z)
                                   : std::abs(dot(p, n));
      poly.offset[i] += w * (std::abs(poly.offset[i]) + pn);
      if (!std::isfinite(poly.offset[i])) return std::nullopt;
    }
    oracle::Request request;
    request.t_double = request.t_float = false;
    return oracle::judge_convex(ray, poly, request);
  }
  template <fp::Scalar T>  // convex_generators.cpp
  static Case<T> generate(std::uint64_t seed, std::string_view cls, std::uint64_t index);
  template <class C>
  static auto& primitive(C& c) {
    return c.poly;
  }
  // The faces in use: `count`, clamped to the polyhedron's capacity (a case file or raw
  // fuzz bytes may say more).
  template <class P>
  static std::size_t face_count(const P& p) {
    return std::min(p.count, p.normal.size());
  }
  template <class P, class F>
  static void fields(P& p, F&& f) {
    for (std::size_t i = 0; i < face_count(p); ++i) {
      f("normal", p.normal[i]);
      f("offset", p.offset[i]);
    }
  }
  static constexpr std::string_view other_key = "other_end";
  // Faces are a top-level array of {normal, offset} objects.
  static void require_primitive(const nlohmann::json& j) {
    if (!j.contains("faces") || !j["faces"].is_array())
      throw CaseFormatError("missing array \"faces\"");
    if (j["faces"].size() > geom::ConvexPolyhedron<double>::max_faces)
      throw CaseFormatError("more than 16 faces");
  }
  template <fp::Scalar T>
  static void primitive_to_json(const geom::ConvexPolyhedron<T>& p, nlohmann::json& j) {
    nlohmann::json faces = nlohmann::json::array();
    for (std::size_t i = 0; i < face_count(p); ++i)
      faces.push_back({{"normal", vec_json(p.normal[i])}, {"offset", hex(p.offset[i])}});
    j["faces"] = faces;
  }
  template <fp::Scalar T>
  static void primitive_from_json(const nlohmann::json& j, geom::ConvexPolyhedron<T>& p) {
    for (const auto& f : j["faces"]) {
      if (!f.is_object()) throw CaseFormatError("a face is not an object");
      p.normal[p.count] = vec_from<T>(f.value("normal", nlohmann::json()), "faces.normal");
      p.offset[p.count] = scalar_from<T>(f.value("offset", nlohmann::json()), "faces.offset");
      ++p.count;
    }
  }
  static constexpr auto oracle = &oracle::judge_convex;
  // The accuracy claim t_accuracy: the kernel's derived bound (kernels/convex.hpp).
  template <fp::Scalar T>
  static std::uint64_t t_error_bound(const Case<T>& c, const Truth& truth, const Answer<T>& a) {
    return kernels::convex_kay_kajiya_t_error_ulps(c.ray, c.poly, a.face, truth.verdict.face,
                                                   truth.verdict.entering,
                                                   double(truth.template t<T>()));
  }
  // The face a hit names (grid_values): the oracle's, the smallest index among the faces
  // whose parameter is the hit's (f or b, oracle/convex_verdict.hpp), which is the kernels'
  // convention too: a face replaces the one kept only at a strictly larger (entering) or
  // smaller (leaving) parameter.
  template <class A>
  static bool same_part(const Truth& truth, const A& a) {
    return a.face == truth.verdict.face;
  }
  template <class A>
  static void answer_extras_json(const A& a, nlohmann::json& j) {
    j["face"] = a.face;
  }
  static void verdict_json(const Verdict& v, nlohmann::json& j) {
    j["face"] = v.face;
    j["entering"] = v.entering;
  }
  static void describe_decision(const Verdict& v, std::ostream& out) {
    if (v.decision == oracle::Decision::hit)
      out << (v.entering ? ", entering" : ", leaving (origin inside)") << " through face "
          << v.face;
  }
  static void describe_exact(const Verdict& v, std::ostream& out) {
    if (!v.lo_exact.empty() || !v.hi_exact.empty())
      out << "; the line is inside on [" << (v.lo_exact.empty() ? "-inf" : v.lo_exact) << ", "
          << (v.hi_exact.empty() ? "+inf" : v.hi_exact) << "]";
  }
};

}  // namespace rayrobust::verify
