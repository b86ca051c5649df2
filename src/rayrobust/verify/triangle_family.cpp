// The triangle family's traits for FamilyImpl.
#include <algorithm>
#include <cmath>

#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/family_impl.hpp"
#include "rayrobust/verify/json_util.hpp"
#include "rayrobust/verify/secondary/triangle.hpp"
#include "rayrobust/verify/triangle_check.hpp"

namespace rayrobust::verify {
namespace {

// The generated classes, then `secondary` (triangle_secondary.hpp).
constexpr std::string_view classes_with_secondary[] = {
    triangle_classes[0], triangle_classes[1], triangle_classes[2], triangle_classes[3],
    triangle_classes[4], triangle_classes[5], triangle_classes[6], "secondary"};
static_assert(std::size(triangle_classes) == 7, "list the new class above");

struct TriangleTraits {
  static constexpr std::string_view name = "triangle";
  static constexpr auto& classes = classes_with_secondary;
  static constexpr auto& variants = kernels::triangle_variants;
  static constexpr auto& wrong_variants = kernels::triangle_wrong_variants;
  static constexpr auto& bounded_variants = kernels::triangle_bounded_variants;

  // Primary rays: edge tolerances where cases sit at edges and vertices, t_min where
  // origins come near the plane.
  static bool policy_applies(policy::Kind k, std::string_view cls) {
    using policy::Kind;
    if (cls == "secondary")
      return std::find(std::begin(policy::secondary_kinds), std::end(policy::secondary_kinds), k) !=
             std::end(policy::secondary_kinds);
    if (k == Kind::edge_tolerance)
      return cls == "near_edge" || cls == "near_vertex" || cls == "shared_edge" || cls == "shared_vertex";
    if (k == Kind::tmin_abs || k == Kind::tmin_rel) return cls == "generic" || cls == "parallel_plane";
    return false;
  }
  template <class T>
  static KernelAnswer<T> run_bounded(const kernels::Variant<kernels::TriangleBoundedKernel>& v,
                                     const TriangleCase<T>& c, const policy::Policy& p) {
    kernels::Bounds<T> b;
    if (p.kind == policy::Kind::edge_tolerance) b.edge = T(p.param);
    if (p.kind == policy::Kind::tmin_abs) b.t_min = T(p.param);
    if (p.kind == policy::Kind::tmin_rel) {
      T m = std::max({std::abs(c.ray.origin.x), std::abs(c.ray.origin.y), std::abs(c.ray.origin.z)});
      for (const auto& t : c.mesh())
        for (const auto& v3 : {t.v0, t.v1, t.v2})
          m = std::max({m, std::abs(v3.x), std::abs(v3.y), std::abs(v3.z)});
      b.t_min = T(p.param) * m;
    }
    const auto k = v.template kernel<T>();
    return run_kernel_with([&](const geom::Ray<T>& r, const geom::Triangle<T>& tri) { return k(r, tri, b); }, c);
  }

  static constexpr bool secondary = true;
  static UnitResult run_secondary(std::uint64_t seed, const std::string& scalar, std::uint64_t begin,
                                  std::uint64_t end, const std::vector<std::string>& names,
                                  const std::vector<policy::Policy>& points) {
    // Only correct variants have bounded forms; the wrong ones are not spawned from.
    std::vector<std::string> bounded;
    for (const auto& n : names)
      for (const auto& v : bounded_variants)
        if (v.name == n) bounded.push_back(n);
    return run_triangle_secondary(seed, scalar, begin, end, bounded, points);
  }
  static nlohmann::json secondary_case_json(std::uint64_t seed, std::uint64_t index,
                                            const std::string& scalar) {
    const CaseOrigin o{seed, "secondary", index};
    return scalar == "float" ? verify::secondary_case_json(generate_triangle_secondary<float>(seed, index), o)
                             : verify::secondary_case_json(generate_triangle_secondary<double>(seed, index), o);
  }
  static bool is_secondary_case(const nlohmann::json& j) { return verify::is_secondary_case(j); }
  static void replay_secondary(const nlohmann::json& j, std::ostream& out) {
    replay_triangle_secondary(j, out);
  }
  template <class T>
  using Case = TriangleCase<T>;
  using Truth = TriangleTruth;
  template <class T>
  using Answer = KernelAnswer<T>;

  template <class T>
  static Case<T> generate(std::uint64_t seed, const std::string& cls, std::uint64_t index) {
    return generate_triangle_case<T>(seed, cls, index);
  }
  template <class T>
  static Answer<T> run(const kernels::TriangleVariant& v, const Case<T>& c) {
    return run_kernel(v.template kernel<T>(), c);
  }
  template <class T>
  static nlohmann::json case_to_json(const Case<T>& c, const CaseOrigin& o) {
    return verify::case_to_json(c, o);
  }
  static std::variant<Case<float>, Case<double>> case_from_json(const nlohmann::json& j) {
    return verify::case_from_json(j).triangle_case;
  }
  template <class T>
  static nlohmann::json answer_json(const Answer<T>& a) {
    if (!a.hit) return {{"hit", false}};
    return {{"hit", true}, {"t", hex(a.t)}, {"t_decimal", json_number(double(a.t))},
            {"barycentric", {hex(a.b0), hex(a.b1), hex(a.b2)}}, {"triangle", a.triangle}};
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
    if (!truth.input_finite) {
      out << "input has non-finite coordinates: no exact answer exists\n";
      return;
    }
    out << "exact: " << (truth.must_hit ? "hit" : truth.may_hit ? "boundary" : "miss")
        << ", margin " << truth.margin << " (bucket " << bucket_key(truth.margin_bucket) << ")";
    if (std::isfinite(truth.template t<T>()))
      out << ", t = " << hex(truth.template t<T>()) << " (" << truth.template t<T>() << ")";
    out << "\n";
    for (std::size_t i = 0; i < truth.count; ++i) {
      const auto& v = truth.verdicts[i];
      out << "  triangle " << i << ": " << oracle::to_string(v.decision);
      if (v.boundary != oracle::BoundaryKind::none) out << " (" << oracle::to_string(v.boundary) << ")";
      if (!v.t_exact.empty()) out << ", t = " << v.t_exact;
      if (!v.barycentric_exact[0].empty())
        out << ", barycentric = (" << v.barycentric_exact[0] << ", " << v.barycentric_exact[1]
            << ", " << v.barycentric_exact[2] << ")";
      out << "\n";
    }
  }
};

}  // namespace

const Family& triangle_family() {
  static const FamilyImpl<TriangleTraits> family;
  return family;
}

}  // namespace rayrobust::verify
