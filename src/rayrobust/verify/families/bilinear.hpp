// The bilinear family: a ray and a bilinear patch (issue 15's degree-(1, 1) case). Its
// cases, classes, generators (bilinear_generators.cpp) and spec. The oracle is exact on
// rationals and Q(sqrt D) throughout, tens of microseconds a case, so the default campaign
// gives this family default_cases cases per class and scalar (an explicit --cases gives it
// as many as the others).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include "oracle/bilinear_verdict.hpp"
#include "rayrobust/geom/bilinear.hpp"
#include "rayrobust/kernels/bilinear_variants.hpp"
#include "rayrobust/verify/patch_union.hpp"
#include "rayrobust/verify/primitive_spec.hpp"

namespace rayrobust::verify {

struct BilinearSpec;

// A case's surface: one patch, or a pair sharing a boundary curve (patch_union.hpp).
template <class T>
using BilinearSurface = PatchPair<geom::BilinearPatch, T>;

template <fp::Scalar T>
struct BilinearCase {
  using Spec = BilinearSpec;
  geom::Ray<T> ray;
  BilinearSurface<T> surface;
};

// The sine of the angle between d and the surface at (u, v) (display precision: it only
// scopes which misses near a seam are leaks).
inline double bilinear_sine(const geom::Ray<double>& ray, const geom::BilinearPatch<double>& q,
                            double u, double v) {
  const auto qu = (1 - v) * (q.q10 - q.q00) + v * (q.q11 - q.q01);
  const auto qv = (1 - u) * (q.q01 - q.q00) + u * (q.q11 - q.q10);
  const auto n = cross(qu, qv);
  const double nn = std::sqrt(dot(n, n)), dd = std::sqrt(dot(ray.direction, ray.direction));
  return nn > 0 && dd > 0 ? std::abs(dot(n, ray.direction)) / (nn * dd) : 0;
}

// The union of a pair (patch_union.hpp, the rule bezier's pairs follow): the (u, v) preimages
// summed; steep where the ray's sine to the patch hit at (u, v) is at least 2^-4.
inline oracle::BilinearVerdict bilinear_union(const geom::Ray<double>& ray,
                                              const BilinearSurface<double>& s,
                                              const oracle::BilinearVerdict& a,
                                              const oracle::BilinearVerdict& b, bool float_t) {
  return patch_union(
      a, b, float_t,
      [](oracle::BilinearVerdict& out, const oracle::BilinearVerdict& x,
         const oracle::BilinearVerdict& y) { out.points = x.points + y.points; },
      [&](const oracle::BilinearVerdict& out, bool on_first) {
        return bilinear_sine(ray, on_first ? s.first : s.second, out.u, out.v) >= 0x1p-4;
      });
}

inline constexpr std::string_view bilinear_classes[] = {
    "generic",          // a twisted patch, the ray aimed at q(u, v), (u, v) in [-0.1, 1.1]^2
    "grazing",          // along the tangent plane, tilted by 2^-60 .. 2^0; exact tangents
    "near_boundary",    // aimed at q(u, v) with u or v at 0 or 1 -+ 2^-60 .. 2^-1; exact edges
    "near_corner",      // ... with both; exact corners
    "multiple_roots",   // a saddle crossed twice along its diagonal: the nearer must be found
    "degenerate",       // a collapsed edge (a triangle); a planar patch, rays in or near its plane
    "far_origin",       // the origin 10^1 .. 10^8 sizes away (strata)
    "extreme_scale",    // the case scaled by 2^-60 .. 2^60, and into the subnormals
    "near_overflow",    // scaled so that products of degree 1 to 3 come near overflow, or past
    "grid",             // lattice corners and lattice rays: exact inputs
    "shared_boundary",  // two patches sharing an edge, the ray at or near it
};

struct BilinearSpec
    : PrimitiveSpec<BilinearSpec, BilinearCase, oracle::BilinearVerdict, kernels::BilinearHit> {
  static constexpr std::string_view name = "bilinear";
  static constexpr auto& classes = bilinear_classes;
  static constexpr auto& variants = kernels::bilinear_variants;
  static constexpr auto& wrong_variants = kernels::bilinear_wrong_variants;
  // The default campaign's cases per class and scalar (campaign.hpp: family_default_cases).
  static constexpr std::uint64_t default_cases = 4000;

  template <fp::Scalar T>  // bilinear_generators.cpp
  static Case<T> generate(std::uint64_t seed, std::string_view cls, std::uint64_t index);
  template <class C>
  static auto& primitive(C& c) {
    return c.surface;
  }
  static constexpr std::string_view primitive_key = "patch";
  static constexpr std::string_view second_key = "neighbour";
  static constexpr std::string_view other_key = "other_root";
  static constexpr std::array<const char*, 4> corner_names = {"q00", "q10", "q01", "q11"};
  static constexpr std::array<const char*, 4> second_names = {"r00", "r10", "r01", "r11"};
  template <class B, class F>
  static void corners(B& b, const std::array<const char*, 4>& names, F&& f) {
    f(names[0], b.q00);
    f(names[1], b.q10);
    f(names[2], b.q01);
    f(names[3], b.q11);
  }
  // The first patch's corners, then the second's where there is one.
  template <class P, class F>
  static void fields(P& s, F&& f) {
    corners(s.first, corner_names, f);
    if (s.pair) corners(s.second, second_names, f);
  }
  // The case file: "patch" (q00 .. q11) and, for a pair, "neighbour" (r00 .. r11).
  template <fp::Scalar T, class P>
  static void primitive_to_json(const P& s, nlohmann::json& j) {
    const auto patch = [](const auto& b, const auto& names) {
      nlohmann::json o = nlohmann::json::object();
      corners(b, names, [&](const char* n, const auto& x) { o[n] = vec_json(x); });
      return o;
    };
    j[std::string(primitive_key)] = patch(s.first, corner_names);
    if (s.pair) j[std::string(second_key)] = patch(s.second, second_names);
  }
  template <fp::Scalar T, class P>
  static void primitive_from_json(const nlohmann::json& j, P& s) {
    const auto patch = [&](std::string_view key, const auto& names, auto& b) {
      const std::string k(key);
      if (!j[k].is_object()) throw CaseFormatError("\"" + k + "\" is not an object");
      corners(b, names, [&](const char* n, auto& x) {
        x = vec_from<T>(j[k].value(n, nlohmann::json()), k + "." + n);
      });
    };
    patch(primitive_key, corner_names, s.first);
    s.pair = j.contains(std::string(second_key));
    if (s.pair) patch(second_key, second_names, s.second);
  }
  // Each patch judged by the primary, and their union (bilinear_union).
  static oracle::BilinearVerdict judge_surface(const geom::Ray<double>& ray,
                                               const BilinearSurface<double>& s,
                                               const oracle::Request& request) {
    const auto a = oracle::judge_bilinear(ray, s.first, request);
    if (!s.pair) return a;
    return bilinear_union(ray, s, a, oracle::judge_bilinear(ray, s.second, request),
                          !request.t_double);
  }
  static constexpr auto oracle = &judge_surface;
  // A kernel runs on each patch; the nearest hit is its answer.
  template <class V, class C, class T = scalar_of<C>>
  static kernels::BilinearHit<T> run(const V& v, const C& c) {
    const auto a = v.template kernel<T>()(c.ray, c.surface.first);
    if (!c.surface.pair) return a;
    const auto b = v.template kernel<T>()(c.ray, c.surface.second);
    return b.hit && (!a.hit || b.t < a.t) ? b : a;
  }
  template <class V, class C, class T = scalar_of<C>>
  static kernels::BilinearHit<T> run_bounded(const V& v, const C& c, const policy::Policy& p) {
    const auto bounds = policy::bounds_for<T>(p, [&] { return magnitude(c); });
    const auto a = v.template bounded<T>()(c.ray, c.surface.first, bounds);
    if (!c.surface.pair) return a;
    const auto b = v.template bounded<T>()(c.ray, c.surface.second, bounds);
    return b.hit && (!a.hit || b.t < a.t) ? b : a;
  }

  // A miss through the seam of a pair: a leak.
  template <class Truth, class Answer>
  static CaseResult classify(const Truth& truth, const Answer& a) {
    auto r = PrimitiveSpec::classify(truth, a);
    if (r.outcome == Outcome::false_miss && truth.verdict.through_seam) r.outcome = Outcome::leak;
    return r;
  }
  template <class Answer>
  static void answer_extras_json(const Answer& a, nlohmann::json& j) {
    j["u"] = hex(a.u);
    j["v"] = hex(a.v);
  }

  static void verdict_json(const Verdict& v, nlohmann::json& j) {
    j["points"] = v.points;
    if (v.through_seam) j["through_seam"] = true;
  }
  static void describe_decision(const Verdict& v, std::ostream& out) {
    if (v.decision == oracle::Decision::hit) out << " at (u, v) = (" << v.u << ", " << v.v << ")";
    out << "; " << v.points << " intersection points of the line and the surface";
    if (v.through_seam) out << " (through the shared edge)";
  }
  static void describe_exact(const Verdict&, std::ostream&) {}
};

}  // namespace rayrobust::verify
