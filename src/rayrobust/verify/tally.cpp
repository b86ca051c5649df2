#include "rayrobust/verify/tally.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "oracle/verdict.hpp"
#include "rayrobust/verify/json_util.hpp"

namespace rayrobust::verify {

std::string bucket_key(int bucket) {
  if (bucket == no_margin_bucket) return "none";
  return bucket == oracle::zero_margin_bucket ? "zero" : std::to_string(bucket);
}

int int_from_key(const std::string& key, const std::string& what) {
  int v = 0;
  const char* end = key.data() + key.size();
  const auto [ptr, ec] = std::from_chars(key.data(), end, v);
  if (key.empty() || ec != std::errc() || ptr != end)
    throw std::invalid_argument(what + " \"" + key + "\" is not a whole number in range");
  return v;
}

int bucket_from_key(const std::string& key) {
  if (key == "none") return no_margin_bucket;
  if (key == "zero") return oracle::zero_margin_bucket;
  return int_from_key(key, "margin bucket");
}

// Log-linear bins (as HDR histograms do): errors below 8 ULPs exactly, above that
// 8 bins per octave, so any quantile read from the histogram is within 12.5%.
int ulp_bin(std::uint64_t ulps) {
  if (ulps < 8) return static_cast<int>(ulps);
  const int width = static_cast<int>(std::bit_width(ulps));  // 2^(width-1) <= ulps < 2^width
  return (width << 3) | static_cast<int>((ulps >> (width - 4)) & 7);
}

std::uint64_t ulp_bin_low(int bin) {
  if (bin < 8) return static_cast<std::uint64_t>(bin);
  const int width = bin >> 3;
  return (std::uint64_t(8) | std::uint64_t(bin & 7)) << (width - 4);
}

std::uint64_t ulp_bin_high(int bin) {
  if (bin < 8) return static_cast<std::uint64_t>(bin);
  const int width = bin >> 3;
  const std::uint64_t step = std::uint64_t(1) << (width - 4);
  return ulp_bin_low(bin) + (step - 1);
}

std::string ulp_bin_label(int bin) {
  const auto lo = ulp_bin_low(bin), hi = ulp_bin_high(bin);
  return lo == hi ? std::to_string(lo) : std::to_string(lo) + "-" + std::to_string(hi);
}

void Tally::add(Outcome o, int margin_bucket, std::uint64_t ulp_error, int stratum,
                std::uint64_t param_error) {
  const auto k = static_cast<std::size_t>(o);
  const int bin = ulp_bin(ulp_error);
  ++cases;
  ++outcomes[k];
  ++by_bucket[margin_bucket][k];
  if (o == Outcome::correct_hit) {
    ++ulp_histogram[bin];
    ulp_max = std::max(ulp_max, ulp_error);
    if (param_error != no_param_error) {
      ++param_histogram[ulp_bin(param_error)];
      param_max = std::max(param_max, param_error);
    }
  }
  if (stratum != 0) {
    auto& s = strata[stratum];
    ++s.outcomes[k];
    // t errors by stratum for the kernel's own run only (what the report plots by stratum;
    // a policy's sweep keeps its strata's outcomes and its whole histogram, schema 5).
    if (o == Outcome::correct_hit && policy == "none") {
      ++s.ulp_histogram[bin];
      s.ulp_max = std::max(s.ulp_max, ulp_error);
    }
  }
}

void Tally::offer(int rank, std::int64_t subkey, std::uint64_t index,
                  const std::function<nlohmann::json()>& record) {
  WorstCase c{rank, subkey, index, {}};
  if (worst_limit == 0 || (worst.size() >= worst_limit && !c.worse_than(worst.back()))) return;
  c.record = record();
  worst.insert(
      std::upper_bound(worst.begin(), worst.end(), c,
                       [](const WorstCase& a, const WorstCase& b) { return a.worse_than(b); }),
      std::move(c));
  if (worst.size() > worst_limit) worst.pop_back();
}

void Tally::crash(std::uint64_t index, nlohmann::json record) {
  ++crashed;
  if (crashes.size() < crash_examples || index < crashes.rbegin()->first) {
    crashes[index] = std::move(record);
    if (crashes.size() > crash_examples) crashes.erase(std::prev(crashes.end()));
  }
}

void Tally::merge(const Tally& o) {
  if (kernel != o.kernel || scalar != o.scalar || cls != o.cls || policy != o.policy ||
      param != o.param)
    throw std::logic_error("merging tallies of different kernels, scalars, classes or policies");
  cases += o.cases;
  for (std::size_t i = 0; i < outcome_count; ++i) outcomes[i] += o.outcomes[i];
  for (const auto& [b, counts] : o.by_bucket)
    for (std::size_t i = 0; i < outcome_count; ++i) by_bucket[b][i] += counts[i];
  for (const auto& [bin, n] : o.ulp_histogram) ulp_histogram[bin] += n;
  ulp_max = std::max(ulp_max, o.ulp_max);
  for (const auto& [bin, n] : o.param_histogram) param_histogram[bin] += n;
  param_max = std::max(param_max, o.param_max);
  for (const auto& [key, st] : o.strata) {
    auto& mine = strata[key];
    for (std::size_t i = 0; i < outcome_count; ++i) mine.outcomes[i] += st.outcomes[i];
    for (const auto& [bin, n] : st.ulp_histogram) mine.ulp_histogram[bin] += n;
    mine.ulp_max = std::max(mine.ulp_max, st.ulp_max);
  }
  for (const auto& [name, n] : o.counters) counters[name] += n;
  // The examples are the lowest indices of both; the count is the sum (the two hold
  // different cases).
  for (const auto& [index, c] : o.crashes) {
    crashes[index] = c;
    if (crashes.size() > crash_examples) crashes.erase(std::prev(crashes.end()));
  }
  crashed += o.crashed;
  for (const auto& c : o.worst) offer(c.rank, c.subkey, c.index, [&] { return c.record; });
}

nlohmann::json count_runs_json(const std::map<int, std::uint64_t>& counts) {
  nlohmann::json runs = nlohmann::json::array();
  bool open = false;  // the last run may go on with the next key
  int next = 0;
  for (const auto& [key, n] : counts) {
    if (n == 0) {
      open = false;
      continue;
    }
    if (key == oracle::zero_margin_bucket || key == no_margin_bucket) {
      runs.push_back({bucket_key(key), n});
      open = false;
      continue;
    }
    if (open && key == next)
      runs.back().push_back(n);
    else
      runs.push_back({key, n});
    open = true;
    next = key + 1;  // no overflow: the largest key, no_margin_bucket, has a run of its own
  }
  return runs;
}

std::map<int, std::uint64_t> count_runs_from(const nlohmann::json& runs, const std::string& what) {
  if (!runs.is_array()) throw std::invalid_argument("\"" + what + "\" is not an array of runs");
  std::map<int, std::uint64_t> counts;
  std::int64_t least = std::numeric_limits<std::int64_t>::min();  // the next key allowed
  for (const auto& run : runs) {
    if (!run.is_array() || run.size() < 2)
      throw std::invalid_argument("\"" + what +
                                  "\": a run is not [first key, count, ...]: " + run.dump());
    const bool named = run[0].is_string();
    if (named && run[0] != "zero" && run[0] != "none")
      throw std::invalid_argument("\"" + what + "\": a run starts with " + run[0].dump() +
                                  ", not with a key (a whole number, \"zero\" or \"none\")");
    const std::int64_t first =
        named ? bucket_from_key(run[0].get<std::string>()) : whole<int>(run[0], what + " key");
    if (named && run.size() != 2)
      throw std::invalid_argument("\"" + what + "\": the run of \"" + run[0].get<std::string>() +
                                  "\" holds more than one count");
    if (first < least)
      throw std::invalid_argument("\"" + what + "\": runs out of order or overlapping at key " +
                                  run[0].dump());
    for (std::size_t i = 1; i < run.size(); ++i) {
      const std::int64_t key = first + std::int64_t(i) - 1;
      if (key > std::numeric_limits<int>::max())
        throw std::invalid_argument("\"" + what + "\": a run past the largest key");
      const auto n = whole<std::uint64_t>(run[i], what + " count");
      if (n == 0)
        throw std::invalid_argument("\"" + what + "\": a count of 0 (zeros are left out)");
      counts[static_cast<int>(key)] = n;
      least = key + 1;
    }
  }
  return counts;
}

namespace {
nlohmann::json counts_json(const OutcomeCounts& c) { return named_counts_json(c, outcome_names); }
OutcomeCounts counts_from(const nlohmann::json& j, const std::string& what) {
  return named_counts_from<outcome_count>(j, outcome_names, what, "outcome");
}
// One count per key of `counts` and outcome: per outcome (zero everywhere: left out), the
// runs of its counts over the keys.
nlohmann::json outcome_runs_json(const std::map<int, OutcomeCounts>& counts) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t o = 0; o < outcome_count; ++o) {
    std::map<int, std::uint64_t> column;
    for (const auto& [key, c] : counts)
      if (c[o]) column[key] = c[o];
    if (!column.empty()) j[std::string(outcome_names[o])] = count_runs_json(column);
  }
  return j;
}
std::map<int, OutcomeCounts> outcome_runs_from(const nlohmann::json& j, const std::string& what) {
  if (!j.is_object()) throw std::invalid_argument("\"" + what + "\" is not an object");
  std::map<int, OutcomeCounts> out;
  for (const auto& [name, runs] : j.items()) {
    const auto* it = std::find(std::begin(outcome_names), std::end(outcome_names), name);
    if (it == std::end(outcome_names))
      throw std::invalid_argument("\"" + what + "\": no outcome \"" + name + "\"");
    const auto o = static_cast<std::size_t>(it - std::begin(outcome_names));
    for (const auto& [key, n] : count_runs_from(runs, what + "." + name)) out[key][o] = n;
  }
  return out;
}
// A ULP histogram's runs, every bin one that ulp_bin gives.
std::map<int, std::uint64_t> histogram_from(const nlohmann::json& j, const std::string& what) {
  auto h = count_runs_from(j, what);
  if (!h.empty() && (h.begin()->first < 0 || h.rbegin()->first > ulp_bin(~std::uint64_t(0))))
    throw std::invalid_argument("\"" + what + "\": a bin out of range");
  return h;
}
}  // namespace

