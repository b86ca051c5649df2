// The primary (CGAL + GMP + MPFR) plane oracle on hand-made exact cases, through both
// of its paths: the interval filter (default request) and exact rationals (exact
// strings requested); and the filter's bookkeeping.
#include "oracle/plane_oracle.hpp"

#include <gtest/gtest.h>

#include "tests/oracle/plane_oracle_check.hpp"

namespace ro = rayrobust::oracle;

TEST(PlaneOracle, HandMadeCasesThroughBothPaths) { ro::test::expect_plane_cases(ro::judge_plane); }

TEST(PlaneOracle, FilterDecidesEasyCasesAndDefersHardOnes) {
  ro::Request floats;
  floats.t_double = false;  // a float t rounds from the interval
  const rayrobust::geom::Plane<double> plane{{0, 0, 1}, 1};
  EXPECT_TRUE(ro::judge_plane({{0, 0, 0}, {0, 0, 3}}, plane, ro::PlaneSemantics::ray, floats)
                  .filter_decided);
  // A sine of exactly 2^-40 on a bucket edge: the interval straddles it.
  const double p40 = std::ldexp(1.0, -40);
  EXPECT_FALSE(
      ro::judge_plane({{0, 0, 0}, {1, 0, p40}}, plane, ro::PlaneSemantics::line).filter_decided);
}
