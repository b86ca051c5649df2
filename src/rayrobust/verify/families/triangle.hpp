// The triangle family: a ray and a triangle, or a ray and a small mesh (two triangles
// sharing an edge, a fan sharing a vertex) for the leak classes. Its cases, classes,
// generators, truth (the mesh seen as one surface) and spec.
#pragma once

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string_view>
#include <variant>

#include "oracle/verdict.hpp"
#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/triangle.hpp"
#include "rayrobust/kernels/registry.hpp"
#include "rayrobust/policy/apply.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/family_spec.hpp"
#include "rayrobust/verify/json_util.hpp"
#include "rayrobust/verify/oracle_stats.hpp"
#include "rayrobust/verify/outcome.hpp"
#include "rayrobust/verify/primitive_spec.hpp"
#include "rayrobust/verify/tally.hpp"

namespace rayrobust::verify {

namespace secondary {
struct TriangleSurface;
}

inline constexpr std::size_t max_mesh_triangles = 8;

struct TriangleSpec;

template <fp::Scalar T>
struct TriangleCase {
  using Spec = TriangleSpec;
  geom::Ray<T> ray;
  std::array<geom::Triangle<T>, max_mesh_triangles> triangles{};
  std::size_t count = 1;

  std::span<const geom::Triangle<T>> mesh() const { return {triangles.data(), count}; }
};

// The classes of generated ray-triangle cases, in the order they are listed.
inline constexpr std::string_view triangle_classes[] = {
    "generic",         // origin within a few sizes of a random triangle, aim in or near it
    "near_edge",       // aim a point exactly on an edge, moved off it by 2^-60 .. 2^0
    "near_vertex",     // the same at a vertex
    "parallel_plane",  // direction within 2^-60 .. 2^0 of the plane; exactly parallel too
    "far_origin",      // a generic case translated by 10^1 .. 10^8 times its size (strata)
    "shared_edge",     // two triangles sharing an edge, the ray at or near it
    "shared_vertex",   // a closed fan of 3 to 8 triangles, the ray at or near its centre
    "extreme_scale",   // generic cases scaled by 2^-60 .. 2^60, and into the subnormals
    "near_overflow",   // scaled so that products of degree 1, 2 or 3 of its coordinates
                       // come within a few binades of overflow, or past it
    "wide_scale",      // generic cases scaled by 2^-k .. 2^k, every product normal in T
    "grid",            // a lattice mesh and ray on which every kernel operation is exact
    "axis_lattice",    // full-precision lattice triangle, axis ray near an edge or vertex
};

bool is_triangle_class(std::string_view name);

// The exact answer for a whole case (one triangle, or a mesh seen as one surface).
struct TriangleTruth {
  using Spec = TriangleSpec;
  std::array<oracle::TriangleVerdict, max_mesh_triangles> verdicts;
  std::size_t count = 0;
  bool must_hit = false;  // a triangle is hit, or the point is on an edge or vertex shared by two
  bool may_hit = false;   // some answer is on a boundary
  // The mesh folds over as seen from the ray (its triangles face the ray with
  // different signs): the shared edge is a silhouette, and a miss there is a false
  // miss at the mesh's outline, not a leak through its surface.
  bool silhouette = false;
  double t_double = 0;  // the nearest exact t (hit or boundary point), correctly rounded
  float t_float = 0;
  // Signed margin of the case: for meshes, the largest of the triangles' margins
  // (compared by sign, then bucket), so a point near a shared edge has the small
  // margin of its distance from that edge.
  int margin_sign = 0;
  int margin_bucket = oracle::zero_margin_bucket;
  double margin = 0;
  // The latest stage over the verdicts, for the decision, for t (over the verdicts with a
  // point) and for everything asked (verify/oracle_stats.hpp).
  CaseStages stages;
  bool input_finite = true;  // false: non-finite input, no exact answer exists

