// A kernel family (triangle, sphere, ...) as the campaign, the CLI and the report see it,
// at run time: its classes, its variants, and how to run and judge a chunk of its cases.
// Each is one template, FamilyImpl (family_impl.hpp), over the family's spec
// (family_spec.hpp); families() holds one per spec of cmake/Families.cmake, in that order
// (CONTRIBUTING.md).
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rayrobust/kernels/registry.hpp"
#include "rayrobust/policy/policy.hpp"
#include "rayrobust/verify/oracle_stats.hpp"
#include "rayrobust/verify/tally.hpp"

namespace rayrobust::verify {

namespace secondary {
struct Counters;
}

struct UnitResult {
  std::vector<Tally> tallies;  // one per selected variant, in the order asked
  OracleStats oracle;
  std::vector<double> kernel_seconds;
};

// What the generator draws for one class: binary exponents (floor(log2 x)) of the exact
// t where the exact answer has a point ahead (t > 0), and of the direction's length (its
// largest component, which is within a factor sqrt(3) of it).
struct CaseHistograms {
  std::uint64_t cases = 0, with_t = 0, zero_directions = 0;
  std::map<int, std::uint64_t> t_log2, direction_log2;
  void merge(const CaseHistograms& o);
};

class Family {
 public:
  virtual ~Family() = default;
  virtual std::string_view name() const = 0;
  virtual std::span<const std::string_view> classes() const = 0;
  // Correct variants first, then their FMA twins (`name@fma`, only where fma::available()),
  // then the deliberately wrong ones.
  virtual std::vector<kernels::VariantInfo> variants() const = 0;
  // Cases [begin, end) of class `cls` in `scalar` ("float" or "double"), judged
  // once by the oracle and run through each named variant of this family, first with
  // no policy, then, for the cases below `policy_cases`, under every point of each
  // policy kind in `kinds` that applies to the class (policy::Kind's sweep grids). The
  // `secondary` class has no policy-free run of its own: policy `none` is one of its
  // points.
  virtual UnitResult run_unit(std::uint64_t seed, const std::string& scalar, const std::string& cls,
                              std::uint64_t begin, std::uint64_t end,
                              const std::vector<std::string>& variant_names,
                              const std::vector<policy::Kind>& kinds = {},
                              std::uint64_t policy_cases = 0) const = 0;
  // The policy points run on class `cls` in `scalar` for the kinds asked, in order.
  virtual std::vector<policy::Policy> policies(const std::string& cls, const std::string& scalar,
                                               const std::vector<policy::Kind>& kinds) const = 0;
  // Case `index` of a campaign, as a replayable case file.
  virtual nlohmann::json case_json(std::uint64_t seed, const std::string& cls, std::uint64_t index,
                                   const std::string& scalar) const = 0;
  // Every variant on one case beside the exact answer; throws CaseFormatError.
  virtual void replay(const nlohmann::json& case_file, std::ostream& out) const = 0;

  // Histograms of cases [0, cases) of a generated class (not `secondary`) in `scalar`.
  virtual CaseHistograms case_histograms(std::uint64_t seed, const std::string& scalar,
                                         const std::string& cls, std::uint64_t cases) const = 0;

  // The names of the secondary class's tally counters, by role; null for a family
  // without the class.
  virtual const secondary::Counters* secondary_counters() const = 0;

  bool has_class(std::string_view cls) const;
  // The most cases per class and scalar the default campaign gives the family (its spec's
  // default_cases: a slow oracle's), 0 for no limit (CampaignConfig::family_case_limits).
  virtual std::uint64_t default_cases() const = 0;
};

// Every family, in report order.
std::span<const Family* const> families();
const Family* find_family(std::string_view name);

// Every variant of every family: the correct ones and, if asked, the FMA twins (where
// available) and the deliberately wrong ones.
std::vector<kernels::VariantInfo> all_variants(bool include_wrong, bool include_fma = false);
const kernels::VariantInfo* find_variant(std::string_view name);

}  // namespace rayrobust::verify
