// The two ray-ball oracles (the contract is oracle/bsphere_verdict.hpp): hand-made exact
// cases, every decision of the mapping from the sphere verdict and of the zero radius,
// with exact margin buckets and correctly rounded t, each checked on both oracles (the
// primary exactly and through its filter). Their agreement on generated cases is in
// bsphere_oracle_agreement_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "oracle/bsphere_verdict.hpp"
#include "tests/oracle/agreement.hpp"

namespace {

using namespace rayrobust::oracle::test;  // tests/oracle/agreement.hpp
using ro::BoundaryKind;
using ro::Decision;
using Ball = rg::Sphere<double>;

const Ball unit_ball{{0, 0, 0}, 1};
const Ball point{{0, 0, 0}, 0};

struct Expected {
  Decision decision;
  int bucket;
  double t = std::nan("");  // checked when not NaN
};

void expect_on_both(V p, V u, const Ball& ball, const Expected& e) {
  ro::Request exact;
  exact.exact_strings = true;
  const auto check = [&](const ro::SphereVerdict& v) {
    EXPECT_EQ(v.decision, e.decision);
    EXPECT_EQ(v.boundary, BoundaryKind::none);
    EXPECT_EQ(v.margin_bucket, e.bucket);
    if (!std::isnan(e.t)) {
      EXPECT_EQ(v.t_double, e.t);
      EXPECT_EQ(v.t_float, float(e.t));
    }
  };
  {
    SCOPED_TRACE("primary, exact");
    check(ro::judge_bsphere({p, u}, ball, exact));
  }
  {
    SCOPED_TRACE("primary, filtered");
    check(ro::judge_bsphere({p, u}, ball));
  }
  SCOPED_TRACE("independent");
  check(ro::mp::judge_bsphere({p, u}, ball, exact));
}

constexpr int zero = ro::zero_margin_bucket;

TEST(BsphereOracle, TheSphereVerdictReadForTheBall) {
  // Ahead: D = 1, O = 3 -> +1, bucket 0; the sphere's near root t = 1.
  expect_on_both({0, 0, -2}, {0, 0, 1}, unit_ball, {Decision::hit, 0, 1});
  // Inside: O = -3/4 -> bucket -1, the far root (the surface's, for display).
  expect_on_both({0, 0, 0.5}, {0, 0, 1}, unit_ball, {Decision::hit, -1, 0.5});
  // The sphere behind: -O = -3 -> bucket 1.
  expect_on_both({0, 0, 2}, {0, 0, 1}, unit_ball, {Decision::miss, 1});
  // Beside: D = 1 - 4 = -3 -> bucket 1.
  expect_on_both({0, 2, -2}, {0, 0, 1}, unit_ball, {Decision::miss, 1});
  // An exact tangent ahead: the sphere's boundary, a meet of the ball at margin 0 (t = 2).
  expect_on_both({0, 1, -2}, {0, 0, 1}, unit_ball, {Decision::hit, zero, 2});
  // The tangent behind: a miss, -O = -4 -> bucket 2.
  expect_on_both({0, 1, 2}, {0, 0, 1}, unit_ball, {Decision::miss, 2});
  // The origin on the surface, leaving or entering: a meet at t = 0.
  expect_on_both({0, 0, 1}, {0, 0, 1}, unit_ball, {Decision::hit, zero, 0});
  expect_on_both({3, 4, 0}, {-3, -4, 0}, {{0, 0, 0}, 5}, {Decision::hit, zero, 0});
}

TEST(BsphereOracle, AZeroRadiusIsThePoint) {
  // Through the point at t = 1/3 (correctly rounded), and at 1.
  expect_on_both({1, 2, 3}, {-3, -6, -9}, point, {Decision::hit, zero, 1.0 / 3});
  expect_on_both({1, 2, 3}, {-1, -2, -3}, point, {Decision::hit, zero, 1});
  // The origin is the point (also for a radius of -0).
  expect_on_both({0, 0, 0}, {0, 0, 1}, point, {Decision::hit, zero, 0});
  expect_on_both({0, 0, 0}, {0, 0, 1}, {{0, 0, 0}, -0.0}, {Decision::hit, zero, 0});
  // Behind, or at a right angle: margin -1.
  expect_on_both({1, 2, 3}, {1, 2, 3}, point, {Decision::miss, 0});
  expect_on_both({1, 0, 0}, {0, 1, 0}, point, {Decision::miss, 0});
  // Beside: f = (0, 1, -2), u = (0, 0, 1): w = 1, a k = 5 -> -1/5, bucket -3.
  expect_on_both({0, 1, -2}, {0, 0, 1}, point, {Decision::miss, -3});
}

TEST(BsphereOracle, AZeroDirectionIsDegenerate) {
  for (const Ball& b : {unit_ball, point}) {
    EXPECT_EQ(ro::judge_bsphere({{0, 0, -2}, {0, 0, 0}}, b).boundary, BoundaryKind::degenerate);
    EXPECT_EQ(ro::mp::judge_bsphere({{0, 0, -2}, {0, 0, 0}}, b).boundary, BoundaryKind::degenerate);
  }
}

TEST(BsphereOracle, TheIndependentOracleRefusesNonFiniteInput) {
  EXPECT_THROW(ro::mp::judge_bsphere({{std::nan(""), 0, 0}, {0, 0, 1}}, point),
               std::invalid_argument);
}

}  // namespace
