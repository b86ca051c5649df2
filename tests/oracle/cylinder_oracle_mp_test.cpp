// The mp ray-cylinder oracle (oracle/cylinder_oracle_mp.hpp) on the hand-made exact cases of
// tests/oracle/cylinder_oracle_cases.hpp.
#include "oracle/cylinder_oracle_mp.hpp"

#include <gtest/gtest.h>

#include "oracle/cylinder_oracle_cases.hpp"

namespace ro = rayrobust::oracle;
namespace rg = rayrobust::geom;

namespace {

const auto judge = [](const rg::Ray<double>& ray, const rg::Cylinder<double>& cylinder,
                      const ro::Request& request) {
  return ro::mp::judge_cylinder(ray, cylinder, request);
};

TEST(CylinderOracleMp, HandMadeCases) { ro::testing::expect_cylinder_cases(judge); }

TEST(CylinderOracleMp, ExactStrings) { ro::testing::expect_cylinder_exact_strings(judge); }

TEST(CylinderOracleMp, IrrationalRootIsCorrectlyRounded) {
  ro::testing::expect_cylinder_irrational_root(judge);
}

}  // namespace
