// The bezier family: a ray and a Bezier patch of degree m x n (bicubic but in the class
// `degrees`). Its cases, classes, generators
// (bezier_generators.cpp) and spec. The oracle is certified (oracle/bezier_verdict.hpp) and
// slow beside the others' (a few hundred microseconds a case), so the default campaign
// gives this family default_cases cases per class and scalar (an explicit --cases gives it
// as many as the others).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include "oracle/bezier_verdict.hpp"
#include "rayrobust/geom/bezier.hpp"
#include "rayrobust/kernels/bezier_variants.hpp"
#include "rayrobust/verify/patch_union.hpp"
#include "rayrobust/verify/primitive_spec.hpp"

namespace rayrobust::verify {

struct BezierSpec;

// A case's surface: one patch, or a pair sharing a boundary curve (patch_union.hpp).
template <class T>
using BezierSurface = PatchPair<geom::BezierPatch, T>;

template <fp::Scalar T>
struct BezierCase {
  using Spec = BezierSpec;
  geom::Ray<T> ray;
  BezierSurface<T> surface;
};

// The union of a pair (patch_union.hpp): the roots summed; steep where the hit's sine bucket
// is at least -4.
inline oracle::BezierVerdict union_verdict(const oracle::BezierVerdict& a,
                                           const oracle::BezierVerdict& b, bool float_t) {
  return patch_union(
      a, b, float_t,
      [](oracle::BezierVerdict& out, const oracle::BezierVerdict& x,
         const oracle::BezierVerdict& y) { out.roots = x.roots + y.roots; },
      [](const oracle::BezierVerdict& out, bool) { return out.sine_bucket >= -4; });
}

inline constexpr std::string_view bezier_classes[] = {
    "generic",          // a wavy patch, the ray aimed at a point of it from 3 to 6 sizes away
    "grazing",          // along the tangent plane, tilted by 2^-60 .. 2^0 (silhouettes)
    "near_boundary",    // aimed at q(u, v) with u or v at 0 or 1 -+ 2^-60 .. 2^-1
    "near_corner",      // ... with both
    "multiple_roots",   // an S-folded patch, the ray nearly along the fold: 2 to 4 crossings
    "degenerate",       // a collapsed edge; a planar patch with rays in or near its plane
    "far_origin",       // the origin 10^1 .. 10^8 sizes away (strata)
    "extreme_scale",    // the case scaled by 2^-60 .. 2^60, and into the subnormals
    "grid",             // lattice control points and lattice rays
    "shared_boundary",  // two patches sharing a boundary curve, the ray at or near it
    "degrees",          // a wavy patch of degree m x n, m and n in 1 .. 7, aimed as generic
};

// The names of a patch's control points, prefix i j at 8 i + j (degrees up to 7).
constexpr std::size_t bezier_name_stride = geom::BezierPatch<double>::max_degree + 1;
constexpr auto bezier_point_names(char prefix) {
  std::array<std::array<char, 4>, bezier_name_stride * bezier_name_stride> out{};
  for (std::size_t i = 0; i < bezier_name_stride; ++i)
    for (std::size_t j = 0; j < bezier_name_stride; ++j)
      out[bezier_name_stride * i + j] = {prefix, char('0' + i), char('0' + j), '\0'};
  return out;
}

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
    return c.surface;
  }
  static constexpr std::string_view primitive_key = "patch";
  static constexpr std::string_view second_key = "neighbour";
  static constexpr std::string_view other_key = "other_root";
  // The control points' names, "p" i j for point (i, j) (i along u), and the second
  // patch's, "q" i j, at name_stride i + j (bezier_point_names).
  static constexpr std::size_t name_stride = bezier_name_stride;
  static constexpr auto point_names = bezier_point_names('p');
  static constexpr auto second_names = bezier_point_names('q');
  // Each point of a patch with its name.
  template <class B, class Names, class F>
  static void for_each_point(B& b, const Names& names, F&& f) {
    for (int i = 0; i <= b.degree_u; ++i)
      for (int j = 0; j <= b.degree_v; ++j)
        f(static_cast<const char*>(names[name_stride * std::size_t(i) + std::size_t(j)].data()),
          b.point(i, j));
  }
  // The first patch's points, then the second's where there is one.
  template <class P, class F>
  static void fields(P& s, F&& f) {
    for_each_point(s.first, point_names, f);
    if (s.pair) for_each_point(s.second, second_names, f);
  }
  // The case file: "patch" (p00 .. p33 for a bicubic patch, p00 .. pmn for degree m x n,
  // with "degree": [m, n] where it is not 3 x 3) and, for a pair, "neighbour" (q00 ..).
  template <fp::Scalar T, class P>
  static void primitive_to_json(const P& s, nlohmann::json& j) {
    auto patch = [](const auto& b, const auto& names) {
      nlohmann::json o = nlohmann::json::object();
      if (!b.bicubic()) o["degree"] = {b.degree_u, b.degree_v};
      for_each_point(b, names, [&](std::string_view name, const auto& x) {
        o[std::string(name)] = vec_json(x);
      });
      return o;
    };
    j[std::string(primitive_key)] = patch(s.first, point_names);
    if (s.pair) j[std::string(second_key)] = patch(s.second, second_names);
  }
  template <fp::Scalar T, class P>
  static void primitive_from_json(const nlohmann::json& j, P& s) {
    auto patch = [&](std::string_view key, const auto& names, auto& b) {
      const std::string k(key);
      if (!j[k].is_object()) throw CaseFormatError("\"" + k + "\" is not an object");
      b = {};
      if (j[k].contains("degree")) {
        const auto& d = j[k]["degree"];
        auto degree = [&](std::size_t i) {
          if (!d.is_array() || d.size() != 2 || !d[i].is_number_integer() ||
              !geom::BezierPatch<T>::valid_degree(d[i].template get<int>()))
            throw CaseFormatError("\"" + k + ".degree\" is not [m, n] with m and n in 1 .. " +
                                  std::to_string(geom::BezierPatch<T>::max_degree));
          return d[i].template get<int>();
        };
        b.degree_u = degree(0), b.degree_v = degree(1);
      }
      for_each_point(b, names, [&](std::string_view name, auto& x) {
        x = vec_from<T>(j[k].value(std::string(name), nlohmann::json()),
                        k + "." + std::string(name));
      });
    };
    patch(primitive_key, point_names, s.first);
    s.pair = j.contains(std::string(second_key));
    if (s.pair) patch(second_key, second_names, s.second);
  }
  // Each patch judged by the primary, and their union (union_verdict).
  static oracle::BezierVerdict judge_surface(const geom::Ray<double>& ray,
                                             const BezierSurface<double>& s,
                                             const oracle::Request& request) {
    const auto a = oracle::judge_bezier(ray, s.first, request);
    if (!s.pair) return a;
    return union_verdict(a, oracle::judge_bezier(ray, s.second, request), !request.t_double);
  }
  static constexpr auto oracle = &judge_surface;
  // A kernel runs on each patch; the nearest hit is its answer.
  template <class V, class C, class T = scalar_of<C>>
  static kernels::BezierHit<T> run(const V& v, const C& c) {
    const auto a = v.template kernel<T>()(c.ray, c.surface.first);
    if (!c.surface.pair) return a;
    const auto b = v.template kernel<T>()(c.ray, c.surface.second);
    auto h = b.hit && (!a.hit || b.t < a.t) ? b : a;
    h.work = a.work + b.work;
    h.gave_up = !h.hit && (a.gave_up || b.gave_up);
    return h;
  }

  // A kernel that gave up on a hit: no_convergence (a false miss the kernel knows of).
  // A miss through the seam of a pair: a leak.
  template <class Truth, class Answer>
  static CaseResult classify(const Truth& truth, const Answer& a) {
    auto r = PrimitiveSpec::classify(truth, a);
    if (r.outcome == Outcome::false_miss && truth.verdict.through_seam)
      r.outcome = Outcome::leak;
    else if (r.outcome == Outcome::false_miss && a.gave_up)
      r.outcome = Outcome::no_convergence;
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
    if (v.unresolved) j["unresolved"] = true;
  }
  static void describe_decision(const Verdict& v, std::ostream& out) {
    if (v.decision == oracle::Decision::hit) out << " at (u, v) = (" << v.u << ", " << v.v << ")";
    out << "; " << v.roots << " roots certified, " << v.boxes << " boxes, depth " << v.depth;
    if (v.unresolved) out << " (box budget spent: unresolved)";
  }
  static void describe_exact(const Verdict& v, std::ostream& out) {
    if (!v.t_exact.empty()) out << "; t in " << v.t_exact;
  }
};

}  // namespace rayrobust::verify
