// Tallies: counts of outcomes per margin bucket, a histogram of t error in ULPs and
// the worst cases kept whole. Tallies add: merging in any grouping gives the same
// result, so threads, shards and machines can split a campaign freely.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "rayrobust/verify/outcome.hpp"

namespace rayrobust::verify {

struct WorstCase {
  // Severity key, compared lexicographically; larger is worse. The case index breaks
  // ties (smaller index first), so the kept set never depends on the split.
  int rank = 0;
  std::int64_t subkey = 0;
  std::uint64_t index = 0;
  nlohmann::json record;  // the whole case, both answers, margin, seed, index

  bool worse_than(const WorstCase& o) const {
    if (rank != o.rank) return rank > o.rank;
    if (subkey != o.subkey) return subkey > o.subkey;
    return index < o.index;
  }
};

struct Tally {
  std::string kernel, scalar, cls;
  // The epsilon policy the kernel ran under ("none", or a kind of
  // src/rayrobust/policy/policy.hpp) and its swept parameter (0 when it has none).
  std::string policy = "none";
  double param = 0;
  std::uint64_t cases = 0;
  OutcomeCounts outcomes{};
  std::map<int, OutcomeCounts> by_bucket;      // margin bucket -> counts
  std::map<int, std::uint64_t> ulp_histogram;  // ulp_bin(ulp error) -> count
  std::uint64_t ulp_max = 0;
  // The same for the correct hits' surface parameters (CaseResult::param_error), where the
  // family measures them (JSON "param_ulp_histogram", "param_ulp_max": only then written).
  std::map<int, std::uint64_t> param_histogram;
  std::uint64_t param_max = 0;
  // Per stratum (e.g. far_origin's distance decade, 10^k): outcome counts and the
  // t error histogram, so growth with distance can be read off one tally.
  struct Stratum {
    OutcomeCounts outcomes{};
    std::map<int, std::uint64_t> ulp_histogram;
    std::uint64_t ulp_max = 0;
  };
  std::map<int, Stratum> strata;
  // Named counts beside the outcomes (secondary rays: origins on the wrong side, error
  // boxes that contain the exact hit point, ...); they add like everything else.
  std::map<std::string, std::uint64_t> counters;
  std::vector<WorstCase> worst;  // at most worst_limit, worst first
  // The cases the kernel crashed or hung on (a plugin's kernel, run in worker processes:
  // verify/isolation.hpp): how many (JSON "crashed"), and the first crash_examples of them
  // by case index, {"index", "failure", "replay"} (JSON "crashes"), both written only when
  // there is one. Those cases are in no other count. The lowest indices are kept, so the
  // examples do not depend on how the work was split, and a library that fails on most
  // cases does not fill the file (or the memory) with them.
  std::uint64_t crashed = 0;
  std::map<std::uint64_t, nlohmann::json> crashes;
  static constexpr std::size_t crash_examples = 5;

  static constexpr std::size_t worst_kept = 5;
  // Policy sweeps keep one worst case per swept point: the file stays readable.
  std::size_t worst_limit = worst_kept;

  // `stratum` 0 means the case belongs to no stratum.
  void add(Outcome o, int margin_bucket, std::uint64_t ulp_error, int stratum = 0,
           std::uint64_t param_error = no_param_error);
  // Offers a case to the worst list; `record` is built only if the case is kept.
  void offer(int rank, std::int64_t subkey, std::uint64_t index,
             const std::function<nlohmann::json()>& record);
  // Counts a case the kernel crashed or hung on, keeping its record among the examples.
  void crash(std::uint64_t index, nlohmann::json record);
  void merge(const Tally& other);
  // A claim counted case by case (kernels::Claim::counter): `checked` cases, `exceeded` of
  // them breaking it, into counters <counter>.checked and <counter>.exceeded (written only
  // when nonzero), which the campaign's claim evaluation reads.
  void count_claim(std::string_view counter, std::uint64_t checked, std::uint64_t exceeded) {
    if (!checked) return;
    const std::string key(counter);
    counters[key + ".checked"] += checked;
    if (exceeded) counters[key + ".exceeded"] += exceeded;
  }

  // JSON of results schema 3 (reports/results.schema.json): counts of zero are left out,
  // and counts over consecutive integer keys (margin buckets, ULP bins, strata) are written
  // as runs (count_runs_json). from_json reads what to_json writes; a malformed tally is
  // std::invalid_argument (or nlohmann::json::exception) naming the field.
  nlohmann::json to_json() const;
  static Tally from_json(const nlohmann::json& j);
};

// The bucket of cases that have no margin to measure (a secondary ray with no nearby
// surface): key "none".
inline constexpr int no_margin_bucket = 0x7fffffff;

// JSON keys of margin buckets: the integer, "zero" for an exact boundary, "none".
std::string bucket_key(int bucket);
// The bucket a key names ("none", "zero" or a whole number); std::invalid_argument,
// naming the key, for anything else.
int bucket_from_key(const std::string& key);
// A whole number written as a JSON object's key (a bucket, a stratum), all of `key`
// read and in int's range; std::invalid_argument naming `what` and the key otherwise.
int int_from_key(const std::string& key, const std::string& what);
// ULP histogram bins: exact below 8, then 8 log-linear bins per octave.
int ulp_bin(std::uint64_t ulps);
std::uint64_t ulp_bin_low(int bin);
std::uint64_t ulp_bin_high(int bin);
std::string ulp_bin_label(int bin);  // "5", or "96-103"

// Counts by consecutive integer keys as runs, zeros left out: [[k, n_k, n_k+1, ...], ...],
// each run its first key and the counts of it and the keys after it, runs in increasing
// order. The margin buckets "zero" and "none" (not integers one from another) are
// runs of one count that start with their name: ["zero", n].
nlohmann::json count_runs_json(const std::map<int, std::uint64_t>& counts);
// Its inverse; std::invalid_argument naming `what` for a malformed run, a key out of range,
// a zero count or keys that are not increasing.
std::map<int, std::uint64_t> count_runs_from(const nlohmann::json& runs, const std::string& what);

}  // namespace rayrobust::verify