  template <class T>
  T t() const {
    if constexpr (std::is_same_v<T, float>) {
      return t_float;
    } else {
      return t_double;
    }
  }
  // The exact answer is a boundary point ahead that inclusive tests accept: no triangle
  // hit, and each either missed or touched on an edge or a vertex, at t > 0 (the claim
  // grid_boundaries).
  // The t at which inclusive tests hit (as PrimitiveTruth::boundary_hit), NaN where none
  // is claimed (an origin on a triangle has nothing beyond it).
  template <class T>
  T boundary_hit() const {
    using K = oracle::BoundaryKind;
    constexpr T none = std::numeric_limits<T>::quiet_NaN();
    if (!may_hit || must_hit || !(t<T>() > 0) || !std::isfinite(t<T>())) return none;
    for (std::size_t i = 0; i < count; ++i) {
      const auto& v = verdicts[i];
      if (v.decision == oracle::Decision::boundary && v.boundary != K::edge &&
          v.boundary != K::vertex)
        return none;
    }
    return t<T>();
  }
  // The policy claim tolerance_widens: under an edge tolerance eps (every kernel of the
  // family accepts b_i >= -eps), a ray that crosses some triangle's plane ahead at a sine
  // and a relative origin distance of at least 2^-4 (exact buckets), with every barycentric
  // of that plane hit >= -eps / 2, must hit the mesh: the point lies eps / 2 inside the
  // widened test, beyond the barycentrics' rounding at that conditioning. (The barycentrics
  // compared are the oracle's doubles, within an interval's width of the exact ones: far
  // below eps / 2, so a ray selected near the threshold is still well inside.)
  bool tolerance_requires_hit(double eps) const {
    for (std::size_t i = 0; i < count; ++i) {
      const auto& v = verdicts[i];
      if (!v.crosses_ahead || v.sine_bucket < -4 || v.origin_bucket < -4) continue;
      const double b = std::min({v.barycentric[0], v.barycentric[1], v.barycentric[2]});
      if (b >= -0.5 * eps) return true;
    }
    return false;
  }
};

// What a kernel said about a whole case: the nearest of its hits on the mesh.
template <fp::Scalar T>
struct KernelAnswer {
  bool hit = false;
  T t{}, b0{}, b1{}, b2{};
  int triangle = -1;
};

template <fp::Scalar T>
KernelAnswer<T> run_kernel(kernels::TriangleKernel<T> kernel, const TriangleCase<T>& c);

// The same with any callable kernel(ray, triangle) -> TriangleHit<T> (a bounded kernel
// with its bounds bound).
template <fp::Scalar T, class F>
KernelAnswer<T> run_kernel_with(F&& kernel, const TriangleCase<T>& c) {
  KernelAnswer<T> best;
  for (std::size_t i = 0; i < c.count; ++i) {
    const auto h = kernel(c.ray, c.triangles[i]);
    // A NaN t never compares less, so a non-finite hit is kept only when it is the
    // first; it is still reported.
    if (h.hit && (!best.hit || h.t < best.t || std::isnan(h.t))) {
      best = {true, h.t, h.b0, h.b1, h.b2, static_cast<int>(i)};
      if (std::isnan(h.t)) break;
    }
  }
  return best;
}

// A scene kernel (a plugin's, kernels::SceneKernelOf) on the whole mesh at once.
template <fp::Scalar T>
KernelAnswer<T> run_scene(typename kernels::SceneKernelOf<kernels::TriangleKernel<T>>::type scene,
                          const TriangleCase<T>& c, const kernels::Bounds<T>& bounds) {
  int index = -1;
  kernels::TriangleHit<T> h;
  scene(std::span(&c.ray, 1), c.mesh(), bounds, &h, &index);
  if (!h.hit) return {};
  return {true, h.t, h.b0, h.b1, h.b2, index};
}

// The sign of a margin bucket comparison key: orders margins from most negative to
// most positive, with exact boundaries (zero) in the middle.
std::int64_t margin_key(int sign, int bucket);

// Barycentric errors (CaseResult::param_error, the claim b_accuracy) are measured in ULPs of
// T at max(|b|, 2^-10): relative for barycentrics of that size, absolute below it.
template <fp::Scalar T>
double barycentric_unit(T exact) {
  const T b = std::max(std::abs(exact), T(0x1p-10));
  return std::ldexp(1.0, std::ilogb(b) - (std::numeric_limits<T>::digits - 1));
}
// The exact barycentrics of the triangle a kernel's answer hit, correctly rounded to T,
// where that triangle's answer has a point; else none.
template <fp::Scalar T>
std::optional<std::array<T, 3>> exact_barycentrics(const TriangleTruth& truth,
                                                   const KernelAnswer<T>& a) {
  if (a.triangle < 0 || std::size_t(a.triangle) >= truth.count) return std::nullopt;
  const auto& v = truth.verdicts[std::size_t(a.triangle)];
  std::array<T, 3> b{};
  for (std::size_t i = 0; i < 3; ++i) {
    b[i] = std::is_same_v<T, float> ? T(v.b_float[i]) : T(v.b_double[i]);
    if (!std::isfinite(b[i])) return std::nullopt;
  }
  return b;
}
// |b_i' - b_i| in barycentric units, rounded up (error of the difference's rounding aside:
// it is exact in float, and within an ULP of itself in double).
template <fp::Scalar T>
std::uint64_t barycentric_units(double error, T exact) {
  const double units = std::ceil(error / barycentric_unit(exact));
  return units < 0x1p62 ? static_cast<std::uint64_t>(units) : UINT64_MAX;
}
// Each |b_i' - b_i| of an answer in barycentric units against the exact barycentrics:
// what classify's param_error (their largest) and b_accuracy both measure.
template <fp::Scalar T>
std::array<std::uint64_t, 3> barycentric_errors(const std::array<T, 3>& exact,
                                                const KernelAnswer<T>& a) {
  const T got[3] = {a.b0, a.b1, a.b2};
  std::array<std::uint64_t, 3> e{};
  for (std::size_t i = 0; i < 3; ++i)
    e[i] = barycentric_units(std::abs(double(got[i]) - double(exact[i])), exact[i]);
  return e;
}

struct TriangleSpec {
  static constexpr std::string_view name = "triangle";
  static constexpr auto& generated_classes = triangle_classes;
  static constexpr auto& classes = with_secondary<triangle_classes>;  // verify/secondary/
  static constexpr auto& variants = kernels::triangle_variants;
  static constexpr auto& wrong_variants = kernels::triangle_wrong_variants;

