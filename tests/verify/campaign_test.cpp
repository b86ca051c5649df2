// Properties of campaigns: determinism under any thread count and any split of the
// index range, detection of known artefacts, and the deliberately wrong variants
// flagged by the default campaign; which kernels a campaign selects.
#include "rayrobust/verify/campaign.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <numeric>
#include <string>

#include "rayrobust/fma/fma_twins.hpp"
#include "rayrobust/verify/families/triangle.hpp"

namespace rv = rayrobust::verify;

namespace {

nlohmann::json without_timings(nlohmann::json j) {
  j.erase("timings");
  return j;
}

// Every kernel of every family; the families whose oracle is slow (bezier, bilinear: their spec's
// default_cases) only `with_slow_families`, and then at most their default cases per class
// (the default campaign's rule): the property tests below run many campaigns, and a slow
// family's determinism has a test of its own.
rv::CampaignConfig small_config(std::uint64_t seed, std::uint64_t cases,
                                bool with_slow_families = false) {
  rv::CampaignConfig cfg;
  cfg.seed = seed;
  cfg.cases_per_class = cases;
  cfg.family_case_limits = true;
  for (const auto& v : rv::all_variants(true))
    if (with_slow_families || rv::find_family(v.family())->default_cases() == 0)
      cfg.kernels.emplace_back(v.name);
  cfg.policies = rv::all_policies(true);
  cfg.policy_cases = cases;
  // The maps do not depend on the cases; ulp_maps_test checks them, once.
  cfg.ulp_maps = false;
  for (const auto* f : rv::families())
    for (auto c : f->classes())
      if (std::find(cfg.classes.begin(), cfg.classes.end(), c) == cfg.classes.end())
        cfg.classes.emplace_back(c);
  return cfg;
}

}  // namespace

RC_GTEST_PROP(Campaign, ResultsDoNotDependOnThreadsOrChunks, ()) {
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const auto cases = *rc::gen::inRange<std::uint64_t>(1, 400);
  auto a = small_config(seed, cases);
  a.threads = 1;
  a.chunk = *rc::gen::inRange<std::uint64_t>(1, 500);
  auto b = a;
  b.threads = *rc::gen::inRange(2u, 5u);
  b.chunk = *rc::gen::inRange<std::uint64_t>(1, 500);
  RC_ASSERT(without_timings(rv::results_json(a, rv::run_campaign(a))) ==
            without_timings(rv::results_json(b, rv::run_campaign(b))));
}

// The slow families (bezier, bilinear) left out above: one campaign of each on 1 thread and on 3,
// chunked differently, gives the same results.
TEST(Campaign, SlowFamiliesResultsDoNotDependOnThreadsOrChunks) {
  auto a = small_config(11, 40, true);
  a.kernels.clear();
  for (const auto& v : rv::all_variants(true))
    if (rv::find_family(v.family())->default_cases() != 0) a.kernels.emplace_back(v.name);
  ASSERT_FALSE(a.kernels.empty());
  a.threads = 1;
  a.chunk = 40;
  auto b = a;
  b.threads = 3;
  b.chunk = 7;
  EXPECT_EQ(without_timings(rv::results_json(a, rv::run_campaign(a))),
            without_timings(rv::results_json(b, rv::run_campaign(b))));
}

// A small campaign over a random index range, whole and split in two at a random index.
struct SplitRuns {
  rv::CampaignResult whole, first, second;
};
SplitRuns split_runs() {
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const auto cases = *rc::gen::inRange<std::uint64_t>(2, 300);
  const auto split = *rc::gen::inRange<std::uint64_t>(1, cases);
  auto whole = small_config(seed, cases);
  auto first = whole, second = whole;
  first.cases_per_class = split;
  second.first_case = split;
  second.cases_per_class = cases - split;
  return {rv::run_campaign(whole), rv::run_campaign(first), rv::run_campaign(second)};
}

RC_GTEST_PROP(Campaign, TalliesMergeOverAnySplitOfTheIndexRange, ()) {
  const auto [w, f, s] = split_runs();
  RC_ASSERT(w.tallies.size() == f.tallies.size());
  for (std::size_t i = 0; i < w.tallies.size(); ++i) {
    auto merged = f.tallies[i];
    merged.merge(s.tallies[i]);
    RC_ASSERT(merged.to_json() == w.tallies[i].to_json());
  }
}

