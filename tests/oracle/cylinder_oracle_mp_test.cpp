// The mp ray-cylinder oracle (oracle/cylinder_oracle_mp.hpp) on the hand-made exact cases of
// tests/oracle/cylinder_oracle_cases.hpp.
#include "oracle/cylinder_oracle_mp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "oracle/cylinder_oracle_cases.hpp"

namespace ro = rayrobust::oracle;

namespace {

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

void expect_case(const ro::testing::ExpectedCylinder& e, bool exact) {
  SCOPED_TRACE(std::string(e.name) + (exact ? " (exact)" : " (filtered)"));
  ro::Request request;
  request.exact_strings = exact;
  const auto v = ro::mp::judge_cylinder(e.ray, ro::testing::unit_cylinder, request);
  EXPECT_EQ(v.decision, e.decision);
  EXPECT_EQ(v.boundary, e.boundary);
  if (e.decision == ro::Decision::hit) {
    EXPECT_EQ(v.part, e.part);
  }
  EXPECT_TRUE(same(v.t_double, e.t)) << v.t_double;
  EXPECT_TRUE(same(v.t_float, static_cast<float>(e.t))) << v.t_float;
  EXPECT_TRUE(same(v.other_double, e.other)) << v.other_double;
  EXPECT_EQ(v.margin_bucket, e.bucket) << v.margin;
}

TEST(CylinderOracleMp, HandMadeCases) {
  for (const auto& e : ro::testing::expected_cylinder_cases()) {
    expect_case(e, false);
    expect_case(e, true);
  }
}

// X and Z of the side's quadratic, as reduced fractions: the ray (-3, 0, 1) + t (1, 0, 0)
// has side roots 2 and 4, X = 3, Z = 1; with u = (3, 0, 0), X = 1, Z = 1/9.
TEST(CylinderOracleMp, ExactStrings) {
  ro::Request request;
  request.exact_strings = true;
  const auto v = ro::mp::judge_cylinder({{-3, 0, 1}, {1, 0, 0}}, ro::testing::unit_cylinder, request);
  EXPECT_EQ(v.x_exact, "3");
  EXPECT_EQ(v.z_exact, "1");
  const auto w = ro::mp::judge_cylinder({{-3, 0, 1}, {3, 0, 0}}, ro::testing::unit_cylinder, request);
  EXPECT_EQ(w.x_exact, "1");
  EXPECT_EQ(w.z_exact, "1/9");
  EXPECT_EQ(w.t_double, 2.0 / 3.0);
  EXPECT_EQ(w.t_float, 2.0f / 3.0f);
}

// A root X - sqrt(Z) with irrational sqrt(Z): the ray (-3, 0.5, 1) + t (1, 0, 0) enters at
// t = 3 - sqrt(3) / 2.
TEST(CylinderOracleMp, IrrationalRootIsCorrectlyRounded) {
  const auto v = ro::mp::judge_cylinder({{-3, 0.5, 1}, {1, 0, 0}}, ro::testing::unit_cylinder);
  ASSERT_EQ(v.decision, ro::Decision::hit);
  const long double t = 3.0L - std::sqrt(3.0L) / 2;
  EXPECT_EQ(v.t_double, static_cast<double>(t));
  EXPECT_EQ(v.t_float, static_cast<float>(t));
}

}  // namespace
