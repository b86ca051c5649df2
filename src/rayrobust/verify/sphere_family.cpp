// The sphere family's traits for FamilyImpl.
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/family_impl.hpp"
#include "rayrobust/verify/json_util.hpp"
#include "rayrobust/verify/secondary/sphere.hpp"
#include "rayrobust/verify/sphere_case.hpp"
#include "rayrobust/verify/tally.hpp"

namespace rayrobust::verify {
namespace {

// The generated classes, then `secondary` (sphere_secondary.hpp).
template <std::size_t... I>
constexpr auto with_secondary(std::index_sequence<I...>) {
  return std::array<std::string_view, sizeof...(I) + 1>{sphere_classes[I]..., "secondary"};
}
constexpr auto classes_with_secondary =
    with_secondary(std::make_index_sequence<std::size(sphere_classes)>());

struct SphereTraits {
  static constexpr std::string_view name = "sphere";
  static constexpr auto& classes = classes_with_secondary;
  static constexpr auto& variants = kernels::sphere_variants;
  static constexpr auto& wrong_variants = kernels::sphere_wrong_variants;

  // Policies apply to the secondary class only (primary sphere rays are not swept).
  static bool policy_applies(policy::Kind k, std::string_view cls) {
    return cls == "secondary" &&
           std::find(std::begin(policy::secondary_kinds), std::end(policy::secondary_kinds), k) !=
               std::end(policy::secondary_kinds);
  }
  static constexpr bool secondary = true;
  static UnitResult run_secondary(std::uint64_t seed, const std::string& scalar, std::uint64_t begin,
                                  std::uint64_t end, const std::vector<std::string>& names,
                                  const std::vector<policy::Policy>& points) {
    // Only correct variants have bounded forms; the wrong ones are not spawned from.
    std::vector<std::string> bounded;
    for (const auto& n : names)
      for (const auto& v : kernels::sphere_bounded_variants)
        if (v.name == n) bounded.push_back(n);
    return run_sphere_secondary(seed, scalar, begin, end, bounded, points);
  }
  static nlohmann::json secondary_case_json(std::uint64_t seed, std::uint64_t index,
                                            const std::string& scalar) {
    const CaseOrigin o{seed, "secondary", index};
    return scalar == "float"
               ? sphere_secondary_case_json(generate_sphere_secondary<float>(seed, index), o)
               : sphere_secondary_case_json(generate_sphere_secondary<double>(seed, index), o);
  }
  static bool is_secondary_case(const nlohmann::json& j) { return is_sphere_secondary_case(j); }
  static void replay_secondary(const nlohmann::json& j, std::ostream& out) {
    replay_sphere_secondary(j, out);
  }
  template <class T>
  using Case = SphereCase<T>;
  using Truth = SphereTruth;
  template <class T>
  using Answer = kernels::SphereHit<T>;

  template <class T>
  static Case<T> generate(std::uint64_t seed, const std::string& cls, std::uint64_t index) {
    return generate_sphere_case<T>(seed, cls, index);
  }
  template <class T>
  static Answer<T> run(const kernels::SphereVariant& v, const Case<T>& c) {
    return v.template kernel<T>()(c.ray, c.sphere);
  }
  template <class T>
  static nlohmann::json case_to_json(const Case<T>& c, const CaseOrigin& o) {
    return verify::case_to_json(c, o);
  }
  template <class T>
  static Case<T> case_from(const nlohmann::json& j) {
    if (!j.contains("sphere") || !j["sphere"].is_object())
      throw CaseFormatError("missing object \"sphere\"");
    const auto& s = j["sphere"];
    return {ray_from<T>(j),
            {vec_from<T>(s.value("centre", nlohmann::json()), "sphere.centre"),
             scalar_from<T>(s.value("radius", nlohmann::json()), "sphere.radius")}};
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
    if (v.decision == oracle::Decision::hit) out << ", root " << (v.root == 1 ? "near" : "far (origin inside)");
    out << ", margin " << v.margin << " (bucket " << bucket_key(v.margin_bucket) << ")";
    if (std::isfinite(truth.template t<T>()))
      out << ", t = " << hex(truth.template t<T>()) << " (" << truth.template t<T>() << ")";
    if (!v.x_exact.empty()) out << "; roots X -+ sqrt(Z), X = " << v.x_exact << ", Z = " << v.z_exact;
    out << "\n";
  }
};

}  // namespace

template <fp::Scalar T>
nlohmann::json case_to_json(const SphereCase<T>& c, const CaseOrigin& o) {
  auto j = case_json_header<T>("sphere", o);
  j["ray"] = ray_json(c.ray);
  j["sphere"] = {{"centre", vec_json(c.sphere.centre)}, {"radius", hex(c.sphere.radius)}};
  return j;
}
template nlohmann::json case_to_json<float>(const SphereCase<float>&, const CaseOrigin&);
template nlohmann::json case_to_json<double>(const SphereCase<double>&, const CaseOrigin&);

const Family& sphere_family() {
  static const FamilyImpl<SphereTraits> family;
  return family;
}

}  // namespace rayrobust::verify
