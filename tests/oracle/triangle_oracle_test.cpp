// The primary (CGAL + GMP + MPFR) oracle on hand-made exact cases, through each of its
// stages: the interval filter (the default request), the ring (Mpzf, from the ring on)
// and exact rationals (exact strings requested).
#include "oracle/triangle_oracle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace ro = rayrobust::oracle;
using V = rayrobust::geom::Vec3<double>;
using ro::BoundaryKind;
using ro::Decision;

namespace {

const rayrobust::geom::Triangle<double> unit{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

ro::TriangleVerdict judge(V p, V u, ro::Stage from,
                          const rayrobust::geom::Triangle<double>& t = unit) {
  ro::Request r;
  r.from = from;
  r.exact_strings = from == ro::Stage::rational;
  return ro::judge_triangle({p, u}, t, r);
}

class TriangleOracle : public testing::TestWithParam<ro::Stage> {};

TEST_P(TriangleOracle, InteriorHitHasExactTAndBarycentrics) {
  const auto v = judge({0.25, 0.5, -2}, {0, 0, 3}, GetParam());
  EXPECT_EQ(v.decision, Decision::hit);
  EXPECT_EQ(v.facing, 1);
  EXPECT_EQ(v.t_double, 2.0 / 3.0);                     // correctly rounded 2/3
  EXPECT_EQ(v.t_float, static_cast<float>(2.0 / 3.0));  // 2/3 rounds the same via double here
  EXPECT_EQ(v.margin_bucket, -2);                       // min(b) = 1/4, o = 2/sqrt(2) > 1, s = 1
  if (GetParam() == ro::Stage::rational) {
    EXPECT_EQ(v.t_exact, "2/3");
    EXPECT_EQ(v.barycentric_exact[0], "1/4");
    EXPECT_EQ(v.barycentric_exact[1], "1/4");
    EXPECT_EQ(v.barycentric_exact[2], "1/2");
  }
}

TEST_P(TriangleOracle, ExactlyOnAnEdgeOrAVertexIsABoundary) {
  auto v = judge({0.5, 0, -1}, {0, 0, 1}, GetParam());
  EXPECT_EQ(v.decision, Decision::boundary);
  EXPECT_EQ(v.boundary, BoundaryKind::edge);
  EXPECT_EQ(v.t_double, 1.0);
  EXPECT_EQ(v.margin_bucket, ro::zero_margin_bucket);
  v = judge({0, 1, 1}, {0, 0, -1}, GetParam());
  EXPECT_EQ(v.boundary, BoundaryKind::vertex);
  EXPECT_EQ(v.facing, -1);
}

TEST_P(TriangleOracle, CoplanarRays) {
  auto v = judge({-1, 0.25, 0}, {1, 0, 0}, GetParam());
  EXPECT_EQ(v.decision, Decision::boundary);
  EXPECT_EQ(v.boundary, BoundaryKind::coplanar);
  v = judge({-1, 0.25, 0}, {-1, 0, 0}, GetParam());  // in the plane, pointing away
  EXPECT_EQ(v.decision, Decision::miss);
  EXPECT_EQ(v.margin_bucket, ro::zero_margin_bucket);
}

TEST_P(TriangleOracle, BehindTheOriginIsAMiss) {
  const auto v = judge({0.25, 0.25, 1}, {0, 0, 1}, GetParam());
  EXPECT_EQ(v.decision, Decision::miss);
  EXPECT_TRUE(std::isnan(v.t_double));
  // Violated: o = 1/sqrt(2) (bucket -1); s = 1 (bucket 0): min(max(-1), 0) = -1.
  EXPECT_EQ(v.margin_bucket, -1);
}

TEST_P(TriangleOracle, OriginOnTheTriangleIsTExactlyZero) {
  const auto v = judge({0.25, 0.25, 0}, {0, 0, 1}, GetParam());
  EXPECT_EQ(v.decision, Decision::boundary);
  EXPECT_EQ(v.boundary, BoundaryKind::origin);
  EXPECT_EQ(v.t_double, 0.0);
  EXPECT_EQ(v.t_float, 0.0f);
}

TEST_P(TriangleOracle, DegenerateTriangleAndParallelRay) {
  EXPECT_EQ(judge({0, 0, -1}, {0, 0, 1}, GetParam(), {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}).boundary,
            BoundaryKind::degenerate);
  const auto v = judge({0.25, 0.25, 2}, {1, 0, 0}, GetParam());  // parallel, 2 above the plane
  EXPECT_EQ(v.decision, Decision::miss);
  EXPECT_EQ(v.margin_bucket, 0);  // o = 2 / sqrt(2) = sqrt(2)
}

// A t that is a tie between two floats but not two doubles: rounding the double
// first would round twice.
TEST_P(TriangleOracle, FloatTIsRoundedOnceFromTheRational) {
  // t = (1 + 2^-24 + 2^-60): plane z = t, ray from 0 along +z.
  const double z = 1 + 0x1p-24 + 0x1p-52;
  const rayrobust::geom::Triangle<double> high{{-1, -1, z}, {4, -1, z}, {-1, 4, z}};
  const auto v = judge({0, 0, 0}, {0, 0, 1}, GetParam(), high);
  EXPECT_EQ(v.t_double, z);
  EXPECT_EQ(v.t_float, 1 + 0x1p-23f);  // above the midpoint 1 + 2^-24: rounds up
}

// Ties: t exactly halfway between two doubles rounds to the even one (the ring's
// midpoint signs are zero there). The plane z = 1, the origin below it by 2^-53 and
// 3 2^-53: t = 1 + 2^-53 (between 1 and 1 + 2^-52) and 1 + 1.5 2^-52 (between
// 1 + 2^-52 and 1 + 2^-51).
TEST_P(TriangleOracle, DoubleTiesRoundToEven) {
  const rayrobust::geom::Triangle<double> at_one{{0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  auto v = judge({0.25, 0.25, -0x1p-53}, {0, 0, 1}, GetParam(), at_one);
  EXPECT_EQ(v.decision, Decision::hit);
  EXPECT_EQ(v.t_double, 1.0);
  EXPECT_EQ(v.t_float, 1.0f);
  EXPECT_EQ(v.b_double[0], 0.5);
  v = judge({0.25, 0.25, -3 * 0x1p-53}, {0, 0, 1}, GetParam(), at_one);
  EXPECT_EQ(v.t_double, 1 + 0x1p-51);
  // The direction halved doubles t: 2 + 2^-52, halfway between 2 and 2 + 2^-51.
  v = judge({0.25, 0.25, -0x1p-53}, {0, 0, 0.5}, GetParam(), at_one);
  EXPECT_EQ(v.t_double, 2.0);
}

INSTANTIATE_TEST_SUITE_P(EveryStage, TriangleOracle,
                         testing::Values(ro::Stage::interval, ro::Stage::ring, ro::Stage::rational),
                         [](const auto& info) { return std::string(ro::to_string(info.param)); });

}  // namespace
