// The plane and line families: a ray and a plane (t > 0), a line and a plane (any t).
// One case type, one generator and one oracle, read with ray or line semantics.
#pragma once

#include <cstdint>
#include <string_view>

#include "oracle/plane_oracle.hpp"
#include "oracle/plane_verdict.hpp"
#include "rayrobust/geom/plane.hpp"
#include "rayrobust/verify/primitive_spec.hpp"

namespace rayrobust::verify {

// For the line family, `ray` is read as the whole line {origin + t direction : t real}.
template <fp::Scalar T>
struct PlaneCase {
  geom::Ray<T> ray;
  geom::Plane<T> plane;
};

inline constexpr std::string_view plane_classes[] = {
    "generic",         // origin a few sizes off the plane (never within a tenth of that of
                       // it), aimed near the plane's reference point; one in ten reversed
    "parallel_plane",  // sine 2^-60 .. 2^0 either side; exact strata: exactly parallel,
                       // and exactly parallel with the origin exactly in the plane
    "far_origin",      // the origin 10^1 .. 10^8 sizes from the plane's reference point
                       // (strata), aimed near it
    "extreme_scale",   // generic scaled by 2^-60 .. 2^60 (origin, direction and normal
                       // apart), and into the subnormals
    "near_overflow",   // scaled so that products of degree 1, 2 or 3 of its coordinates
                       // come within a few binades of overflow, or past it
    "wide_scale",      // generic with origin, direction and normal scaled by 2^-k .. 2^k
                       // apart, every product normal in T
    "grid",            // a lattice plane and ray: t one division of exact integers
};

template <oracle::PlaneSemantics semantics>
struct PlaneSpec;
using RayPlaneSpec = PlaneSpec<oracle::PlaneSemantics::ray>;
using LinePlaneSpec = PlaneSpec<oracle::PlaneSemantics::line>;
// Both families' truths and outcomes are the same.
using PlaneTruth = PrimitiveTruth<oracle::PlaneVerdict, RayPlaneSpec>;

// The ray family's list or the line family's (lists of different lengths).
template <bool first, class A, class B>
constexpr auto& pick(A& a, B& b) {
  if constexpr (first) {
    return a;
  } else {
    return b;
  }
}

template <oracle::PlaneSemantics semantics>
struct PlaneSpec
    : PrimitiveSpec<PlaneSpec<semantics>, PlaneCase, oracle::PlaneVerdict, kernels::PlaneHit> {
  static constexpr bool is_ray = semantics == oracle::PlaneSemantics::ray;
  static constexpr std::string_view name = is_ray ? "plane" : "line";
  static constexpr auto& classes = plane_classes;
  static constexpr auto& variants = pick<is_ray>(kernels::plane_variants, kernels::line_variants);
  static constexpr auto& wrong_variants =
      pick<is_ray>(kernels::plane_wrong_variants, kernels::line_wrong_variants);
  using Truth = PlaneTruth;  // one truth type for both families

  // The family's name ("plane" or "line") keys the counter-based generator: the two
  // families draw different cases from one generator (plane_generators.cpp).
  template <fp::Scalar T>
  static PlaneCase<T> generate(std::uint64_t seed, std::string_view cls, std::uint64_t index);
  template <class C>
  static auto& primitive(C& c) {
    return c.plane;
  }
  static constexpr std::string_view primitive_key = "plane";
  template <class P, class F>
  static void fields(P& p, F&& f) {
    f("normal", p.normal);
    f("offset", p.offset);
  }
  static oracle::PlaneVerdict oracle(const geom::Ray<double>& r, const geom::Plane<double>& p,
                                     const oracle::Request& q) {
    return oracle::judge_plane(r, p, semantics, q);
  }
  // A hit whose t is not within a factor of two of the exact t* (when t* rounds to a
  // nonzero T) is a wrong_root: a different point than the plane's intersection (the
  // wrong sign of t, the mirror plane, ...). Otherwise its error is counted in ULPs.
  template <class TruthT, fp::Scalar T>
  static CaseResult judge_hit(const TruthT& truth, T a) {
    const T t = truth.template t<T>();
    // t / t* in [1/2, 2], without dividing (t* may be infinite: then no finite t is).
    const bool same_point =
        t == T(0) || (std::signbit(a) == std::signbit(t) && std::abs(a) >= std::abs(t) / 2 &&
                      std::abs(a) / 2 <= std::abs(t));
    if (!same_point) return {Outcome::wrong_root};
    return {Outcome::correct_hit, fp::ulp_distance(a, t)};
  }
  // The accuracy claim t_accuracy: the kernels' derived bound (kernels/plane.hpp).
  template <fp::Scalar T>
  static std::uint64_t t_error_bound(const PlaneCase<T>& c, const Truth& truth,
                                     const kernels::PlaneHit<T>&) {
    return kernels::plane_t_error_ulps(c.ray, c.plane, double(truth.template t<T>()));
  }
  static void verdict_json(const oracle::PlaneVerdict&, nlohmann::json&) {}
  static void describe_decision(const oracle::PlaneVerdict&, std::ostream&) {}
  static void describe_exact(const oracle::PlaneVerdict& v, std::ostream& out) {
    if (!v.t_exact.empty()) out << "; t* = (d - p.n) / (u.n) = " << v.t_exact;
    out << " (" << (is_ray ? "ray: t > 0" : "line: any t") << ")";
  }
};

// The plane case judged with the semantics of either family.
template <fp::Scalar T>
PlaneTruth judge(const PlaneCase<T>& c, oracle::PlaneSemantics semantics,
                 bool exact_strings = false) {
  return semantics == oracle::PlaneSemantics::ray ? RayPlaneSpec::judge(c, exact_strings)
                                                  : LinePlaneSpec::judge(c, exact_strings);
}

}  // namespace rayrobust::verify