// The oracle's statistics (verify/oracle_stats.hpp): per family, scalar and class, the
// stages that settled the cases' decisions, their t's roundings and all that was asked each
// add up to the cases, and merge over any split of the index range; the secondary class
// names no stage.
RC_GTEST_PROP(Campaign, OracleStagesAddUpAndMergeOverAnySplit, ()) {
  const auto [w, f, s] = split_runs();
  RC_ASSERT(!w.oracle.empty());
  RC_ASSERT(w.oracle.size() == f.oracle.size());
  const auto sum = [](const rv::StageCounts& c) {
    return std::accumulate(c.begin(), c.end(), std::uint64_t(0));
  };
  for (std::size_t i = 0; i < w.oracle.size(); ++i) {
    const auto& o = w.oracle[i];
    RC_ASSERT(o.staged == (o.cls != "secondary"));
    if (o.staged) {
      RC_ASSERT(sum(o.decided) == o.cases);
      RC_ASSERT(sum(o.rounded) == o.cases);
      RC_ASSERT(sum(o.settled) == o.cases);
      // A case without an exact answer has no t either.
      RC_ASSERT(o.rounded[rv::stage_count - 1] >= o.decided[rv::stage_count - 1]);
    } else {
      RC_ASSERT(sum(o.decided) + sum(o.rounded) + sum(o.settled) == 0u);
    }
    auto merged = f.oracle[i];
    merged.merge(s.oracle[i]);
    RC_ASSERT(merged.results_json() == o.results_json());
    RC_ASSERT(merged.settled == o.settled);
  }
}

// On triangles near their edges both the double intervals and the ring settle decisions, in
// both scalars, and the misses have no t to round.
TEST(Campaign, TriangleNearEdgeDecisionsAreSettledOnIntervalsAndOnTheRing) {
  auto cfg = small_config(7, 2000);
  cfg.kernels = {"triangle.moller_trumbore"};
  cfg.classes = {"near_edge"};
  cfg.policies.clear();
  const auto r = rv::run_campaign(cfg);
  ASSERT_EQ(r.oracle.size(), 2u);
  for (const auto& o : r.oracle) {
    SCOPED_TRACE(o.scalar);
    EXPECT_EQ(o.cases, 2000u);
    EXPECT_GT(o.decided[0], 0u);                    // interval
    EXPECT_GT(o.decided[1], 0u);                    // ring
    EXPECT_GT(o.rounded[rv::stage_count - 1], 0u);  // no t
  }
}

// Detection works: the verifier finds Moller-Trumbore's wrong decisions near edges.
RC_GTEST_PROP(Campaign, FindsMollerTrumboreErrorsNearEdges, ()) {
  auto cfg = small_config(*rc::gen::arbitrary<std::uint64_t>(), 3000);
  cfg.kernels = {"triangle.moller_trumbore"};
  cfg.classes = {"near_edge"};
  cfg.scalars = {*rc::gen::element<std::string>("float", "double")};
  const auto r = rv::run_campaign(cfg);
  const auto& o = r.tallies.at(0).outcomes;
  RC_TAG(cfg.scalars[0]);
  RC_ASSERT(o[std::size_t(rv::Outcome::false_hit)] + o[std::size_t(rv::Outcome::false_miss)] > 0u);
}

// The watertight claim on its own generated meshes, case by case.
RC_GTEST_PROP(Campaign, WoopIsWatertightOnSharedEdgesAndVertices, ()) {
  auto cfg = small_config(*rc::gen::arbitrary<std::uint64_t>(), 500);
  cfg.kernels = {"triangle.woop_watertight"};
  cfg.classes = {"shared_edge", "shared_vertex"};
  cfg.first_case = *rc::gen::inRange<std::uint64_t>(0, 1u << 30);
  const auto r = rv::run_campaign(cfg);
  for (const auto& t : r.tallies) RC_ASSERT(t.outcomes[std::size_t(rv::Outcome::leak)] == 0u);
}