  // Primary rays: edge tolerances where cases sit at edges and vertices, t_min where
  // origins come near the plane.
  static bool policy_applies(policy::Kind k, std::string_view cls) {
    using policy::Kind;
    if (cls == "secondary")
      return std::find(std::begin(policy::secondary_kinds), std::end(policy::secondary_kinds), k) !=
             std::end(policy::secondary_kinds);
    if (k == Kind::edge_tolerance)
      return cls == "near_edge" || cls == "near_vertex" || cls == "shared_edge" ||
             cls == "shared_vertex";
    if (k == Kind::tmin_abs || k == Kind::tmin_rel)
      return cls == "generic" || cls == "parallel_plane";
    return false;
  }
  // The policy claim tolerance_widens (TriangleTruth::tolerance_requires_hit).
  template <class T>
  static bool tolerance_requires_hit(const TriangleCase<T>&, const TriangleTruth& truth,
                                     double eps) {
    return truth.tolerance_requires_hit(eps);
  }
  template <class T>
  static KernelAnswer<T> run_bounded(const kernels::TriangleVariant& v, const TriangleCase<T>& c,
                                     const policy::Policy& p) {
    const auto b = policy::bounds_for<T>(p, [&] { return magnitude(c); });
    if (const auto scene = v.template scene<T>()) return run_scene(scene, c, b);
    const auto k = v.template bounded<T>();
    return run_kernel_with(
        [&](const geom::Ray<T>& r, const geom::Triangle<T>& tri) { return k(r, tri, b); }, c);
  }
  // The case's magnitude: the largest |coordinate| of the ray's origin and the mesh.
  template <class T>
  static T magnitude(const TriangleCase<T>& c) {
    T m = std::max({std::abs(c.ray.origin.x), std::abs(c.ray.origin.y), std::abs(c.ray.origin.z)});
    for (const auto& t : c.mesh())
      for (const auto& v3 : {t.v0, t.v1, t.v2})
        m = std::max({m, std::abs(v3.x), std::abs(v3.y), std::abs(v3.z)});
    return m;
  }

