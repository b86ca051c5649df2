// The oracle's statistics: a case's stages (the latest over its verdicts), the counts per
// stage, the CPU time shared out by stage, merging, and their JSON.
#include "rayrobust/verify/oracle_stats.hpp"

#include <gtest/gtest.h>

#include <numeric>

namespace rv = rayrobust::verify;
using rayrobust::oracle::Stage;
using rayrobust::oracle::VerdictCore;

namespace {

VerdictCore verdict(Stage decided, Stage rounded) {
  VerdictCore v;
  v.decided_by = decided;
  v.rounded_by = rounded;
  return v;
}

std::uint64_t sum(const rv::StageCounts& c) { return std::accumulate(c.begin(), c.end(), 0ull); }

constexpr std::size_t interval = 0, ring = 1, rational = 2, none = 3;

}  // namespace

TEST(CaseStages, OneVerdict) {
  rv::CaseStages hit;
  hit.add(verdict(Stage::interval, Stage::ring), /*has_t=*/true);
  EXPECT_EQ(hit.decided, Stage::interval);
  EXPECT_EQ(hit.rounded, Stage::ring);
  EXPECT_EQ(hit.settled, Stage::ring);
  rv::CaseStages miss;
  miss.add(verdict(Stage::ring, Stage::ring), /*has_t=*/false);
  EXPECT_EQ(miss.decided, Stage::ring);
  EXPECT_EQ(miss.rounded, std::nullopt);  // no t: "none"
  EXPECT_EQ(miss.settled, Stage::ring);
  EXPECT_EQ(rv::stage_index(miss.rounded), none);
  EXPECT_EQ(rv::stage_index(Stage::interval), interval);
  EXPECT_EQ(rv::stage_index(Stage::rational), rational);
}

// A mesh's truth takes the latest stage over its verdicts, and its t's over the verdicts
// that have one: a miss settled late does not make the hit's rounding late.
TEST(CaseStages, SeveralVerdictsTakeTheLatestStage) {
  rv::CaseStages mesh;
  mesh.add(verdict(Stage::interval, Stage::interval), true);
  mesh.add(verdict(Stage::rational, Stage::rational), false);
  mesh.add(verdict(Stage::ring, Stage::ring), false);
  EXPECT_EQ(mesh.decided, Stage::rational);
  EXPECT_EQ(mesh.rounded, Stage::interval);
  EXPECT_EQ(mesh.settled, Stage::rational);
  // No verdict at all (a non-finite input): none everywhere.
  const rv::CaseStages nothing;
  EXPECT_EQ(rv::stage_index(nothing.decided), none);
  EXPECT_EQ(rv::stage_index(nothing.rounded), none);
}

TEST(OracleStats, CountsAddUpAndMerge) {
  rv::OracleStats a;
  a.family = "triangle";
  a.scalar = "double";
  a.cls = "near_edge";
  auto b = a;
  rv::CaseStages hit, miss, nonfinite;
  hit.add(verdict(Stage::interval, Stage::ring), true);
  miss.add(verdict(Stage::ring, Stage::ring), false);
  for (int i = 0; i < 3; ++i) a.count(hit);
  a.count(miss);
  b.count(nonfinite);
  b.count(hit);
  a.merge(b);
  EXPECT_EQ(a.cases, 6u);
  EXPECT_EQ(a.decided, (rv::StageCounts{4, 1, 0, 1}));
  EXPECT_EQ(a.rounded, (rv::StageCounts{0, 4, 0, 2}));
  EXPECT_EQ(a.settled, (rv::StageCounts{0, 5, 0, 1}));
  EXPECT_EQ(sum(a.decided), a.cases);
  EXPECT_EQ(sum(a.rounded), a.cases);
  auto other = b;
  other.cls = "generic";
  EXPECT_THROW(a.merge(other), std::logic_error);
}

