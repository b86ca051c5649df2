#include "rayrobust/verify/oracle_stats.hpp"

#include <time.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "rayrobust/verify/json_util.hpp"
#include "rayrobust/verify/tally.hpp"

namespace rayrobust::verify {

namespace {

void take_latest(std::optional<oracle::Stage>& at, oracle::Stage s) {
  if (!at || *at < s) at = s;
}

nlohmann::json counts_json(const StageCounts& c) { return named_counts_json(c, stage_names); }
StageCounts counts_from(const nlohmann::json& j, const std::string& what) {
  return named_counts_from<stage_count>(j, stage_names, what, "stage");
}

// The oracle's limits as results.json names them (oracle::Limit, none left out).
constexpr std::array<std::string_view, 2> limit_names = {"width", "budget"};
nlohmann::json limits_json(const std::array<std::uint64_t, 2>& c) {
  return named_counts_json(c, limit_names);
}
// No more cases at a limit than cases (a case reaches at most one).
std::array<std::uint64_t, 2> limits_from(const nlohmann::json& j, std::uint64_t cases) {
  const auto c = named_counts_from<2>(j, limit_names, "limits", "limit");
  for (const auto& [name, n] : j.items())
    if (n == 0)
      throw std::invalid_argument("\"limits." + name + "\": a count of 0 (zeros are left out)");
  if (c[0] > cases || c[1] > cases - c[0])
    throw std::invalid_argument("the \"limits\" counts add up to more than \"cases\" (" +
                                std::to_string(cases) + ")");
  return c;
}

// The counts of results.json: no zeros, adding up to `cases` (checked without wrapping).
StageCounts results_counts_from(const nlohmann::json& j, const char* key, std::uint64_t cases) {
  const std::string what(key);
  if (!j.contains(key)) throw std::invalid_argument("\"" + what + "\" is missing");
  const StageCounts c = counts_from(j.at(key), what);
  for (const auto& [name, n] : j.at(key).items())
    if (n == 0)
      throw std::invalid_argument("\"" + what + "." + name +
                                  "\": a count of 0 (zeros are left out)");
  std::uint64_t sum = 0;
  for (const auto n : c) {
    if (n > cases - sum)
      throw std::invalid_argument("the \"" + what + "\" counts add up to more than \"cases\" (" +
                                  std::to_string(cases) + ")");
    sum += n;
  }
  if (sum != cases)
    throw std::invalid_argument("the \"" + what + "\" counts add up to " + std::to_string(sum) +
                                ", not to \"cases\" (" + std::to_string(cases) + ")");
  return c;
}

}  // namespace

void CaseStages::add(const oracle::VerdictCore& v, bool has_t) {
  take_latest(decided, v.decided_by);
  take_latest(settled, v.rounded_by);
  if (has_t) take_latest(rounded, v.rounded_by);
  limit = std::max(limit, v.limit);
}

std::size_t stage_index(std::optional<oracle::Stage> s) {
  return s ? static_cast<std::size_t>(*s) : stage_count - 1;
}

void OracleStats::count(const CaseStages& s) {
  ++cases;
  ++decided[stage_index(s.decided)];
  ++rounded[stage_index(s.rounded)];
  ++settled[stage_index(s.settled)];
  if (s.limit != oracle::Limit::none) ++limits[static_cast<std::size_t>(s.limit) - 1];
}

void OracleStats::add_time(double cpu_seconds, const std::array<double, stage_count>& wall) {
  seconds += cpu_seconds;
  const double total = std::accumulate(wall.begin(), wall.end(), 0.0);
  if (!(total > 0)) return;
  for (std::size_t s = 0; s < stage_count; ++s) settled_seconds[s] += cpu_seconds * wall[s] / total;
}

void OracleStats::add_call(double wall_seconds) {
  const double ns = std::max(0.0, wall_seconds * 1e9);
  ++call_ns[ulp_bin(ns < 1.8e19 ? static_cast<std::uint64_t>(ns) : ~std::uint64_t(0))];
}

void OracleStats::merge(const OracleStats& o) {
  if (family != o.family || scalar != o.scalar || cls != o.cls || staged != o.staged)
    throw std::logic_error("merging the oracle statistics of " + family + " " + scalar + " " + cls +
                           " with those of " + o.family + " " + o.scalar + " " + o.cls);
  cases += o.cases;
  seconds += o.seconds;
  for (std::size_t s = 0; s < stage_count; ++s) {
    decided[s] += o.decided[s];
    rounded[s] += o.rounded[s];
    settled[s] += o.settled[s];
    settled_seconds[s] += o.settled_seconds[s];
  }
  for (std::size_t l = 0; l < limits.size(); ++l) limits[l] += o.limits[l];
  for (const auto& [bin, n] : o.call_ns) call_ns[bin] += n;
}

nlohmann::json OracleStats::results_json() const {
  nlohmann::json j = {{"family", family}, {"scalar", scalar}, {"class", cls}, {"cases", cases}};
  if (staged) {
    j["decided"] = counts_json(decided);
    j["rounded"] = counts_json(rounded);
  }
  if (limits[0] || limits[1]) j["limits"] = limits_json(limits);
  return j;
}

OracleStats OracleStats::from_results_json(const nlohmann::json& j) {
  if (!j.is_object()) throw std::invalid_argument("not an object");
  OracleStats o;
  o.family = j.at("family").get<std::string>();
  o.scalar = j.at("scalar").get<std::string>();
  o.cls = j.at("class").get<std::string>();
  o.cases = whole_at<std::uint64_t>(j, "cases");
  o.staged = j.contains("decided") || j.contains("rounded");
  if (o.staged) {
    o.decided = results_counts_from(j, "decided", o.cases);
    o.rounded = results_counts_from(j, "rounded", o.cases);
  }
  if (j.contains("limits")) o.limits = limits_from(j["limits"], o.cases);
  return o;
}

nlohmann::json OracleStats::timings_json() const {
  nlohmann::json j = {{"family", family},
                      {"scalar", scalar},
                      {"class", cls},
                      {"ns_per_case", cases ? 1e9 * seconds / double(cases) : 0.0}};
  std::uint64_t calls = 0;
  for (const auto& [bin, n] : call_ns) calls += n;
  // The least bin whose running count reaches q of the calls, as its upper end.
  const auto quantile = [&](double q) {
    std::uint64_t seen = 0;
    for (const auto& [bin, n] : call_ns)
      if ((seen += n) >= q * double(calls)) return ulp_bin_high(bin);
    return ulp_bin_high(call_ns.rbegin()->first);
  };
  if (calls) {
    j["ns_p50"] = quantile(0.5);
    j["ns_p99"] = quantile(0.99);
  }
  if (staged) {
    nlohmann::json by = nlohmann::json::object();
    for (std::size_t s = 0; s < stage_count; ++s)
      if (settled[s])
        by[std::string(stage_names[s])] = {
            {"cases", settled[s]}, {"ns_per_case", 1e9 * settled_seconds[s] / double(settled[s])}};
    j["by_stage"] = by;
  }
  return j;
}

nlohmann::json OracleStats::checkpoint_json() const {
  return {{"family", family},
          {"scalar", scalar},
          {"class", cls},
          {"cases", cases},
          {"staged", staged},
          {"decided", counts_json(decided)},
          {"rounded", counts_json(rounded)},
          {"settled", counts_json(settled)},
          {"limits", limits_json(limits)},
          {"call_ns", count_runs_json(call_ns)},
          {"seconds", seconds},
          {"settled_seconds", settled_seconds}};
}

OracleStats OracleStats::from_checkpoint(const nlohmann::json& j) {
  OracleStats o;
  o.family = j.at("family").get<std::string>();
  o.scalar = j.at("scalar").get<std::string>();
  o.cls = j.at("class").get<std::string>();
  o.cases = whole_at<std::uint64_t>(j, "cases");
  o.staged = j.at("staged").get<bool>();
  o.decided = counts_from(j.at("decided"), "decided");
  o.rounded = counts_from(j.at("rounded"), "rounded");
  o.settled = counts_from(j.at("settled"), "settled");
  if (j.contains("limits")) o.limits = limits_from(j["limits"], o.cases);
  if (j.contains("call_ns")) o.call_ns = count_runs_from(j["call_ns"], "call_ns");
  o.seconds = j.at("seconds").get<double>();
  o.settled_seconds = j.at("settled_seconds").get<std::array<double, stage_count>>();
  return o;
}

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

}  // namespace rayrobust::verify
