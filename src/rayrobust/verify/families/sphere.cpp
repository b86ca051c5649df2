// The sphere family's registration and its secondary-ray hook.
#include "rayrobust/verify/families/sphere.hpp"

#include "rayrobust/verify/family_impl.hpp"
#include "rayrobust/verify/sphere_secondary.hpp"

namespace rayrobust::verify {

struct SphereSpec::Secondary {
  static UnitResult run_unit(std::uint64_t seed, const std::string& scalar, std::uint64_t begin,
                             std::uint64_t end, const std::vector<std::string>& names,
                             const std::vector<policy::Policy>& points) {
    // Only correct variants have bounded forms; the wrong ones are not spawned from.
    std::vector<std::string> bounded;
    for (const auto& n : names)
      for (const auto& v : kernels::sphere_bounded_variants)
        if (v.name == n) bounded.push_back(n);
    return run_sphere_secondary(seed, scalar, begin, end, bounded, points);
  }
  static nlohmann::json case_json(std::uint64_t seed, std::uint64_t index, const std::string& scalar) {
    const CaseOrigin o{seed, "secondary", index};
    return scalar == "float"
               ? sphere_secondary_case_json(generate_sphere_secondary<float>(seed, index), o)
               : sphere_secondary_case_json(generate_sphere_secondary<double>(seed, index), o);
  }
  static bool is_case(const nlohmann::json& j) { return is_sphere_secondary_case(j); }
  static void replay(const nlohmann::json& j, std::ostream& out) { replay_sphere_secondary(j, out); }
};

static_assert(FamilySpec<SphereSpec>);

const Family& sphere_family() {
  static const FamilyImpl<SphereSpec> family;
  return family;
}

}  // namespace rayrobust::verify
