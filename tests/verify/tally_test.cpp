// Tallies: the ULP histogram's bins, merging, and their JSON (results schema 3).
#include "rayrobust/verify/tally.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <map>

#include "oracle/verdict.hpp"

namespace rv = rayrobust::verify;

TEST(UlpBins, EveryValueLiesInItsBinAndBinsAreOrdered) {
  int previous = -1;
  for (std::uint64_t v = 0; v < (1u << 20); ++v) {
    const int b = rv::ulp_bin(v);
    ASSERT_LE(rv::ulp_bin_low(b), v);
    ASSERT_GE(rv::ulp_bin_high(b), v);
    ASSERT_GE(b, previous);  // monotone
    previous = b;
  }
}

RC_GTEST_PROP(UlpBins, BinsAreWithinAnEighthAtAnyMagnitude, (std::uint64_t v)) {
  const int b = rv::ulp_bin(v);
  RC_ASSERT(rv::ulp_bin_low(b) <= v);
  RC_ASSERT(rv::ulp_bin_high(b) >= v);
  // Relative width of a bin: at most 1/8 of its lower end.
  RC_ASSERT(rv::ulp_bin_high(b) - rv::ulp_bin_low(b) <= rv::ulp_bin_low(b) / 8);
}

TEST(UlpBins, LargestValuesDoNotOverflow) {
  const std::uint64_t max = ~std::uint64_t(0);
  const int b = rv::ulp_bin(max);
  EXPECT_EQ(rv::ulp_bin_high(b), max);
  EXPECT_LE(rv::ulp_bin_low(b), max);
}

RC_GTEST_PROP(Tally, MergeIsCommutative, ()) {
  const auto build = [](std::uint64_t first) {
    rv::Tally t;
    t.kernel = "k.v";
    t.scalar = "float";
    t.cls = "generic";
    for (std::uint64_t i = first; i < first + 50; ++i) {
      const auto outcome = static_cast<rv::Outcome>(i % rv::outcome_count);
      t.add(outcome, static_cast<int>(i % 7) - 3, i * 977, static_cast<int>(i % 3));
      t.offer(rv::severity_rank(outcome), static_cast<std::int64_t>(i % 5), i, [&] {
        return nlohmann::json{{"outcome", "x"}, {"index", i}};
      });
    }
    return t;
  };
  const auto a0 = *rc::gen::inRange<std::uint64_t>(0, 1000);
  const auto b0 = *rc::gen::inRange<std::uint64_t>(1000, 2000);
  auto ab = build(a0);
  ab.merge(build(b0));
  auto ba = build(b0);
  ba.merge(build(a0));
  RC_ASSERT(ab.to_json() == ba.to_json());
  RC_ASSERT(rv::Tally::from_json(ab.to_json()).to_json() == ab.to_json());
}

// Policy tallies: the policy, its parameter, the counters and the worst-case limit
// survive JSON; tallies of different policy points never merge.
TEST(Tally, PolicyFieldsRoundTripAndGuardMerges) {
  rv::Tally a;
  a.kernel = "triangle.moller_trumbore";
  a.scalar = "float";
  a.cls = "secondary";
  a.policy = "tmin_abs";
  a.param = 1e-4;
  a.worst_limit = 1;
  a.add(rv::Outcome::self_hit, rv::no_margin_bucket, 0, 3);
  a.add(rv::Outcome::lost_contact, -8, 0, 3);
  a.counters["origin_not_past_plane"] = 2;
  for (std::uint64_t i = 0; i < 3; ++i) a.offer(2, 0, i, [&] { return nlohmann::json{{"i", i}}; });
  EXPECT_EQ(a.worst.size(), 1u);
  const auto b = rv::Tally::from_json(a.to_json());
  EXPECT_EQ(b.to_json(), a.to_json());
  EXPECT_EQ(b.policy, "tmin_abs");
  EXPECT_EQ(b.param, 1e-4);
  EXPECT_EQ(b.worst_limit, 1u);
  EXPECT_EQ(b.counters.at("origin_not_past_plane"), 2u);
  EXPECT_EQ(b.by_bucket.count(rv::no_margin_bucket), 1u);
  EXPECT_EQ(rv::bucket_from_key(rv::bucket_key(rv::no_margin_bucket)), rv::no_margin_bucket);
  auto c = a;
  c.merge(b);
  EXPECT_EQ(c.counters.at("origin_not_past_plane"), 4u);
  EXPECT_EQ(c.outcomes[std::size_t(rv::Outcome::self_hit)], 2u);
  auto d = a;
  d.param = 1e-5;
  EXPECT_THROW(c.merge(d), std::logic_error);
  d = a;
  d.policy = "tmin_rel";
  EXPECT_THROW(c.merge(d), std::logic_error);
}

