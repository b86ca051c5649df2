// Tests for oracle/quadric_oracle_mp.cpp (Boost.Multiprecision only) on the hand-made
// cases of quadric_hand_cases.hpp, at several power-of-two scales of the whole case
// (which exercise the lifting to integers), its exact a, b, c strings, and its
// rejection of non-finite input.
#include "oracle/quadric_oracle_mp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "oracle/quadric_hand_cases.hpp"

namespace rayrobust::oracle::mp {
namespace {

TEST(QuadricOracleMp, HandCases) {
  Request exact;
  exact.exact_strings = true;
  for (const auto& c : testing::hand_cases())
    testing::expect_verdict(c, judge_quadric(c.ray, c.quadric, exact));
}

// x -> 2^e x (coordinates times 2^e, quadratic coefficients times 2^-2e, linear ones
// times 2^-e) and f -> 2^g f leave the t and the verdict unchanged.
TEST(QuadricOracleMp, HandCasesAtEveryScale) {
  for (int e : {-300, -40, 7, 200}) {
    for (int g : {-500, 0, 300}) {
      for (auto c : testing::hand_cases()) {
        for (int i = 0; i < 3; ++i) {
          c.ray.origin[i] = std::ldexp(c.ray.origin[i], e);
          c.ray.direction[i] = std::ldexp(c.ray.direction[i], e);
        }
        for (std::size_t i = 0; i < 6; ++i) c.quadric[i] = std::ldexp(c.quadric[i], g - 2 * e);
        for (std::size_t i = 6; i < 9; ++i) c.quadric[i] = std::ldexp(c.quadric[i], g - e);
        c.quadric.K = std::ldexp(c.quadric.K, g);
        SCOPED_TRACE(::testing::Message() << "e = " << e << ", g = " << g);
        testing::expect_verdict(c, judge_quadric(c.ray, c.quadric));
      }
    }
  }
}

TEST(QuadricOracleMp, ExactStringsAreTheEquation) {
  Request exact;
  exact.exact_strings = true;
  geom::Quadric<double> q;
  q.A = q.B = q.C = 1;
  q.K = -1;
  const auto v = judge_quadric({{0, 0, -0.5}, {0, 0, 3}}, q, exact);
  EXPECT_EQ(v.a_exact, "9");
  EXPECT_EQ(v.b_exact, "-3");
  EXPECT_EQ(v.c_exact, "-3/4");
}

TEST(QuadricOracleMp, RejectsNonFiniteInput) {
  geom::Quadric<double> q;
  q.K = std::numeric_limits<double>::infinity();
  EXPECT_THROW(judge_quadric({{0, 0, 0}, {0, 0, 1}}, q), std::invalid_argument);
}

}  // namespace
}  // namespace rayrobust::oracle::mp
