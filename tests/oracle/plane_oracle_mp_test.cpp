// The independent (Boost.Multiprecision) plane oracle on hand-made exact cases, and its
// refusal of non-finite input.
#include "oracle/plane_oracle_mp.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "tests/oracle/plane_oracle_check.hpp"

namespace ro = rayrobust::oracle;

TEST(PlaneOracleMp, HandMadeCases) { ro::test::expect_plane_cases(ro::mp::judge_plane); }

TEST(PlaneOracleMp, RejectsNonFiniteInput) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(
      ro::mp::judge_plane({{0, 0, 0}, {0, 0, 1}}, {{0, 0, 1}, inf}, ro::PlaneSemantics::ray),
      std::invalid_argument);
}
