// The ray-Bezier patch oracles (oracle/bezier_verdict.hpp): hand cases with exact answers on
// the primary (and the independent check where it decides). Their agreement on generated
// cases: bezier_oracle_agreement_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "oracle/bezier_verdict.hpp"
#include "rayrobust/verify/families/bezier.hpp"

namespace {

using namespace rayrobust;
using oracle::BoundaryKind;
using oracle::Decision;
using V = geom::Vec3<double>;

geom::BezierPatch<double> dome() {
  geom::BezierPatch<double> b;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      b.point(i, j) = {double(i), double(j), (i == 1 || i == 2) && (j == 1 || j == 2) ? 1.0 : 0.0};
  return b;
}

TEST(BezierOracle, DomeTopIsAHitAtTheExactT) {
  const geom::Ray<double> down{{1.5, 1.5, 5}, {0, 0, -1}};
  for (const auto& v :
       {oracle::judge_bezier(down, dome()), oracle::mp::judge_bezier(down, dome())}) {
    EXPECT_EQ(v.decision, Decision::hit);
    EXPECT_EQ(v.t_double, 5 - 9.0 / 16);
    EXPECT_EQ(v.t_float, float(5 - 9.0 / 16));
  }
  // The root (1/2, 1/2) is at distance 1/2 from the boundary: bucket -1 unless the sine of
  // the angle (1 here: the ray along the normal) is smaller.
  EXPECT_EQ(oracle::judge_bezier(down, dome()).margin_bucket, -1);
}

TEST(BezierOracle, BeyondTheSquareIsAMissWithTheRootsDistance) {
  // x = 3 + 2^-20 is u slightly above 1 (q_u = 3 at the edge): a root 2^-20 / 3 outside.
  const geom::Ray<double> down{{3 + std::ldexp(1.0, -20), 1.5, 5}, {0, 0, -1}};
  const auto v = oracle::judge_bezier(down, dome());
  EXPECT_EQ(v.decision, Decision::miss);
  EXPECT_EQ(v.margin_bucket, -22);  // floor(log2(2^-20 / 3))
  EXPECT_GE(v.roots, 1);
}

TEST(BezierOracle, ARayThroughTheBoundaryCurveIsABoundary) {
  // x = 3 exactly is the edge u = 1 (q(1, v) = (3, 3v, 0)).
  const geom::Ray<double> down{{3, 1.5, 5}, {0, 0, -1}};
  const auto v = oracle::judge_bezier(down, dome());
  EXPECT_EQ(v.decision, Decision::boundary);
  EXPECT_EQ(v.boundary, BoundaryKind::edge);
  // Its side of the edge is undecided at the width limit: a boundary the oracle stopped at,
  // which the campaign counts apart (oracle::Limit).
  EXPECT_EQ(v.limit, oracle::Limit::width);
  // A decided answer is at no limit.
  EXPECT_EQ(oracle::judge_bezier({{1.5, 1.5, 5}, {0, 0, -1}}, dome()).limit, oracle::Limit::none);
}

TEST(BezierOracle, RayInThePlaneOfAPlanarPatchIsCoplanar) {
  auto flat = dome();
  for (auto& p : flat.points) p.z = 0;
  const geom::Ray<double> in_plane{{-1, 1.5, 0}, {1, 0, 0}};
  EXPECT_EQ(oracle::judge_bezier(in_plane, flat).boundary, BoundaryKind::coplanar);
  const geom::Ray<double> still{{-1, 1.5, 0}, {0, 0, 0}};
  EXPECT_EQ(oracle::judge_bezier(still, flat).boundary, BoundaryKind::degenerate);
  // Both exact boundaries, at no limit of the oracle.
  EXPECT_EQ(oracle::judge_bezier(in_plane, flat).limit, oracle::Limit::none);
  EXPECT_EQ(oracle::judge_bezier(still, flat).limit, oracle::Limit::none);
}

TEST(BezierOracle, FarAwayIsAMissAtFullMargin) {
  const geom::Ray<double> away{{1.5, 1.5, 5}, {0, 0, 1}};
  const auto v = oracle::judge_bezier(away, dome());
  EXPECT_EQ(v.decision, Decision::miss);
  EXPECT_EQ(v.margin_bucket, 0);
}

TEST(BezierOracle, TheNearestOfTwoCrossingsIsTheHit) {
  // A ray along x at z = 0.25 crosses the dome's ridge twice (rising near u ~ 0.2, falling
  // near 0.8): the hit is the first, the other root is the second.
  const geom::Ray<double> along{{-1, 1.5, 0.25}, {1, 0, 0}};
  const auto v = oracle::judge_bezier(along, dome());
  ASSERT_EQ(v.decision, Decision::hit);
  EXPECT_LT(v.t_double, 2.0);
  EXPECT_GT(v.other_double, 2.0);
  const auto w = oracle::mp::judge_bezier(along, dome());
  if (w.decided) {
    EXPECT_EQ(w.t_double, v.t_double);
  }
}

TEST(BezierOracle, NonFiniteInputIsRefusedByTheIndependentCheck) {
  auto b = dome();
  b.point(2, 2).x = std::nan("");
  EXPECT_THROW(oracle::mp::judge_bezier({{1.5, 1.5, 5}, {0, 0, -1}}, b), std::invalid_argument);
  // The spec's guard keeps non-finite cases from the primary: no exact answer.
  verify::BezierCase<double> c{{{1.5, 1.5, 5}, {0, 0, -1}}, {b, {}, false}};
  EXPECT_FALSE(verify::BezierSpec::judge(c, false).input_finite);
}

}  // namespace
