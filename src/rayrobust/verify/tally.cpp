#include "rayrobust/verify/tally.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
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
    if (o == Outcome::correct_hit) {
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
  for (const auto& [index, c] : o.crashes) crashes[index] = c;
  for (const auto& c : o.worst) offer(c.rank, c.subkey, c.index, [&] { return c.record; });
}

namespace {
nlohmann::json counts_json(const OutcomeCounts& c) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < outcome_count; ++i) j[std::string(outcome_names[i])] = c[i];
  return j;
}
// Files from before an outcome existed simply lack its key: zero.
OutcomeCounts counts_from(const nlohmann::json& j) {
  OutcomeCounts c{};
  for (std::size_t i = 0; i < outcome_count; ++i) {
    const std::string key(outcome_names[i]);
    c[i] = j.contains(key) || i < 7 ? whole<std::uint64_t>(j.at(key), key) : 0;
  }
  return c;
}
nlohmann::json histogram_json(const std::map<int, std::uint64_t>& h) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [bin, n] : h)
    out.push_back({{"bin", bin}, {"ulps", ulp_bin_label(bin)}, {"count", n}});
  return out;
}
std::map<int, std::uint64_t> histogram_from(const nlohmann::json& j) {
  std::map<int, std::uint64_t> h;
  for (const auto& e : j) h[whole_at<int>(e, "bin")] = whole_at<std::uint64_t>(e, "count");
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
  nlohmann::json buckets = nlohmann::json::array();
  for (const auto& [b, counts] : by_bucket)
    buckets.push_back({{"bucket", bucket_key(b)}, {"outcomes", counts_json(counts)}});
  j["margin_buckets"] = buckets;
  j["ulp_histogram"] = histogram_json(ulp_histogram);
  j["ulp_max"] = ulp_max;
  if (!param_histogram.empty()) {
    j["param_ulp_histogram"] = histogram_json(param_histogram);
    j["param_ulp_max"] = param_max;
  }
  nlohmann::json st = nlohmann::json::array();
  for (const auto& [key, s] : strata)
    st.push_back({{"stratum", key},
                  {"outcomes", counts_json(s.outcomes)},
                  {"ulp_histogram", histogram_json(s.ulp_histogram)},
                  {"ulp_max", s.ulp_max}});
  j["strata"] = st;
  nlohmann::json w = nlohmann::json::array();
  for (const auto& c : worst)
    w.push_back({{"rank", c.rank}, {"subkey", c.subkey}, {"index", c.index}, {"case", c.record}});
  if (!counters.empty()) j["counters"] = counters;
  if (!crashes.empty()) {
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
  if (j.contains("policy")) t.policy = j.at("policy").get<std::string>();
  if (j.contains("param")) t.param = j.at("param").get<double>();
  t.cases = whole_at<std::uint64_t>(j, "cases");
  t.outcomes = counts_from(j.at("outcomes"));
  for (const auto& b : j.at("margin_buckets"))
    t.by_bucket[bucket_from_key(b.at("bucket").get<std::string>())] = counts_from(b.at("outcomes"));
  t.ulp_histogram = histogram_from(j.at("ulp_histogram"));
  t.ulp_max = whole_at<std::uint64_t>(j, "ulp_max");
  if (j.contains("param_ulp_histogram")) {
    t.param_histogram = histogram_from(j.at("param_ulp_histogram"));
    t.param_max = whole_at<std::uint64_t>(j, "param_ulp_max");
  }
  if (j.contains("strata"))
    for (const auto& s : j.at("strata"))
      t.strata[whole_at<int>(s, "stratum")] = {counts_from(s.at("outcomes")),
                                               histogram_from(s.at("ulp_histogram")),
                                               whole_at<std::uint64_t>(s, "ulp_max")};
  if (j.contains("counters"))
    for (const auto& [name, n] : j.at("counters").items())
      t.counters[name] = whole<std::uint64_t>(n, name);
  if (j.contains("worst_limit")) t.worst_limit = whole_at<std::size_t>(j, "worst_limit");
  if (j.contains("crashes"))
    for (const auto& c : j.at("crashes")) t.crashes[whole_at<std::uint64_t>(c, "index")] = c;
  for (const auto& w : j.at("worst"))
    t.worst.push_back({whole_at<int>(w, "rank"), whole_at<std::int64_t>(w, "subkey"),
                       whole_at<std::uint64_t>(w, "index"), w.at("case")});
  return t;
}

}  // namespace rayrobust::verify
