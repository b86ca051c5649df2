// The cylinder family's traits for FamilyImpl.
#include <cmath>

#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/family_impl.hpp"
#include "rayrobust/verify/json_util.hpp"
#include "rayrobust/verify/cylinder_case.hpp"
#include "rayrobust/verify/tally.hpp"

namespace rayrobust::verify {
namespace {

struct CylinderTraits {
  static constexpr std::string_view name = "cylinder";
  static constexpr auto& classes = cylinder_classes;
  static constexpr auto& variants = kernels::cylinder_variants;
  static constexpr auto& wrong_variants = kernels::cylinder_wrong_variants;
  static constexpr auto& bounded_variants = kernels::cylinder_bounded_variants;

  template <class T>
  using Case = CylinderCase<T>;
  using Truth = CylinderTruth;
  template <class T>
  using Answer = kernels::CylinderHit<T>;

  // The slab policies (conservative far parameter, rim and cap tolerance) where
  // decisions turn on nearly equal parameters: rays grazing the side, nearly parallel
  // to a cap, and aimed at the rim.
  static bool policy_applies(policy::Kind k, std::string_view cls) {
    if (k != policy::Kind::conservative && k != policy::Kind::edge_tolerance) return false;
    return cls == "grazing" || cls == "parallel_plane" || cls == "near_edge";
  }
  template <class T>
  static Answer<T> run_bounded(const kernels::Variant<kernels::CylinderBoundedKernel>& v,
                               const Case<T>& c, const policy::Policy& p) {
    kernels::Bounds<T> b;
    b.conservative = p.kind == policy::Kind::conservative;
    if (p.kind == policy::Kind::edge_tolerance) b.edge = T(p.param);
    return v.template kernel<T>()(c.ray, c.cylinder, b);
  }

  template <class T>
  static Case<T> generate(std::uint64_t seed, const std::string& cls, std::uint64_t index) {
    return generate_cylinder_case<T>(seed, cls, index);
  }
  template <class T>
  static Answer<T> run(const kernels::CylinderVariant& v, const Case<T>& c) {
    return v.template kernel<T>()(c.ray, c.cylinder);
  }
  template <class T>
  static nlohmann::json case_to_json(const Case<T>& c, const CaseOrigin& o) {
    auto j = case_json_header<T>("cylinder", o);
    j["ray"] = ray_json(c.ray);
    j["cylinder"] = {{"base", vec_json(c.cylinder.base)},
                     {"axis", vec_json(c.cylinder.axis)},
                     {"radius", hex(c.cylinder.radius)}};
    return j;
  }
  template <class T>
  static Case<T> case_from(const nlohmann::json& j) {
    if (!j.contains("cylinder") || !j["cylinder"].is_object())
      throw CaseFormatError("missing object \"cylinder\"");
    const auto& s = j["cylinder"];
    return {ray_from<T>(j),
            {vec_from<T>(s.value("base", nlohmann::json()), "cylinder.base"),
             vec_from<T>(s.value("axis", nlohmann::json()), "cylinder.axis"),
             scalar_from<T>(s.value("radius", nlohmann::json()), "cylinder.radius")}};
  }
  static std::variant<Case<float>, Case<double>> case_from_json(const nlohmann::json& j) {
    const auto h = case_header(j);
    if (h.scalar == "float") return case_from<float>(j);
    return case_from<double>(j);
  }
  template <class T>
  static nlohmann::json answer_json(const Answer<T>& a) {
    if (!a.hit) return {{"hit", false}};
    return {{"hit", true}, {"t", hex(a.t)}, {"t_decimal", json_number(double(a.t))}, {"part", a.part}};
  }
  template <class T>
  static nlohmann::json truth_json(const Truth& t) {
    const auto& v = t.verdict;
    nlohmann::json j = {{"decision", oracle::to_string(v.decision)},
                        {"boundary", oracle::to_string(v.boundary)},
                        {"part", v.part},
                        {"margin", json_number(v.margin)},
                        {"margin_bucket", bucket_key(v.margin_bucket)}};
    if (std::isfinite(t.template t<T>())) j["t"] = hex(t.template t<T>());
    if (std::isfinite(t.template other<T>())) j["other_end"] = hex(t.template other<T>());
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
    static constexpr const char* parts[] = {"side", "base cap", "top cap"};
    if (v.decision == oracle::Decision::hit) out << ", through the " << parts[v.part];
    out << ", margin " << v.margin << " (bucket " << bucket_key(v.margin_bucket) << ")";
    if (std::isfinite(truth.template t<T>()))
      out << ", t = " << hex(truth.template t<T>()) << " (" << truth.template t<T>() << ")";
    if (!v.x_exact.empty()) out << "; side roots X -+ sqrt(Z), X = " << v.x_exact << ", Z = " << v.z_exact;
    out << "\n";
  }
};

}  // namespace

const Family& cylinder_family() {
  static const FamilyImpl<CylinderTraits> family;
  return family;
}

}  // namespace rayrobust::verify
