// Recommendations: from the secondary class's tallies in a results file, per kernel,
// scalar and spawn policy, the smallest swept parameter with no self-hit observed, the
// upper 95% bound on its self-hit rate (Clopper-Pearson), and the share of genuine
// nearby contacts it loses; and, per scene scale, where no value works. Read from
// results.json alone, as the report is.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace rayrobust::report {

// A proportion k / n with its two-sided 95% Clopper-Pearson interval (Boost.Math's
// inverse incomplete beta function); [0, 1] when n = 0.
struct Rate {
  std::uint64_t count = 0, n = 0;
  double lo = 0, hi = 1;
  double value() const { return n ? double(count) / double(n) : 0.0; }
};
Rate clopper_pearson(std::uint64_t count, std::uint64_t n, double confidence = 0.95);

// x in [0, 1] as a percentage, two significant digits ("%.1e%" below 1e-4); `zero`
// for 0.
std::string percent_text(double x, const char* zero);

// The secondary strata's legend in a results file: stratum key -> scene scale (log2).
std::map<int, int> secondary_scales(const nlohmann::json& results);

struct PolicyPoint {
  double param = 0;
  std::string label;  // "tmin_abs(1e-04)"
  Rate self_hit;      // over spawned secondary rays
  Rate lost_contact;  // over genuine nearby contacts
};

struct ScaleVerdict {
  int scale_log2 = 0;
  std::optional<std::size_t> smallest_clean;  // index into points: no self-hit at this scale
};

struct Recommendation {
  std::string kernel, scalar, policy;
  std::vector<PolicyPoint> points;    // in grid order (largest parameter first)
  std::optional<std::size_t> chosen;  // the smallest parameter with no self-hit
  std::vector<ScaleVerdict> scales;
  std::string verdict;  // one plain sentence
};

struct RecommendOptions {
  std::string kernel;             // "" for every kernel (a glob is matched by the caller)
  std::optional<int> scale_log2;  // only this scene scale's stratum
};

// Throws ResultsFormatError (report_md.hpp) on a file without the needed fields.
std::vector<Recommendation> recommend(const nlohmann::json& results,
                                      const RecommendOptions& options);

// The recommendations as a Markdown section body (a table per scalar and the verdicts).
std::string recommend_markdown(const std::vector<Recommendation>& recs);

}  // namespace rayrobust::report