// The CPU time is shared out in proportion to each stage's steady-clock time, and adds up.
TEST(OracleStats, TimeIsSharedByStage) {
  rv::OracleStats o;
  o.add_time(2.0, {0.3, 0.1, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(o.seconds, 2.0);
  EXPECT_DOUBLE_EQ(o.settled_seconds[interval], 1.5);
  EXPECT_DOUBLE_EQ(o.settled_seconds[ring], 0.5);
  EXPECT_DOUBLE_EQ(o.settled_seconds[rational], 0.0);
  o.add_time(1.0, {0, 0, 0, 0});  // no call timed: counted in all only
  EXPECT_DOUBLE_EQ(o.seconds, 3.0);
}

TEST(OracleStats, JsonRoundTripsAndRefusesCountsThatDoNotAddUp) {
  rv::OracleStats o;
  o.family = "sphere";
  o.scalar = "float";
  o.cls = "grazing";
  rv::CaseStages hit, miss;
  hit.add(verdict(Stage::interval, Stage::rational), true);
  miss.add(verdict(Stage::interval, Stage::interval), false);
  o.count(hit);
  o.count(miss);
  o.count(miss);
  o.add_time(1e-6, {1, 2, 3, 0});
  const auto j = o.results_json();
  EXPECT_EQ(j.dump(), R"({"cases":3,"class":"grazing","decided":{"interval":3},"family":"sphere",)"
                      R"("rounded":{"none":2,"rational":1},"scalar":"float"})");
  const auto back = rv::OracleStats::from_results_json(j);
  EXPECT_EQ(back.results_json(), j);
  const auto c = rv::OracleStats::from_checkpoint(o.checkpoint_json());
  EXPECT_EQ(c.checkpoint_json(), o.checkpoint_json());
  EXPECT_EQ(o.timings_json().at("by_stage").at("interval").at("cases"), 2u);
  EXPECT_EQ(o.timings_json().at("by_stage").at("rational").at("cases"), 1u);
  for (const auto& [what, edit] : std::vector<std::pair<const char*, void (*)(nlohmann::json&)>>{
           {"more than cases", [](nlohmann::json& x) { x["decided"]["ring"] = 1; }},
           {"fewer than cases", [](nlohmann::json& x) { x["rounded"]["none"] = 1; }},
           {"a zero", [](nlohmann::json& x) { x["rounded"]["ring"] = 0; }},
           {"no such stage", [](nlohmann::json& x) { x["decided"]["double_double"] = 1; }},
           {"a fraction", [](nlohmann::json& x) { x["decided"]["interval"] = 2.5; }},
           {"decided without rounded", [](nlohmann::json& x) { x.erase("rounded"); }},
           {"wrapping", [](nlohmann::json& x) {
              x["cases"] = 2;
              x["decided"] = {{"interval", ~std::uint64_t(0)}, {"ring", 3}};
            }}}) {
    auto bad = j;
    edit(bad);
    EXPECT_THROW(rv::OracleStats::from_results_json(bad), std::invalid_argument) << what;
  }
  // Not staged (the secondary class): no stage counts, read back as such.
  rv::OracleStats secondary;
  secondary.family = "sphere";
  secondary.scalar = "float";
  secondary.cls = "secondary";
  secondary.staged = false;
  secondary.cases = 4;
  EXPECT_FALSE(secondary.results_json().contains("decided"));
  EXPECT_FALSE(rv::OracleStats::from_results_json(secondary.results_json()).staged);
  EXPECT_FALSE(secondary.timings_json().contains("by_stage"));
}

// The oracle's limits (oracle::Limit): a case counts at most once, budget over width among
// its verdicts; written only where some case reached one, read back, merged, and refused when
// they name no limit, are zero or exceed the cases.
TEST(OracleStats, LimitsAreCountedWrittenAndRefusedWhenWrong) {
  using rayrobust::oracle::Limit;
  const auto at = [](Limit l) {
    VerdictCore v = verdict(Stage::ring, Stage::rational);
    v.limit = l;
    return v;
  };
  rv::CaseStages width, budget, both, decided;
  width.add(at(Limit::width), false);
  budget.add(at(Limit::budget), false);
  both.add(at(Limit::width), false);
  both.add(at(Limit::budget), false);
  both.add(at(Limit::none), true);
  decided.add(at(Limit::none), true);
  EXPECT_EQ(width.limit, Limit::width);
  EXPECT_EQ(both.limit, Limit::budget);
  EXPECT_EQ(decided.limit, Limit::none);

  rv::OracleStats o;
  o.family = "bezier";
  o.scalar = "double";
  o.cls = "grazing";
  EXPECT_FALSE(o.results_json().contains("limits"));
  for (const auto* s : {&width, &width, &budget, &both, &decided}) o.count(*s);
  EXPECT_EQ(o.limits[0], 2u);
  EXPECT_EQ(o.limits[1], 2u);
  const auto j = o.results_json();
  EXPECT_EQ(j.at("limits").dump(), R"({"budget":2,"width":2})");
  EXPECT_EQ(rv::OracleStats::from_results_json(j).results_json(), j);
  EXPECT_EQ(rv::OracleStats::from_checkpoint(o.checkpoint_json()).limits, o.limits);
  rv::OracleStats twice = o;
  twice.merge(o);
  EXPECT_EQ(twice.limits[0], 4u);
  EXPECT_EQ(twice.limits[1], 4u);
  // A family without limits writes none.
  rv::OracleStats plain;
  plain.family = "sphere";
  plain.scalar = "double";
  plain.cls = "generic";
  plain.count(decided);
  EXPECT_FALSE(plain.results_json().contains("limits"));
  for (const auto& [what, edit] : std::vector<std::pair<const char*, void (*)(nlohmann::json&)>>{
           {"no such limit", [](nlohmann::json& x) { x["limits"]["depth"] = 1; }},
           {"a zero", [](nlohmann::json& x) { x["limits"]["width"] = 0; }},
           {"more than cases", [](nlohmann::json& x) { x["limits"]["width"] = 4; }},
           {"a fraction", [](nlohmann::json& x) { x["limits"]["budget"] = 0.5; }},
           {"not an object", [](nlohmann::json& x) { x["limits"] = 3; }}}) {
    auto bad = j;
    edit(bad);
    EXPECT_THROW(rv::OracleStats::from_results_json(bad), std::invalid_argument) << what;
  }
}

// The calls' own times: binned within 12.5% (tally.hpp's log-linear bins), their median and
// p99 in timings_json, merged and carried by checkpoints; none counted, none written.
TEST(OracleStats, CallTimesGiveTheMedianAndP99) {
  rv::OracleStats o;
  o.family = "bezier";
  o.scalar = "double";
  o.cls = "generic";
  EXPECT_FALSE(o.timings_json().contains("ns_p50"));
  for (int i = 0; i < 98; ++i) o.add_call(1000e-9);  // 1 us
  o.add_call(1e-3);                                  // 1 ms
  o.add_call(1e-3);
  const auto t = o.timings_json();
  const double p50 = t.at("ns_p50").get<double>(), p99 = t.at("ns_p99").get<double>();
  EXPECT_GE(p50, 1000);
  EXPECT_LE(p50, 1000 * 1.125);
  EXPECT_GE(p99, 1e6);
  EXPECT_LE(p99, 1e6 * 1.125);
  const auto c = rv::OracleStats::from_checkpoint(o.checkpoint_json());
  EXPECT_EQ(c.call_ns, o.call_ns);
  rv::OracleStats twice = o;
  twice.merge(o);
  std::uint64_t calls = 0;
  for (const auto& [bin, n] : twice.call_ns) calls += n;
  EXPECT_EQ(calls, 200u);
  EXPECT_EQ(twice.timings_json().at("ns_p50"), t.at("ns_p50"));
}