// Results schema 3: counts by consecutive keys as runs, zeros left out, and back; the
// margin buckets "zero" and "none" as runs of their own.
TEST(CountRuns, RoundTripWithGapsAndNamedBuckets) {
  const std::map<int, std::uint64_t> counts{{rayrobust::oracle::zero_margin_bucket, 4},
                                            {-60, 1},
                                            {-59, 2},
                                            {-58, 3},
                                            {-40, 7},
                                            {0, 9},
                                            {1, 1},
                                            {rv::no_margin_bucket, 5}};
  const auto runs = rv::count_runs_json(counts);
  EXPECT_EQ(runs.dump(), R"([["zero",4],[-60,1,2,3],[-40,7],[0,9,1],["none",5]])");
  EXPECT_EQ(rv::count_runs_from(runs, "x"), counts);
  // Zeros are left out, and they split runs.
  EXPECT_EQ(rv::count_runs_json({{1, 2}, {2, 0}, {3, 4}}).dump(), "[[1,2],[3,4]]");
  EXPECT_EQ(rv::count_runs_json({}).dump(), "[]");
}

TEST(CountRuns, RefusesWhatTheWriterNeverWrites) {
  const auto refused = [](const char* text) {
    EXPECT_THROW(rv::count_runs_from(nlohmann::json::parse(text), "x"), std::invalid_argument)
        << text;
  };
  refused(R"({"1": 2})");              // not an array
  refused(R"([[3]])");                 // a run without counts
  refused(R"([[1, 0]])");              // a zero count
  refused(R"([[1, 2.5]])");            // not a whole number
  refused(R"([[1, -2]])");             // negative
  refused(R"([[1.5, 2]])");            // a key that is not a whole number
  refused(R"([[3, 1], [1, 1]])");      // out of order
  refused(R"([[1, 1, 1], [2, 1]])");   // overlapping
  refused(R"([["zero", 1, 2]])");      // a named bucket with two counts
  refused(R"([["5abc", 1]])");         // a name that is no bucket
  refused(R"([["5", 1]])");            // a key as a string
  refused(R"([[2147483647, 1, 1]])");  // past the largest key
}

// A plugin kernel's crashes: the count is exact, the examples are the lowest indices, at
// most crash_examples of them, however the cases were split between tallies.
TEST(Tally, CrashExamplesAreTheLowestIndicesWhateverTheSplit) {
  const auto build = [](std::uint64_t first, std::uint64_t last) {
    rv::Tally t;
    t.kernel = "p.k";
    t.scalar = "double";
    t.cls = "generic";
    for (std::uint64_t i = last; i-- > first;)  // in decreasing order: kept by index, not arrival
      t.crash(i, {{"index", i}, {"failure", "SIGSEGV"}, {"replay", "r"}});
    return t;
  };
  const auto whole = build(0, 40);
  EXPECT_EQ(whole.crashed, 40u);
  ASSERT_EQ(whole.crashes.size(), rv::Tally::crash_examples);
  EXPECT_EQ(whole.crashes.begin()->first, 0u);
  EXPECT_EQ(whole.crashes.rbegin()->first, rv::Tally::crash_examples - 1);
  auto split = build(30, 40);
  split.merge(build(2, 30));
  split.merge(build(0, 2));
  EXPECT_EQ(split.to_json(), whole.to_json());
  const auto j = whole.to_json();
  EXPECT_EQ(j.at("crashed"), 40u);
  EXPECT_EQ(j.at("crashes").size(), rv::Tally::crash_examples);
  EXPECT_EQ(rv::Tally::from_json(j).to_json(), j);
  // No crash: neither field.
  EXPECT_FALSE(build(0, 0).to_json().contains("crashed"));
  EXPECT_FALSE(build(0, 0).to_json().contains("crashes"));
}