  using Surface =
      secondary::TriangleSurface;  // the secondary class (verify/secondary/triangle.hpp)

  template <class T>
  using Case = TriangleCase<T>;
  using Truth = TriangleTruth;
  template <class T>
  using Answer = KernelAnswer<T>;

  // Case `index` of class `cls` for campaign seed `seed`: a pure function of the four
  // (triangle_generators.cpp).
  template <fp::Scalar T>
  static Case<T> generate(std::uint64_t seed, std::string_view cls, std::uint64_t index);
  template <class T>
  static Answer<T> run(const kernels::TriangleVariant& v, const Case<T>& c) {
    if (const auto scene = v.template scene<T>()) return run_scene(scene, c, kernels::Bounds<T>{});
    return run_kernel(v.template kernel<T>(), c);
  }
  // The accuracy claims (kernels/claim.hpp) of the kernel a variant is (or imitates, or is
  // the FMA build of): t_accuracy, the derived t error bound in ULPs on the triangle its
  // answer hit; b_accuracy, the derived barycentric bounds (kernels/triangle.hpp). A null
  // measure: the kernel has no derived bound.
  template <class T>
  using Hook = AccuracyHook<Case<T>, Truth, Answer<T>>;
  template <class T>
  static std::array<Hook<T>, 2> accuracy_checks_for(const kernels::TriangleVariant& v) {
    const std::string_view of = v.imitates.empty() ? v.name : v.imitates;
    const std::string_view kernel = of.substr(0, of.find('@'));
    std::array<Hook<T>, 2> out{Hook<T>{"t_accuracy"}, Hook<T>{"b_accuracy"}};
    if (kernel == "triangle.moller_trumbore") {
      out[0].measure = &t_measure<T, &kernels::moller_trumbore_t_error_ulps<T>>;
      out[1].measure = &b_measure<T, &kernels::moller_trumbore_b_error_bounds<T>>;
    }
    if (kernel == "triangle.buss") {  // running error bounds, of the build the variant is
      using E = kernels::error_bound::Evaluation;
      const bool fused = !v.build.empty();
      out[0].measure = fused ? &t_measure<T, &kernels::buss_t_error_ulps<T, E::contracted>>
                             : &t_measure<T, &kernels::buss_t_error_ulps<T>>;
      out[1].measure = fused ? &b_measure<T, &kernels::buss_b_error_bounds<T, E::contracted>>
                             : &b_measure<T, &kernels::buss_b_error_bounds<T>>;
    }
    if (kernel == "triangle.woop_watertight") {
      out[0].measure = &t_measure<T, &kernels::woop_watertight_t_error_ulps<T>>;
      out[1].measure = &b_measure<T, &kernels::woop_watertight_b_error_bounds<T>>;
    }
    return out;
  }
  // The t error of the hit triangle against the kernel's derived bound, in ULPs.
  template <class T, auto bound>
  static AccuracyMeasure t_measure(const Case<T>& c, const Truth& truth, const Answer<T>& a,
                                   const CaseResult& res) {
    if (a.triangle < 0) return {};
    return {res.ulp_error,
            bound(c.ray, c.triangles[std::size_t(a.triangle)], double(truth.template t<T>()))};
  }
  // The barycentric the furthest past its bound (or the nearest to it): its error and its
  // bound, in barycentric units; the bound takes up the exact barycentric's own rounding.
  template <class T, auto bounds>
  static AccuracyMeasure b_measure(const Case<T>& c, const Truth& truth, const Answer<T>& a,
                                   const CaseResult&) {
    const auto exact = exact_barycentrics(truth, a);
    if (!exact) return {};
    const std::array<double, 3> b = {double((*exact)[0]), double((*exact)[1]), double((*exact)[2])};
    const auto bound = bounds(c.ray, c.triangles[std::size_t(a.triangle)], b);
    const auto error = barycentric_errors(*exact, a);
    AccuracyMeasure out;
    double worst = -INFINITY;
    for (std::size_t i = 0; i < 3; ++i) {
      if (!std::isfinite(bound[i])) return {};
      const T e = (*exact)[i];
      const double half_ulp = 0.5 * std::abs(double(std::nextafter(e, T(INFINITY))) - double(e));
      const AccuracyMeasure m{error[i], barycentric_units(bound[i] + half_ulp, e)};
      const double excess = double(m.error) - double(m.bound);
      if (excess > worst) worst = excess, out = m;
    }
    return out;
  }
  template <class T>
  static Truth judge(const Case<T>& c, bool exact_strings);  // families/triangle.cpp
  template <class T>
  static CaseResult classify(const Truth& truth, const Answer<T>& answer);
  template <class T>
  static nlohmann::json case_to_json(const Case<T>& c, const CaseOrigin& o);
  static std::variant<Case<float>, Case<double>> case_from_json(const nlohmann::json& j);
  template <class T>
  static nlohmann::json answer_json(const Answer<T>& a) {
    if (!a.hit) return {{"hit", false}};
    return {{"hit", true},
            {"t", hex(a.t)},
            {"t_decimal", json_number(double(a.t))},
            {"barycentric", {hex(a.b0), hex(a.b1), hex(a.b2)}},
            {"triangle", a.triangle}};
  }
  template <class T>
  static nlohmann::json truth_json(const Truth& t) {
    nlohmann::json verdicts = nlohmann::json::array();
    for (std::size_t i = 0; i < t.count; ++i) {
      const auto& v = t.verdicts[i];
      verdicts.push_back({{"decision", oracle::to_string(v.decision)},
                          {"boundary", oracle::to_string(v.boundary)},
                          {"margin_bucket", bucket_key(v.margin_bucket)}});
    }
    nlohmann::json j = {{"must_hit", t.must_hit},
                        {"may_hit", t.may_hit},
                        {"silhouette", t.silhouette},
                        {"margin", json_number(t.margin)},
                        {"margin_bucket", bucket_key(t.margin_bucket)},
                        {"verdicts", verdicts}};
    if (std::isfinite(t.template t<T>())) j["t"] = hex(t.template t<T>());
    return j;
  }
  template <class T>
  static void describe(const Case<T>&, const Truth& truth, std::ostream& out) {
    if (!truth.input_finite) return describe_nonfinite_input(out);
    out << "exact: "
        << (truth.must_hit  ? "hit"
            : truth.may_hit ? "boundary"
                            : "miss")
        << ", margin " << truth.margin << " (bucket " << bucket_key(truth.margin_bucket) << ")";
    if (std::isfinite(truth.template t<T>()))
      out << ", t = " << hex(truth.template t<T>()) << " (" << truth.template t<T>() << ")";
    out << "\n";
    for (std::size_t i = 0; i < truth.count; ++i) {
      const auto& v = truth.verdicts[i];
      out << "  triangle " << i << ": " << oracle::to_string(v.decision);
      if (v.boundary != oracle::BoundaryKind::none)
        out << " (" << oracle::to_string(v.boundary) << ")";
      if (!v.t_exact.empty()) out << ", t = " << v.t_exact;
      if (!v.barycentric_exact[0].empty())
        out << ", barycentric = (" << v.barycentric_exact[0] << ", " << v.barycentric_exact[1]
            << ", " << v.barycentric_exact[2] << ")";
      out << "\n";
    }
  }
};

}  // namespace rayrobust::verify
