// The quadric family's traits for FamilyImpl.
#include <cmath>

#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/family_impl.hpp"
#include "rayrobust/verify/json_util.hpp"
#include "rayrobust/verify/quadric_case.hpp"
#include "rayrobust/verify/tally.hpp"

namespace rayrobust::verify {
namespace {

constexpr const char* coefficient_names[] = {"A", "B", "C", "D", "E", "F", "G", "H", "J", "K"};

struct QuadricTraits {
  static constexpr std::string_view name = "quadric";
  static constexpr auto& classes = quadric_classes;
  static constexpr auto& variants = kernels::quadric_variants;
  static constexpr auto& wrong_variants = kernels::quadric_wrong_variants;
  template <class T>
  using Case = QuadricCase<T>;
  using Truth = QuadricTruth;
  template <class T>
  using Answer = kernels::QuadricHit<T>;

  template <class T>
  static Case<T> generate(std::uint64_t seed, const std::string& cls, std::uint64_t index) {
    return generate_quadric_case<T>(seed, cls, index);
  }
  template <class T>
  static Answer<T> run(const kernels::QuadricVariant& v, const Case<T>& c) {
    return v.template kernel<T>()(c.ray, c.quadric);
  }
  template <class T>
  static nlohmann::json case_to_json(const Case<T>& c, const CaseOrigin& o) {
    auto j = case_json_header<T>("quadric", o);
    j["ray"] = ray_json(c.ray);
    nlohmann::json q = nlohmann::json::object();
    for (std::size_t i = 0; i < geom::Quadric<T>::size; ++i) q[coefficient_names[i]] = hex(c.quadric[i]);
    j["quadric"] = q;
    return j;
  }
  template <class T>
  static Case<T> case_from(const nlohmann::json& j) {
    if (!j.contains("quadric") || !j["quadric"].is_object())
      throw CaseFormatError("missing object \"quadric\"");
    const auto& q = j["quadric"];
    Case<T> c{ray_from<T>(j), {}};
    for (std::size_t i = 0; i < geom::Quadric<T>::size; ++i)
      c.quadric[i] = scalar_from<T>(q.value(coefficient_names[i], nlohmann::json()),
                                    std::string("quadric.") + coefficient_names[i]);
    return c;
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
                        {"root", v.root},
                        {"margin", json_number(v.margin)},
                        {"margin_bucket", bucket_key(v.margin_bucket)}};
    if (std::isfinite(t.template t<T>())) j["t"] = hex(t.template t<T>());
    if (std::isfinite(t.template other<T>())) j["other_root"] = hex(t.template other<T>());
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
    if (v.decision == oracle::Decision::hit) out << ", root " << v.root;
    out << ", margin " << v.margin << " (bucket " << bucket_key(v.margin_bucket) << ")";
    if (std::isfinite(truth.template t<T>()))
      out << ", t = " << hex(truth.template t<T>()) << " (" << truth.template t<T>() << ")";
    if (!v.a_exact.empty())
      out << "; a t^2 + b t + c with a = " << v.a_exact << ", b = " << v.b_exact << ", c = " << v.c_exact;
    out << "\n";
  }
};

}  // namespace

const Family& quadric_family() {
  static const FamilyImpl<QuadricTraits> family;
  return family;
}

}  // namespace rayrobust::verify
