// What a campaign counts of its exact oracle (oracle/filter.hpp: the double intervals, the
// ring, the rationals), per family, scalar and class: which stage settled each case's
// decision, which rounded its t, and the CPU time of the oracle calls by the stage that
// settled all that was asked for.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "oracle/verdict.hpp"

namespace rayrobust::verify {

// The stages as results.json names them: the filter's three, in the order they are tried
// (oracle::Stage), then "none": no exact answer (a non-finite input) or, for a rounding, no
// t to round (a miss, a boundary without a point).
inline constexpr std::array<std::string_view, 4> stage_names = {"interval", "ring", "rational",
                                                                "none"};
inline constexpr std::size_t stage_count = stage_names.size();
using StageCounts = std::array<std::uint64_t, stage_count>;

// The stage that settled each part of one case's exact answer (nullopt: "none"). A truth of
// several verdicts (a mesh: one per triangle) takes the latest stage over them: its answer
// is settled when the last of its verdicts is.
struct CaseStages {
  // The decision and the margin bucket (the verdicts' decided_by).
  std::optional<oracle::Stage> decided;
  // The correctly rounded t in the case's scalar (rounded_by of the verdicts that have one);
  // none when no verdict has a t.
  std::optional<oracle::Stage> rounded;
  // Everything the campaign asked for, t or not (every verdict's rounded_by): the stage
  // whose time the case's oracle call counts in.
  std::optional<oracle::Stage> settled;
  // The oracle's limit, where a verdict stopped at one (oracle::Limit; budget over width).
  oracle::Limit limit = oracle::Limit::none;

  // Folds in one verdict; `has_t`: it holds a t in the case's scalar (not NaN).
  void add(const oracle::VerdictCore& v, bool has_t);
};

// The index of a stage in stage_names (none last).
std::size_t stage_index(std::optional<oracle::Stage> s);

struct OracleStats {
  std::string family, scalar, cls;
  std::uint64_t cases = 0;
  // Cases per stage (stage_names) that settled their decision, and their t's rounding; each
  // adds up to `cases`. `staged` false: the oracle names no stage (the secondary class
  // times its spawning and exact contact checks as the oracle's), and these stay zero.
  bool staged = true;
  StageCounts decided{}, rounded{};
  // Cases whose answer the oracle left at a limit (oracle::Limit): its width, its budget.
  std::array<std::uint64_t, 2> limits{};
  // Timings, kept out of the results proper: the CPU time of the oracle calls, in all and
  // per stage that settled the case (settled: how many cases that is).
  double seconds = 0;
  StageCounts settled{};
  std::array<double, stage_count> settled_seconds{};
  // The calls' own times (steady clock, ns), in the log-linear bins of the ULP histograms
  // (tally.hpp: ulp_bin, within 12.5%), for the per-case median and p99 of timings_json.
  std::map<int, std::uint64_t> call_ns;

  // Counts one case.
  void count(const CaseStages& s);
  // Adds the CPU time of a run of oracle calls, `cpu_seconds`, shared among the stages in
  // proportion to `wall_seconds` (each stage's sum of the calls' steady-clock times, which
  // one clock reading per call gives; the thread's CPU clock costs 0.5 us a reading).
  void add_time(double cpu_seconds, const std::array<double, stage_count>& wall_seconds);
  // Counts one call's steady-clock time.
  void add_call(double wall_seconds);
  void merge(const OracleStats& o);

  // results.json "oracle": {"family", "scalar", "class", "cases", "decided", "rounded"}, the
  // last two {"<stage>": count} with zeros left out, and absent where not staged; and
  // "limits": {"width", "budget"} where a case reached one (zeros left out).
  nlohmann::json results_json() const;
  // Its inverse (the timings left zero); std::invalid_argument naming the field for a count
  // that is not a whole number, zero or of no stage, or stages that do not add up to cases,
  // or limits of another name or more than the cases.
  static OracleStats from_results_json(const nlohmann::json& j);
  // results.json "timings.oracle": {"family", "scalar", "class", "ns_per_case", where calls
  // were counted "ns_p50" and "ns_p99" (a call's steady-clock time, the upper end of its bin),
  // and where staged "by_stage": {"<stage>": {"cases", "ns_per_case"}} over the settling
  // stages}.
  nlohmann::json timings_json() const;
  // A checkpoint's (and a worker process's) copy: every field; from_checkpoint reads it.
  nlohmann::json checkpoint_json() const;
  static OracleStats from_checkpoint(const nlohmann::json& j);
};

// The CPU time the calling thread has used, in seconds.
double thread_cpu_seconds();

}  // namespace rayrobust::verify
