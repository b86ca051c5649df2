// The plane (ray-plane) and line (line-plane) families' traits for FamilyImpl: one case
// type, one generator and one oracle, read with ray or line semantics.
#include <cmath>

#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/family_impl.hpp"
#include "rayrobust/verify/json_util.hpp"
#include "rayrobust/verify/plane_case.hpp"
#include "rayrobust/verify/tally.hpp"

namespace rayrobust::verify {
namespace {

struct RayPlane {
  static constexpr std::string_view name = "plane";
  static constexpr auto semantics = oracle::PlaneSemantics::ray;
  static constexpr auto& variants = kernels::plane_variants;
  static constexpr auto& wrong_variants = kernels::plane_wrong_variants;
};

struct LinePlane {
  static constexpr std::string_view name = "line";
  static constexpr auto semantics = oracle::PlaneSemantics::line;
  static constexpr auto& variants = kernels::line_variants;
  static constexpr auto& wrong_variants = kernels::line_wrong_variants;
};

template <class Semantics>
struct PlaneTraits {
  static constexpr std::string_view name = Semantics::name;
  static constexpr auto& classes = plane_classes;
  static constexpr auto& variants = Semantics::variants;
  static constexpr auto& wrong_variants = Semantics::wrong_variants;
  template <class T>
  using Case = PlaneCase<T>;
  using Truth = PlaneTruth;
  template <class T>
  using Answer = kernels::PlaneHit<T>;

  template <class T>
  static Case<T> generate(std::uint64_t seed, const std::string& cls, std::uint64_t index) {
    return generate_plane_case<T>(name, seed, cls, index);
  }
  template <class T>
  static Truth judge(const Case<T>& c, bool exact_strings) {
    return verify::judge(c, Semantics::semantics, exact_strings);
  }
  template <class T>
  static Answer<T> run(const kernels::PlaneVariant& v, const Case<T>& c) {
    return v.template kernel<T>()(c.ray, c.plane);
  }
  template <class T>
  static nlohmann::json case_to_json(const Case<T>& c, const CaseOrigin& o) {
    auto j = case_json_header<T>(name, o);
    j["ray"] = ray_json(c.ray);
    j["plane"] = {{"normal", vec_json(c.plane.normal)}, {"offset", hex(c.plane.offset)}};
    return j;
  }
  template <class T>
  static Case<T> case_from(const nlohmann::json& j) {
    if (!j.contains("plane") || !j["plane"].is_object())
      throw CaseFormatError("missing object \"plane\"");
    const auto& p = j["plane"];
    return {ray_from<T>(j),
            {vec_from<T>(p.value("normal", nlohmann::json()), "plane.normal"),
             scalar_from<T>(p.value("offset", nlohmann::json()), "plane.offset")}};
  }
  static std::variant<Case<float>, Case<double>> case_from_json(const nlohmann::json& j) {
    const auto h = case_header(j);
    if (h.scalar == "float") return case_from<float>(j);
    return case_from<double>(j);
  }
  template <class T>
  static nlohmann::json answer_json(const Answer<T>& a) {
    if (!a.hit) return {{"hit", false}};
    return {{"hit", true}, {"t", hex(a.t)}, {"t_decimal", json_number(double(a.t))}};
  }
  template <class T>
  static nlohmann::json truth_json(const Truth& t) {
    const auto& v = t.verdict;
    nlohmann::json j = {{"decision", oracle::to_string(v.decision)},
                        {"boundary", oracle::to_string(v.boundary)},
                        {"margin", json_number(v.margin)},
                        {"margin_bucket", bucket_key(v.margin_bucket)}};
    if (std::isfinite(t.template t<T>())) j["t"] = hex(t.template t<T>());
    return j;
  }
  template <class T>
  static void describe(const Case<T>&, const Truth& truth, std::ostream& out) {
    if (!truth.input_finite) {
      out << "input has non-finite coordinates: no exact answer exists\n";
      return;
    }
    const auto& v = truth.verdict;
    out << "exact: " << oracle::to_string(v.decision);
    if (v.boundary != oracle::BoundaryKind::none) out << " (" << oracle::to_string(v.boundary) << ")";
    out << ", margin " << v.margin << " (bucket " << bucket_key(v.margin_bucket) << ")";
    if (std::isfinite(truth.template t<T>()))
      out << ", t = " << hex(truth.template t<T>()) << " (" << truth.template t<T>() << ")";
    if (!v.t_exact.empty()) out << "; t* = (d - p.n) / (u.n) = " << v.t_exact;
    out << " (" << (name == "plane" ? "ray: t > 0" : "line: any t") << ")";
    out << "\n";
  }
};

}  // namespace

const Family& plane_family() {
  static const FamilyImpl<PlaneTraits<RayPlane>> family;
  return family;
}

const Family& line_family() {
  static const FamilyImpl<PlaneTraits<LinePlane>> family;
  return family;
}

}  // namespace rayrobust::verify
