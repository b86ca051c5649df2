// The independent (Boost.Multiprecision) plane oracle on hand-made exact cases, and its
// refusal of non-finite input.
#include "oracle/plane_oracle_mp.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "tests/oracle/plane_oracle_check.hpp"

namespace ro = rayrobust::oracle;

TEST(PlaneOracleMp, HandMadeCases) {
  for (const auto& e : ro::test::plane_expectations()) {
    ro::Request exact;
    exact.exact_strings = true;
    ro::test::expect_verdict(e, ro::mp::judge_plane(e.ray, e.plane, e.semantics), false);
    ro::test::expect_verdict(e, ro::mp::judge_plane(e.ray, e.plane, e.semantics, exact), true);
  }
}

TEST(PlaneOracleMp, RejectsNonFiniteInput) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(
      ro::mp::judge_plane({{0, 0, 0}, {0, 0, 1}}, {{0, 0, 1}, inf}, ro::PlaneSemantics::ray),
      std::invalid_argument);
}
