#include "rayrobust/verify/tally.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>

#include "oracle/verdict.hpp"

namespace rayrobust::verify {

std::string bucket_key(int bucket) {
  return bucket == oracle::zero_margin_bucket ? "zero" : std::to_string(bucket);
}

int bucket_from_key(const std::string& key) {
  return key == "zero" ? oracle::zero_margin_bucket : std::stoi(key);
}

std::string ulp_bin_label(int bin) {
  if (bin <= 1) return std::to_string(bin);
  if (bin >= 64) return "2^63+";
  const std::uint64_t lo = std::uint64_t(1) << (bin - 1);
  return std::to_string(lo) + "-" + std::to_string(2 * lo - 1);
}

void Tally::add(Outcome o, int margin_bucket, std::uint64_t ulp_error) {
  const auto k = static_cast<std::size_t>(o);
  ++cases;
  ++outcomes[k];
  ++by_bucket[margin_bucket][k];
  if (o == Outcome::correct_hit) {
    ++ulp_histogram[static_cast<int>(std::bit_width(ulp_error))];
    ulp_max = std::max(ulp_max, ulp_error);
  }
}

void Tally::offer(int rank, std::int64_t subkey, std::uint64_t index,
                  const std::function<nlohmann::json()>& record) {
  WorstCase c{rank, subkey, index, {}};
  if (worst.size() >= worst_kept && !c.worse_than(worst.back())) return;
  c.record = record();
  worst.insert(std::upper_bound(worst.begin(), worst.end(), c,
                                [](const WorstCase& a, const WorstCase& b) { return a.worse_than(b); }),
               std::move(c));
  if (worst.size() > worst_kept) worst.pop_back();
}

void Tally::merge(const Tally& o) {
  if (kernel != o.kernel || scalar != o.scalar || cls != o.cls)
    throw std::logic_error("merging tallies of different kernels, scalars or classes");
  cases += o.cases;
  for (std::size_t i = 0; i < outcome_count; ++i) outcomes[i] += o.outcomes[i];
  for (const auto& [b, counts] : o.by_bucket)
    for (std::size_t i = 0; i < outcome_count; ++i) by_bucket[b][i] += counts[i];
  for (const auto& [bin, n] : o.ulp_histogram) ulp_histogram[bin] += n;
  ulp_max = std::max(ulp_max, o.ulp_max);
  for (const auto& c : o.worst) offer(c.rank, c.subkey, c.index, [&] { return c.record; });
}

namespace {
nlohmann::json counts_json(const OutcomeCounts& c) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < outcome_count; ++i) j[std::string(outcome_names[i])] = c[i];
  return j;
}
OutcomeCounts counts_from(const nlohmann::json& j) {
  OutcomeCounts c{};
  for (std::size_t i = 0; i < outcome_count; ++i)
    c[i] = j.at(std::string(outcome_names[i])).get<std::uint64_t>();
  return c;
}
}  // namespace

nlohmann::json Tally::to_json() const {
  nlohmann::json j;
  j["kernel"] = kernel;
  j["scalar"] = scalar;
  j["class"] = cls;
  j["cases"] = cases;
  j["outcomes"] = counts_json(outcomes);
  nlohmann::json buckets = nlohmann::json::array();
  for (const auto& [b, counts] : by_bucket)
    buckets.push_back({{"bucket", bucket_key(b)}, {"outcomes", counts_json(counts)}});
  j["margin_buckets"] = buckets;
  nlohmann::json hist = nlohmann::json::array();
  for (const auto& [bin, n] : ulp_histogram)
    hist.push_back({{"bin", bin}, {"ulps", ulp_bin_label(bin)}, {"count", n}});
  j["ulp_histogram"] = hist;
  j["ulp_max"] = ulp_max;
  nlohmann::json w = nlohmann::json::array();
  for (const auto& c : worst)
    w.push_back({{"rank", c.rank}, {"subkey", c.subkey}, {"index", c.index}, {"case", c.record}});
  j["worst"] = w;
  return j;
}

Tally Tally::from_json(const nlohmann::json& j) {
  Tally t;
  t.kernel = j.at("kernel").get<std::string>();
  t.scalar = j.at("scalar").get<std::string>();
  t.cls = j.at("class").get<std::string>();
  t.cases = j.at("cases").get<std::uint64_t>();
  t.outcomes = counts_from(j.at("outcomes"));
  for (const auto& b : j.at("margin_buckets"))
    t.by_bucket[bucket_from_key(b.at("bucket").get<std::string>())] = counts_from(b.at("outcomes"));
  for (const auto& h : j.at("ulp_histogram"))
    t.ulp_histogram[h.at("bin").get<int>()] = h.at("count").get<std::uint64_t>();
  t.ulp_max = j.at("ulp_max").get<std::uint64_t>();
  for (const auto& w : j.at("worst"))
    t.worst.push_back({w.at("rank").get<int>(), w.at("subkey").get<std::int64_t>(),
                       w.at("index").get<std::uint64_t>(), w.at("case")});
  return t;
}

}  // namespace rayrobust::verify
