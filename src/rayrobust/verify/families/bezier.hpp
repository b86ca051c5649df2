// The bezier family: a ray and a bicubic Bezier patch. Its cases, classes, generators
// (bezier_generators.cpp) and spec. The oracle is certified (oracle/bezier_verdict.hpp) and
// slow beside the others' (a few hundred microseconds a case), so the default campaign
// gives this family default_cases cases per class and scalar (an explicit --cases gives it
// as many as the others).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "oracle/bezier_verdict.hpp"
#include "rayrobust/geom/bezier.hpp"
#include "rayrobust/kernels/bezier_variants.hpp"
#include "rayrobust/verify/primitive_spec.hpp"

namespace rayrobust::verify {

struct BezierSpec;

template <fp::Scalar T>
struct BezierCase {
  using Spec = BezierSpec;
  geom::Ray<T> ray;
  geom::BezierPatch<T> patch;
};

inline constexpr std::string_view bezier_classes[] = {
    "generic",         // a wavy patch, the ray aimed at a point of it from 3 to 6 sizes away
    "grazing",         // along the tangent plane, tilted by 2^-60 .. 2^0 (silhouettes)
    "near_boundary",   // aimed at q(u, v) with u or v at 0 or 1 -+ 2^-60 .. 2^-1
    "near_corner",     // ... with both
    "multiple_roots",  // an S-folded patch, the ray nearly along the fold: 2 to 4 crossings
    "degenerate",      // a collapsed edge; a planar patch with rays in or near its plane
    "far_origin",      // the origin 10^1 .. 10^8 sizes away (strata)
    "extreme_scale",   // the case scaled by 2^-60 .. 2^60, and into the subnormals
    "grid",            // lattice control points and lattice rays
};

struct BezierSpec
    : PrimitiveSpec<BezierSpec, BezierCase, oracle::BezierVerdict, kernels::BezierHit> {
  static constexpr std::string_view name = "bezier";
  static constexpr auto& classes = bezier_classes;
  static constexpr auto& variants = kernels::bezier_variants;
  static constexpr auto& wrong_variants = kernels::bezier_wrong_variants;
  // The default campaign's cases per class and scalar (campaign.hpp: family_default_cases).
  static constexpr std::uint64_t default_cases = 1500;

  template <fp::Scalar T>  // bezier_generators.cpp
  static Case<T> generate(std::uint64_t seed, std::string_view cls, std::uint64_t index);
  template <class C>
  static auto& primitive(C& c) {
    return c.patch;
  }
  static constexpr std::string_view primitive_key = "patch";
  static constexpr std::string_view other_key = "other_root";
  static constexpr std::array<const char*, 16> point_names = {
      "p00", "p01", "p02", "p03", "p10", "p11", "p12", "p13",
      "p20", "p21", "p22", "p23", "p30", "p31", "p32", "p33"};
  template <class P, class F>
  static void fields(P& b, F&& f) {
    for (std::size_t k = 0; k < 16; ++k) f(point_names[k], b.points[k]);
  }
  static constexpr auto oracle = &oracle::judge_bezier;

  // A kernel that gave up on a hit: no_convergence (a false miss the kernel knows of).
  template <class Truth, class Answer>
  static CaseResult classify(const Truth& truth, const Answer& a) {
    auto r = PrimitiveSpec::classify(truth, a);
    if (r.outcome == Outcome::false_miss && a.gave_up) r.outcome = Outcome::no_convergence;
    return r;
  }
  // The kernel's work on a case (Newton steps, subdivision depth, triangles tested): the
  // campaign keeps its distribution (tally counters work.<n>).
  template <class Answer>
  static int work(const Answer& a) {
    return a.work;
  }
  template <class Answer>
  static void answer_extras_json(const Answer& a, nlohmann::json& j) {
    j["u"] = hex(a.u);
    j["v"] = hex(a.v);
    j["work"] = a.work;
  }
  template <class Answer>
  static nlohmann::json answer_json(const Answer& a) {
    auto j = PrimitiveSpec::answer_json(a);
    if (!a.hit) j["work"] = a.work;
    if (a.gave_up) j["gave_up"] = true;
    return j;
  }

  static void verdict_json(const Verdict& v, nlohmann::json& j) {
    j["roots"] = v.roots;
    j["boxes"] = v.boxes;
    j["depth"] = v.depth;
  }
  static void describe_decision(const Verdict& v, std::ostream& out) {
    if (v.decision == oracle::Decision::hit) out << " at (u, v) = (" << v.u << ", " << v.v << ")";
    out << "; " << v.roots << " roots certified, " << v.boxes << " boxes, depth " << v.depth;
  }
  static void describe_exact(const Verdict& v, std::ostream& out) {
    if (!v.t_exact.empty()) out << "; t in " << v.t_exact;
  }
};

}  // namespace rayrobust::verify