// Every deliberately wrong variant breaks the claim it names, in the default
// campaign (default seed, every class, both scalars; fewer cases per class than the
// default run so the suite stays quick), while the variant it imitates keeps it.
TEST(Campaign, DefaultCampaignFlagsEveryDeliberatelyWrongVariant) {
  auto cfg = small_config(rv::default_seed, 20000, true);
  cfg.policy_cases = 2000;
  const auto r = rv::run_campaign(cfg);
  for (const auto& wrong : rv::all_variants(true)) {
    if (!wrong.deliberately_wrong()) continue;
    std::uint64_t broken_wrong = 0, broken_original = 0, tried_original = 0;
    for (const auto& c : r.claims) {
      if (c.claim != wrong.breaks) continue;
      if (c.kernel == wrong.name) broken_wrong += c.broken;
      if (c.kernel == wrong.imitates) {
        broken_original += c.broken;
        tried_original += c.tried;
      }
    }
    EXPECT_GT(broken_wrong, 0u) << wrong.name << " was not flagged by claim " << wrong.breaks;
    EXPECT_GT(tried_original, 0u) << wrong.imitates;
    EXPECT_EQ(broken_original, 0u) << wrong.imitates << " breaks " << wrong.breaks << " too";
  }
  // The deliberately wrong policy (offset along the wrong side of the normal) breaks
  // no_self_hit for every kernel and scalar; offset_error_bound, which it imitates, holds
  // all its claims.
  std::size_t wrong_claims = 0, right_claims = 0;
  for (const auto& c : r.claims) {
    if (c.policy == "wrong.offset_side" && c.claim == "no_self_hit") {
      ++wrong_claims;
      EXPECT_GT(c.broken, 0u) << c.kernel << " " << c.scalar;
    }
    if (c.policy == "offset_error_bound") {
      ++right_claims;
      EXPECT_GT(c.tried, 0u) << c.kernel << " " << c.scalar << " " << c.claim;
      EXPECT_EQ(c.broken, 0u) << c.kernel << " " << c.scalar << " " << c.claim;
    }
  }
  EXPECT_EQ(wrong_claims, 6u);  // three triangle kernels, two scalars
  // Triangle: three kernels, two scalars, three claims; sphere: five kernels, two
  // scalars, one claim (error_box_meets_sphere).
  EXPECT_EQ(right_claims, 18u + 10u);
}

// The default campaign runs the correct variants of the normal build only: neither the
// deliberately wrong variants nor the FMA twins, which are selected only when asked for.
TEST(Campaign, DefaultSelectionHasNoFmaTwin) {
  const auto selected = rv::select_kernels({});
  std::vector<std::string> correct;
  for (const auto& v : rv::all_variants(false)) correct.emplace_back(v.name);
  EXPECT_EQ(selected, correct);
  for (const auto& name : selected) {
    EXPECT_EQ(name.find(rayrobust::fma::name_suffix), std::string::npos) << name;
    EXPECT_EQ(rv::find_variant(name)->build, "") << name;
  }
  EXPECT_EQ(rv::select_kernels({"triangle.*"}),
            (std::vector<std::string>{"triangle.buss", "triangle.moller_trumbore",
                                      "triangle.woop_watertight"}));
  if (!rayrobust::fma::available()) {
    EXPECT_THROW(rv::select_kernels({"*", false, true}), rv::SelectionError);
    EXPECT_THROW(rv::select_kernels({"triangle.*@fma"}), rv::SelectionError);
    GTEST_SKIP() << rayrobust::fma::unavailable_reason();
  }
  EXPECT_EQ(rv::select_kernels({"triangle.woop*", false, true}),
            (std::vector<std::string>{"triangle.woop_watertight", "triangle.woop_watertight@fma"}));
  EXPECT_EQ(rv::select_kernels({"triangle.*@fma"}),
            (std::vector<std::string>{"triangle.buss@fma", "triangle.moller_trumbore@fma",
                                      "triangle.woop_watertight@fma"}));
  EXPECT_EQ(rv::find_variant("triangle.woop_watertight@fma")->build, rayrobust::fma::build_tag);
}
