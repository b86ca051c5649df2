// Tests for oracle/quadric_oracle.cpp (the primary: interval filter + GMP + MPFR) on the
// hand-made cases of quadric_hand_cases.hpp, through the filter (default request) and
// exactly (exact strings requested), and its exact a, b, c strings.
#include "oracle/quadric_oracle.hpp"

#include <gtest/gtest.h>

#include "oracle/quadric_hand_cases.hpp"

namespace rayrobust::oracle {
namespace {

TEST(QuadricOracle, HandCasesThroughTheFilter) {
  for (const auto& c : testing::hand_cases())
    testing::expect_verdict(c, judge_quadric(c.ray, c.quadric));
}

TEST(QuadricOracle, HandCasesExactly) {
  Request exact;
  exact.exact_strings = true;
  for (const auto& c : testing::hand_cases())
    testing::expect_verdict(c, judge_quadric(c.ray, c.quadric, exact));
}

TEST(QuadricOracle, ExactStringsAreTheEquation) {
  Request exact;
  exact.exact_strings = true;
  geom::Quadric<double> q;  // x^2 + y^2 + z^2 - 1
  q.A = q.B = q.C = 1;
  q.K = -1;
  const auto v = judge_quadric({{0, 0, -0.5}, {0, 0, 3}}, q, exact);
  EXPECT_EQ(v.a_exact, "9");
  EXPECT_EQ(v.b_exact, "-3");
  EXPECT_EQ(v.c_exact, "-3/4");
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
