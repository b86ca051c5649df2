// The triangle family's traits for FamilyImpl.
#include <cmath>

#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/family_impl.hpp"
#include "rayrobust/verify/json_util.hpp"
#include "rayrobust/verify/triangle_check.hpp"

namespace rayrobust::verify {
namespace {

struct TriangleTraits {
  static constexpr std::string_view name = "triangle";
  static constexpr auto& classes = triangle_classes;
  static constexpr auto& variants = kernels::triangle_variants;
  static constexpr auto& wrong_variants = kernels::triangle_wrong_variants;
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