nlohmann::json Tally::to_json() const {
  nlohmann::json j;
  j["kernel"] = kernel;
  j["scalar"] = scalar;
  j["class"] = cls;
  j["policy"] = policy;
  j["param"] = param;
  j["cases"] = cases;
  j["outcomes"] = counts_json(outcomes);
  j["margin_buckets"] = outcome_runs_json(by_bucket);
  j["ulp_histogram"] = count_runs_json(ulp_histogram);
  j["ulp_max"] = ulp_max;
  if (!param_histogram.empty()) {
    j["param_ulp_histogram"] = count_runs_json(param_histogram);
    j["param_ulp_max"] = param_max;
  }
  // Strata as columns: per outcome its runs over the strata; the t error of the strata
  // with correct hits by stratum key (kept for policy "none" only, by add).
  if (!strata.empty()) {
    std::map<int, OutcomeCounts> counts;
    nlohmann::json hist = nlohmann::json::object(), most = nlohmann::json::object();
    for (const auto& [key, s] : strata) {
      counts[key] = s.outcomes;
      if (s.ulp_histogram.empty()) continue;
      hist[std::to_string(key)] = count_runs_json(s.ulp_histogram);
      most[std::to_string(key)] = s.ulp_max;
    }
    j["strata"] = {
        {"outcomes", outcome_runs_json(counts)}, {"ulp_histogram", hist}, {"ulp_max", most}};
  }
  nlohmann::json w = nlohmann::json::array();
  for (const auto& c : worst)
    w.push_back({{"rank", c.rank}, {"subkey", c.subkey}, {"index", c.index}, {"case", c.record}});
  if (!counters.empty()) j["counters"] = counters;
  if (crashed) {
    j["crashed"] = crashed;
    nlohmann::json c = nlohmann::json::array();
    for (const auto& [index, record] : crashes) c.push_back(record);
    j["crashes"] = c;
  }
  j["worst_limit"] = worst_limit;
  j["worst"] = w;
  return j;
}

