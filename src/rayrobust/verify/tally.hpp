// Tallies: counts of outcomes per margin bucket, a histogram of t error in ULPs and
// the worst cases kept whole. Tallies add: merging in any grouping gives the same
// result, so threads, shards and machines can split a campaign freely.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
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
  std::uint64_t cases = 0;
  OutcomeCounts outcomes{};
  std::map<int, OutcomeCounts> by_bucket;          // margin bucket -> counts
  std::map<int, std::uint64_t> ulp_histogram;      // ulp_bin(ulp error) -> count
  std::uint64_t ulp_max = 0;
  // Per stratum (e.g. far_origin's distance decade, 10^k): outcome counts and the
  // t error histogram, so growth with distance can be read off one tally.
  struct Stratum {
    OutcomeCounts outcomes{};
    std::map<int, std::uint64_t> ulp_histogram;
    std::uint64_t ulp_max = 0;
  };
  std::map<int, Stratum> strata;
  std::vector<WorstCase> worst;                    // at most worst_kept, worst first

  static constexpr std::size_t worst_kept = 5;

  // `stratum` 0 means the case belongs to no stratum.
  void add(Outcome o, int margin_bucket, std::uint64_t ulp_error, int stratum = 0);
  // Offers a case to the worst list; `record` is built only if the case is kept.
  void offer(int rank, std::int64_t subkey, std::uint64_t index,
             const std::function<nlohmann::json()>& record);
  void merge(const Tally& other);

  nlohmann::json to_json() const;
  static Tally from_json(const nlohmann::json& j);
};

// JSON keys of margin buckets: the integer, or "zero" for an exact boundary.
std::string bucket_key(int bucket);
int bucket_from_key(const std::string& key);
// ULP histogram bins: exact below 8, then 8 log-linear bins per octave.
int ulp_bin(std::uint64_t ulps);
std::uint64_t ulp_bin_low(int bin);
std::uint64_t ulp_bin_high(int bin);
std::string ulp_bin_label(int bin);  // "5", or "96-103"

}  // namespace rayrobust::verify
