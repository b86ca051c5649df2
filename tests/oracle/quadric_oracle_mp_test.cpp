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
  testing::expect_quadric_cases(testing::hand_cases(), {true}, judge_quadric);
}

// x -> 2^e x (coordinates times 2^e, quadratic coefficients times 2^-2e, linear ones
// times 2^-e) and f -> 2^g f leave the t and the verdict unchanged.
TEST(QuadricOracleMp, HandCasesAtEveryScale) {
  for (int e : {-300, -40, 7, 200}) {
    for (int g : {-500, 0, 300}) {
      auto cases = testing::hand_cases();
      for (auto& c : cases) {
        for (int i = 0; i < 3; ++i) {
          c.ray.origin[i] = std::ldexp(c.ray.origin[i], e);
          c.ray.direction[i] = std::ldexp(c.ray.direction[i], e);
        }
        for (std::size_t i = 0; i < 6; ++i) c.shape[i] = std::ldexp(c.shape[i], g - 2 * e);
        for (std::size_t i = 6; i < 9; ++i) c.shape[i] = std::ldexp(c.shape[i], g - e);
        c.shape.K = std::ldexp(c.shape.K, g);
      }
      SCOPED_TRACE(::testing::Message() << "e = " << e << ", g = " << g);
      testing::expect_quadric_cases(cases, {false}, judge_quadric);
    }
  }
}

TEST(QuadricOracleMp, ExactStringsAreTheEquation) {
  testing::expect_quadric_exact_strings(judge_quadric);
}

TEST(QuadricOracleMp, RejectsNonFiniteInput) {
  geom::Quadric<double> q;
  q.K = std::numeric_limits<double>::infinity();
  EXPECT_THROW(judge_quadric({{0, 0, 0}, {0, 0, 1}}, q), std::invalid_argument);
}

}  // namespace
}  // namespace rayrobust::oracle::mp