Tally Tally::from_json(const nlohmann::json& j) {
  Tally t;
  t.kernel = j.at("kernel").get<std::string>();
  t.scalar = j.at("scalar").get<std::string>();
  t.cls = j.at("class").get<std::string>();
  t.policy = j.at("policy").get<std::string>();
  t.param = j.at("param").get<double>();
  t.cases = whole_at<std::uint64_t>(j, "cases");
  t.outcomes = counts_from(j.at("outcomes"), "outcomes");
  t.by_bucket = outcome_runs_from(j.at("margin_buckets"), "margin_buckets");
  t.ulp_histogram = histogram_from(j.at("ulp_histogram"), "ulp_histogram");
  t.ulp_max = whole_at<std::uint64_t>(j, "ulp_max");
  if (j.contains("param_ulp_histogram")) {
    t.param_histogram = histogram_from(j.at("param_ulp_histogram"), "param_ulp_histogram");
    t.param_max = whole_at<std::uint64_t>(j, "param_ulp_max");
  }
  if (j.contains("strata")) {
    const auto& s = j.at("strata");
    for (const auto& [key, counts] : outcome_runs_from(s.at("outcomes"), "strata.outcomes"))
      t.strata[key].outcomes = counts;
    for (const auto& [key, runs] : s.at("ulp_histogram").items()) {
      const auto it = t.strata.find(int_from_key(key, "stratum"));
      if (it == t.strata.end())
        throw std::invalid_argument("\"strata.ulp_histogram\": stratum \"" + key +
                                    "\" has no outcomes");
      it->second.ulp_histogram = histogram_from(runs, "strata.ulp_histogram");
      it->second.ulp_max = whole<std::uint64_t>(s.at("ulp_max").at(key), "strata.ulp_max");
    }
  }
  if (j.contains("counters"))
    for (const auto& [name, n] : j.at("counters").items())
      t.counters[name] = whole<std::uint64_t>(n, name);
  t.worst_limit = whole_at<std::size_t>(j, "worst_limit");
  if (j.contains("crashed")) {
    t.crashed = whole_at<std::uint64_t>(j, "crashed");
    for (const auto& c : j.at("crashes")) t.crashes[whole_at<std::uint64_t>(c, "index")] = c;
    if (t.crashes.size() > std::min<std::uint64_t>(t.crashed, crash_examples))
      throw std::invalid_argument("\"crashes\" holds more cases than \"crashed\" counts (or than " +
                                  std::to_string(crash_examples) + ")");
  }
  for (const auto& w : j.at("worst"))
    t.worst.push_back({whole_at<int>(w, "rank"), whole_at<std::int64_t>(w, "subkey"),
                       whole_at<std::uint64_t>(w, "index"), w.at("case")});
  return t;
}

}  // namespace rayrobust::verify
