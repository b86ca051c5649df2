// Tests for oracle/quadric_oracle.cpp (the primary: interval filter + GMP + MPFR) on the
// hand-made cases of quadric_hand_cases.hpp, through the filter (default request) and
// exactly (exact strings requested), and its exact a, b, c strings.
#include "oracle/quadric_oracle.hpp"

#include <gtest/gtest.h>

#include "oracle/quadric_hand_cases.hpp"

namespace rayrobust::oracle {
namespace {

TEST(QuadricOracle, HandCasesThroughTheFilter) {
  testing::expect_quadric_cases(testing::hand_cases(), {false}, judge_quadric);
}

TEST(QuadricOracle, HandCasesExactly) {
  testing::expect_quadric_cases(testing::hand_cases(), {true}, judge_quadric);
}

TEST(QuadricOracle, ExactStringsAreTheEquation) {
  testing::expect_quadric_exact_strings(judge_quadric);
}

// A clear miss needs no root: the interval filter decides it. (Hits need the other
// root as a double too, which an interval gives only when it is a point: exact.)
TEST(QuadricOracle, FilterDecidesAClearMiss) {
  geom::Quadric<double> q;
  q.A = q.B = q.C = 1;
  q.K = -1;
  const auto v = judge_quadric({{0.1, 2.2, -3}, {0, 0, 1}}, q);
  EXPECT_EQ(v.decision, Decision::miss);
  EXPECT_TRUE(v.filter_decided);
}

}  // namespace
}  // namespace rayrobust::oracle
