// The primary ray-cylinder oracle (oracle/cylinder_oracle.hpp) on the hand-made exact cases of
// tests/oracle/cylinder_oracle_cases.hpp, through both of its paths: the interval
// filter (default request) and exact rationals (exact strings requested).
#include "oracle/cylinder_oracle.hpp"

#include <gtest/gtest.h>

#include "oracle/cylinder_oracle_cases.hpp"

namespace ro = rayrobust::oracle;
namespace rg = rayrobust::geom;

namespace {

const auto judge = [](const rg::Ray<double>& ray, const rg::Cylinder<double>& cylinder,
                      const ro::Request& request) {
  return ro::judge_cylinder(ray, cylinder, request);
};

TEST(CylinderOracle, HandMadeCases) { ro::testing::expect_cylinder_cases(judge); }

TEST(CylinderOracle, ExactStrings) { ro::testing::expect_cylinder_exact_strings(judge); }

TEST(CylinderOracle, IrrationalRootIsCorrectlyRounded) {
  ro::testing::expect_cylinder_irrational_root(judge);
}

}  // namespace
