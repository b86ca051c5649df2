// The Boost.Multiprecision triangle oracle on hand-made exact cases (every expected t,
// barycentric and bucket below is worked out by hand, or with Python's fractions for
// the skewed triangle), on crafted rounding cases (ties, double-rounding traps,
// subnormals, overflow), and in properties against a plain cpp_rational reading of
// the contract with an independent coplanar test and a definition-based rounding check.
#include "oracle/triangle_oracle_mp.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <bit>
#include <boost/multiprecision/cpp_int.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "tests/oracle/mp_test_support.hpp"

namespace {

using namespace rayrobust::oracle::mp_test;  // tests/oracle/mp_test_support.hpp
using rayrobust::geom::Triangle;
using rayrobust::oracle::TriangleVerdict;

constexpr Triangle<double> unit_tri{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

TriangleVerdict judge(V p, V u, const Triangle<double>& tri = unit_tri) {
  return rayrobust::oracle::mp::judge_triangle(Ray<double>{p, u}, tri, all);
}

void expect_no_t(const TriangleVerdict& v) {
  EXPECT_TRUE(std::isnan(v.t_double));
  EXPECT_TRUE(std::isnan(v.t_float));
  EXPECT_EQ(v.t_exact, "");
}

void expect_no_barycentric(const TriangleVerdict& v) {
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(std::isnan(v.barycentric[k]));
    EXPECT_EQ(v.barycentric_exact[k], "");
  }
}

// ---- decisions, t, barycentrics and buckets on hand-made cases ------------------------

TEST(TriangleOracleMp, InteriorHitWithExactThird) {
  // p + t u = (t, t, 1 - 3t): the plane z = 0 at t = 1/3, point (1/3, 1/3).
  const auto v = judge({0, 0, 1}, {1, 1, -3});
  EXPECT_EQ(v.decision, Decision::hit);
  EXPECT_EQ(v.boundary, BoundaryKind::none);
  EXPECT_FALSE(v.filter_decided);
  EXPECT_EQ(v.t_exact, "1/3");
  EXPECT_EQ(bits(v.t_double), bits(1.0 / 3.0));
  EXPECT_EQ(bits(v.t_double), 0x3FD5555555555555u);
  EXPECT_EQ(bits(v.t_float), bits(1.0f / 3.0f));
  EXPECT_EQ(bits(v.t_float), 0x3EAAAAABu);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(v.barycentric_exact[k], "1/3");
    EXPECT_EQ(v.barycentric[k], 1.0 / 3.0);
  }
  // b = 1/3 -> -2; s2 = 9/11 -> floor(-1/2) = -1; o2 = 1/2 (L2 = 2) -> -1.
  EXPECT_EQ(v.margin_bucket, -2);
  EXPECT_EQ(v.margin, 1.0 / 3.0);
  EXPECT_EQ(v.facing, -1);  // u . n = -3
}

TEST(TriangleOracleMp, InteriorHitOnSkewedTriangle) {
  // Expected values from Python's fractions module.
  const Triangle<double> tri{{1, 2, 3}, {4, -1, 2}, {0, 5, -1}};
  const auto v = judge({0.5, 0.25, -2}, {1.25, 1.75, 3.5}, tri);
  EXPECT_EQ(v.decision, Decision::hit);
  EXPECT_EQ(v.t_exact, "241/250");
  EXPECT_EQ(v.t_double, 0.964);
  EXPECT_EQ(v.t_float, 0.964f);
  EXPECT_EQ(v.barycentric_exact[0], "337/1000");
  EXPECT_EQ(v.barycentric_exact[1], "171/500");
  EXPECT_EQ(v.barycentric_exact[2], "321/1000");
  EXPECT_EQ(v.barycentric[0], 0.337);
  EXPECT_EQ(v.barycentric[1], 0.342);
  EXPECT_EQ(v.barycentric[2], 0.321);
  // B_b = -2 (0.321), B_s = -1 (s = 0.7337), B_o = -2 (o = 0.3720).
  EXPECT_EQ(v.margin_bucket, -2);
  EXPECT_DOUBLE_EQ(v.margin, 0.321);
}

TEST(TriangleOracleMp, MissOutsideOnSkewedTriangle) {
  const Triangle<double> tri{{1, 2, 3}, {4, -1, 2}, {0, 5, -1}};
  const auto v = judge({0.5, 0.25, -2}, {-1.25, 1.75, 3.5}, tri);
  EXPECT_EQ(v.decision, Decision::miss);
  expect_no_t(v);
  EXPECT_EQ(v.barycentric_exact[0], "1147/400");
  EXPECT_EQ(v.barycentric_exact[1], "-269/200");
  EXPECT_EQ(v.barycentric_exact[2], "-209/400");
  EXPECT_EQ(v.barycentric[1], -1.345);
  // min(B_b = 0 (|b| = 1.345), B_s = -2 (s = 0.29348...)).
  EXPECT_EQ(v.margin_bucket, -2);
  EXPECT_NEAR(v.margin, -0.2934836354418746, 1e-15);
}

TEST(TriangleOracleMp, MissBehindOnSkewedTriangle) {
  const Triangle<double> tri{{1, 2, 3}, {4, -1, 2}, {0, 5, -1}};
  const auto v = judge({0.5, 0.25, -2}, {-1.25, -1.75, -3.5}, tri);
  EXPECT_EQ(v.decision, Decision::miss);
  expect_no_t(v);
  EXPECT_EQ(v.barycentric_exact[2], "321/1000");
  // b > 0, t = -241/250: only o is violated. min(B_o = -2, B_s = -1).
  EXPECT_EQ(v.margin_bucket, -2);
  EXPECT_EQ(v.facing, -1);  // u . n = -62.5 (n = (15, 13, 6))
  EXPECT_NEAR(v.margin, -0.3720128195824221, 1e-15);
}

TEST(TriangleOracleMp, MissOutsideUnitTriangle) {
  // Plane hit (2, 2): b = (-3, 2, 2). min(B_b = floor_log2(3) = 1, B_s = 0) = 0.
  const auto v = judge({2, 2, 1}, {0, 0, -1});
  EXPECT_EQ(v.decision, Decision::miss);
  EXPECT_EQ(v.boundary, BoundaryKind::none);
  expect_no_t(v);
  EXPECT_EQ(v.barycentric_exact[0], "-3");
  EXPECT_EQ(v.barycentric_exact[1], "2");
  EXPECT_EQ(v.barycentric[0], -3.0);
  EXPECT_EQ(v.margin_bucket, 0);
  EXPECT_EQ(v.margin, -1.0);
}

TEST(TriangleOracleMp, MissBehind) {
  // Pointing away: t = -1, b = (1/2, 1/4, 1/4). Violated: o (o2 = 1/2 -> -1); B_s = 0.
  const auto v = judge({0.25, 0.25, 1}, {0, 0, 1});
  EXPECT_EQ(v.decision, Decision::miss);
  expect_no_t(v);
  EXPECT_EQ(v.barycentric_exact[0], "1/2");
  EXPECT_EQ(v.barycentric_exact[1], "1/4");
  EXPECT_EQ(v.margin_bucket, -1);
  EXPECT_EQ(v.margin, -std::sqrt(0.5));
}

TEST(TriangleOracleMp, MissBehindAndOutsideTakesTheLargerViolation) {
  // b1 = 1/4, b2 = -2^-30 (B_b = -30); o2 = 2^-80 / 2 = 2^-81 -> floor(-81/2) = -41;
  // max(-41, -30) = -30, then min with B_s = 0.
  const auto v = judge({0.25, -p2(-30), p2(-40)}, {0, 0, 1});
  EXPECT_EQ(v.decision, Decision::miss);
  EXPECT_EQ(v.barycentric_exact[2], "-1/1073741824");
  EXPECT_EQ(v.margin_bucket, -30);
  EXPECT_EQ(v.margin, -p2(-30));
}

TEST(TriangleOracleMp, GrazingBucketUsesFloorDivision) {
  // u = (1, 0, -2^-20): s2 = 2^-40 / (1 + 2^-40), just under 2^-40: floor_log2 = -41,
  // B_s = floor(-41 / 2) = -21 (truncation would give -20). t = 1024, o2 = 2^-21 ->
  // B_o = -11, B_b = -2.
  const auto v = judge({0.25 - 1024, 0.25, p2(-10)}, {1, 0, -p2(-20)});
  EXPECT_EQ(v.decision, Decision::hit);
  EXPECT_EQ(v.t_exact, "1024");
  EXPECT_EQ(v.t_double, 1024.0);
  EXPECT_EQ(v.margin_bucket, -21);
  EXPECT_NEAR(v.margin, 9.536743164058163e-07, 1e-20);
}

TEST(TriangleOracleMp, ExactlyOnEdge) {
  auto v = judge({0.5, 0, 1}, {0, 0, -1});  // edge v0 v1: b2 = 0
  EXPECT_EQ(v.decision, Decision::boundary);
  EXPECT_EQ(v.boundary, BoundaryKind::edge);
  EXPECT_EQ(v.margin_bucket, zero_margin_bucket);
  EXPECT_EQ(v.margin, 0.0);
  EXPECT_EQ(v.t_exact, "1");
  EXPECT_EQ(v.t_double, 1.0);
  EXPECT_EQ(v.t_float, 1.0f);
  EXPECT_EQ(v.barycentric_exact[2], "0");
  EXPECT_EQ(v.barycentric[2], 0.0);

  v = judge({0.25, 0.75, 2}, {0, 0, -4});  // hypotenuse v1 v2: b0 = 0
  EXPECT_EQ(v.boundary, BoundaryKind::edge);
  EXPECT_EQ(v.t_exact, "1/2");
  EXPECT_EQ(v.barycentric_exact[0], "0");
  EXPECT_EQ(v.barycentric_exact[1], "1/4");
  EXPECT_EQ(v.barycentric_exact[2], "3/4");
}

TEST(TriangleOracleMp, ExactlyOnVertex) {
  auto v = judge({1, 0, 1}, {0, 0, -1});
  EXPECT_EQ(v.decision, Decision::boundary);
  EXPECT_EQ(v.boundary, BoundaryKind::vertex);
  EXPECT_EQ(v.margin_bucket, zero_margin_bucket);
  EXPECT_EQ(v.t_double, 1.0);
  EXPECT_EQ(v.barycentric_exact[1], "1");

  v = judge({0, 0, 3}, {0, 0, -2});  // v0, from a slant-free ray; t = 3/2
  EXPECT_EQ(v.boundary, BoundaryKind::vertex);
  EXPECT_EQ(v.t_exact, "3/2");
  EXPECT_EQ(v.t_float, 1.5f);

  v = judge({-1, 3, -2}, {1, -2, 2});  // a slanted ray through v2 = (0, 1, 0) at t = 1
  EXPECT_EQ(v.boundary, BoundaryKind::vertex);
  EXPECT_EQ(v.t_exact, "1");
}

// A zero direction makes the "ray" the single point p: a degenerate ray.
TEST(TriangleOracleMp, ZeroDirectionInsideIsADegenerateBoundary) {
  const auto v = judge({0.25, 0.25, 0}, {0, 0, 0});
  EXPECT_EQ(v.decision, Decision::boundary);
  EXPECT_EQ(v.boundary, BoundaryKind::degenerate);
  EXPECT_EQ(v.margin_bucket, zero_margin_bucket);
}

TEST(TriangleOracleMp, CoplanarRayMeetingTheTriangle) {
  for (const auto& [p, u] : {std::pair<V, V>{{-1, 0.25, 0}, {1, 0, 0}},    // crosses it
                             std::pair<V, V>{{0.25, 0.25, 0}, {1, 0, 0}},  // starts inside
                             std::pair<V, V>{{1, -1, 0}, {0, 1, 0}},       // touches v1 only
                             std::pair<V, V>{{-2, 0, 0}, {3, 0, 0}},       // along edge v0 v1
                             std::pair<V, V>{{2, -1, 0}, {-1, 1, 0}},      // along v1 v2
                             std::pair<V, V>{{0.5, 0, 0}, {0, -1, 0}}}) {  // leaves from an edge
    const auto v = judge(p, u);
    EXPECT_EQ(v.decision, Decision::boundary) << p.x << " " << p.y << " " << u.x << " " << u.y;
    EXPECT_EQ(v.boundary, BoundaryKind::coplanar);
    EXPECT_EQ(v.margin_bucket, zero_margin_bucket);
    EXPECT_EQ(v.margin, 0.0);
    EXPECT_EQ(v.facing, 0);
    expect_no_t(v);
    expect_no_barycentric(v);
  }
  // A tilted plane z = x + y (n = (-1, -1, 1): ties between |components|).
  const Triangle<double> tilted{{0, 0, 0}, {1, 0, 1}, {0, 1, 1}};
  EXPECT_EQ(judge({-1, 0.25, -0.75}, {1, 0, 1}, tilted).boundary, BoundaryKind::coplanar);
  EXPECT_EQ(judge({-1, 0.25, -0.75}, {-1, 0, -1}, tilted).decision, Decision::miss);
}

TEST(TriangleOracleMp, CoplanarRayMissingTheTriangle) {
  for (const auto& [p, u] : {std::pair<V, V>{{-1, 0.25, 0}, {-1, 0, 0}},  // pointing away
                             std::pair<V, V>{{-2, 0, 0}, {-1, 0, 0}},     // away along an edge line
                             std::pair<V, V>{{1 + p2(-52), -1, 0}, {0, 1, 0}},  // beside v1
                             std::pair<V, V>{{2, 2, 0}, {1, -1, 0}},            // beside v1 v2
                             std::pair<V, V>{{2, 2, 0}, {0, 0, 0}}}) {          // u = 0, outside
    const auto v = judge(p, u);
    EXPECT_EQ(v.decision, Decision::miss) << p.x << " " << p.y << " " << u.x << " " << u.y;
    EXPECT_EQ(v.boundary, BoundaryKind::none);
    EXPECT_EQ(v.margin_bucket, zero_margin_bucket);
    EXPECT_EQ(v.margin, 0.0);
    expect_no_t(v);
    expect_no_barycentric(v);
  }
}

TEST(TriangleOracleMp, CoplanarWithWideCoordinateSpread) {
  // Rays in a plane z = const whose coordinates span 2^-2 .. 2^58: p + u is not a double,
  // so any test that builds a second point of the ray in floating point goes wrong. The
  // exact answers were checked with Python's fractions (t-interval of the ray inside the
  // three edge half-planes).
  const double z = 0x1.8p+1;
  auto v = judge({0x1.3c60aeff286f8p+57, -0x1.c57bafb72c1f8p+58, z}, {0x1.8p-1, -0x1p-1, 0},
                 {{0x1.19397f1bb22a4p+57, -0x1.9319021d47f7ep+58, z},
                  {-0x1p-2, -0x1.caa7135d4bec1p+42, z},
                  {-0x1p+1, 0x1p-2, z}});
  EXPECT_EQ(v.decision, Decision::miss);  // the inside t-interval is empty
  EXPECT_EQ(v.margin_bucket, zero_margin_bucket);
  v = judge({-0x1.19c4e50cbeccap+55, 0x1.3p-1, z}, {0x1.8p-1, 0, 0},
            {{-0x1.c2d4475cc2de7p+54, 0x1p-2, z},
             {-0x1.b067d6aa4d5d3p+14, 0x1.8p-1, z},
             {0x1.2d0ec4cdea54ap+38, -0x1p-1, z}});
  EXPECT_EQ(v.decision, Decision::boundary);  // inside for t in about [3.97e16, 5.29e16]
  EXPECT_EQ(v.boundary, BoundaryKind::coplanar);
}

TEST(TriangleOracleMp, OriginOnTheTriangle) {
  for (const auto& [p, u] : {std::pair<V, V>{{0.25, 0.25, 0}, {0, 0, 1}},         // interior
                             std::pair<V, V>{{0.5, 0, 0}, {1, 2, 3}},             // on an edge
                             std::pair<V, V>{{0, 1, 0}, {-1, 0, -1}},             // on a vertex
                             std::pair<V, V>{{0.25, 0.5, 0}, {-1, 1, -0.25}}}) {  // slanted
    const auto v = judge(p, u);
    EXPECT_EQ(v.decision, Decision::boundary);
    EXPECT_EQ(v.boundary, BoundaryKind::origin);
    EXPECT_EQ(v.margin_bucket, zero_margin_bucket);
    EXPECT_EQ(v.t_exact, "0");
    EXPECT_EQ(bits(v.t_double), bits(0.0));
    EXPECT_EQ(bits(v.t_float), bits(0.0f));
  }
}

TEST(TriangleOracleMp, OriginInThePlaneOutsideIsAMiss) {
  // num = 0, b = (-3, 2, 2): min(B_b = 1, B_s = 0) = 0.
  const auto v = judge({2, 2, 0}, {0, 0, 1});
  EXPECT_EQ(v.decision, Decision::miss);
  expect_no_t(v);
  EXPECT_EQ(v.barycentric_exact[0], "-3");
  EXPECT_EQ(v.margin_bucket, 0);
  EXPECT_EQ(v.margin, -1.0);
}

TEST(TriangleOracleMp, DegenerateTriangle) {
  for (const Triangle<double>& tri :
       {Triangle<double>{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}},
        Triangle<double>{{1, 2, 3}, {1, 2, 3}, {1, 2, 3}},
        Triangle<double>{{0, 0, 0}, {0, 0, 0}, {5, -1, 2}},
        Triangle<double>{{p2(-1074), 0, 0}, {2 * p2(-1074), 0, 0}, {p2(1000), 0, 0}}}) {
    const auto v = judge({0, 0, 1}, {0, 0, -1}, tri);
    EXPECT_EQ(v.decision, Decision::boundary);
    EXPECT_EQ(v.boundary, BoundaryKind::degenerate);
    EXPECT_EQ(v.facing, 0);
    EXPECT_EQ(v.margin_bucket, zero_margin_bucket);
    EXPECT_EQ(v.margin, 0.0);
    expect_no_t(v);
    expect_no_barycentric(v);
  }
  // Nearly degenerate is not degenerate.
  const auto v = judge({0, 0, 1}, {0, 0, -1}, {{0, 0, 0}, {1, 1, 1}, {2, 2, 2 + p2(-51)}});
  EXPECT_NE(v.boundary, BoundaryKind::degenerate);
}

TEST(TriangleOracleMp, ExactlyParallelOffThePlane) {
  // num = -2^-5, o2 = 2^-10 / 2 = 2^-11 -> floor(-11 / 2) = -6.
  auto v = judge({0.25, 0.25, p2(-5)}, {1, 0, 0});
  EXPECT_EQ(v.decision, Decision::miss);
  EXPECT_EQ(v.boundary, BoundaryKind::none);
  EXPECT_EQ(v.margin_bucket, -6);
  EXPECT_EQ(v.facing, 0);
  EXPECT_DOUBLE_EQ(v.margin, -p2(-5) / std::sqrt(2.0));
  expect_no_t(v);
  expect_no_barycentric(v);

  // u = 0 off the plane: the same o bucket; o2 = 9 / 2 -> floor(2 / 2) = 1.
  v = judge({0.25, 0.25, 3}, {0, 0, 0});
  EXPECT_EQ(v.decision, Decision::miss);
  EXPECT_EQ(v.margin_bucket, 1);
}

TEST(TriangleOracleMp, ExactStringsOnlyWhenAsked) {
  const auto v = rayrobust::oracle::mp::judge_triangle(Ray<double>{{0, 0, 1}, {1, 1, -3}}, unit_tri,
                                                       Request{});
  EXPECT_EQ(v.decision, Decision::hit);
  EXPECT_EQ(v.t_exact, "");
  EXPECT_EQ(v.barycentric_exact[0], "");
  EXPECT_EQ(v.t_double, 1.0 / 3.0);
}

TEST(TriangleOracleMp, NonFiniteInputIsRejected) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(judge({0, 0, inf}, {0, 0, -1}), std::invalid_argument);
  EXPECT_THROW(judge({0, 0, 1}, {0, 0, std::nan("")}), std::invalid_argument);
}

// ---- correct rounding of t ---------------------------------------------------------

// The ray from (1/4, 1/4, pz) along (0, 0, d) meets the triangle of the plane z = c at
// t = (c - pz) / d exactly: any rational of that form, well inside the triangle.
TriangleVerdict judge_t(double c, double pz, double d) {
  return judge({0.25, 0.25, pz}, {0, 0, d}, {{0, 0, c}, {1, 0, c}, {0, 1, c}});
}

TEST(TriangleOracleMp, RoundsTToNearestTiesToEven) {
  // Double: 1 + 2^-53 is the midpoint of 1 and 1 + 2^-52 -> 1 (even).
  EXPECT_EQ(judge_t(1, -p2(-53), 1).t_double, 1.0);
  // 1 + 3 2^-53: midpoint of 1 + 2^-52 (odd) and 1 + 2^-51 -> up.
  EXPECT_EQ(judge_t(1, -3 * p2(-53), 1).t_double, 1 + p2(-51));
  // Just above the midpoint -> up.
  EXPECT_EQ(judge_t(1, -(p2(-53) + p2(-100)), 1).t_double, 1 + p2(-52));
  // Float: 1 + 2^-24 is a midpoint -> 1; 1 + 3 2^-24 -> 1 + 2^-22.
  EXPECT_EQ(judge_t(1 + p2(-24), 0, 1).t_float, 1.0f);
  EXPECT_EQ(judge_t(1 + 3 * p2(-24), 0, 1).t_float, 1.0f + 0x1p-22f);
  // t = 1/3 and 2/3 (a d other than a power of two).
  EXPECT_EQ(judge_t(2, 0, 3).t_double, 2.0 / 3.0);
  EXPECT_EQ(judge_t(2, 0, 3).t_float, 2.0f / 3.0f);
  EXPECT_EQ(judge_t(-1, 0, -3).t_float, 1.0f / 3.0f);
}

TEST(TriangleOracleMp, RoundsFloatDirectlyNotThroughDouble) {
  // t = 1 + 2^-24 + 2^-80: to double it is the float midpoint 1 + 2^-24, which would then
  // round to 1.0f; rounded directly it is above the midpoint: 1 + 2^-23.
  auto v = judge_t(1 + p2(-24), -p2(-80), 1);
  EXPECT_EQ(v.decision, Decision::hit);
  EXPECT_EQ(v.t_double, 1 + p2(-24));
  EXPECT_EQ(v.t_float, 1.0f + 0x1p-23f);
  // And just below it: 1 + 2^-24 - 2^-80 -> 1.0f.
  v = judge_t(1 + p2(-24), p2(-80), 1);
  EXPECT_EQ(v.t_double, 1 + p2(-24));
  EXPECT_EQ(v.t_float, 1.0f);
  // The same trap in float's subnormal range: 2^-150 + 2^-1000 is 2^-150 in double, a
  // float tie that goes to 0; directly it rounds up to the smallest subnormal.
  v = judge_t(p2(-150), -p2(-1000), 1);
  EXPECT_EQ(v.t_double, p2(-150));
  EXPECT_EQ(v.t_float, std::numeric_limits<float>::denorm_min());
}

TEST(TriangleOracleMp, RoundsTInFloatSubnormalRange) {
  const float q = std::numeric_limits<float>::denorm_min();  // 2^-149
  // 2^-140 = 512 quanta; + half a quantum is a tie -> 512 (even).
  EXPECT_EQ(judge_t(p2(-140) + p2(-150), 0, 1).t_float, 512 * q);
  // 512 + 1.5 quanta: tie between 513 (odd) and 514 -> 514.
  EXPECT_EQ(judge_t(p2(-140) + 3 * p2(-150), 0, 1).t_float, 514 * q);
  // Half a quantum: tie between 0 and 1 -> +0; a bit more -> 1; a quarter -> 0.
  EXPECT_EQ(bits(judge_t(p2(-150), 0, 1).t_float), bits(0.0f));
  EXPECT_EQ(judge_t(p2(-150) + p2(-170), 0, 1).t_float, q);
  EXPECT_EQ(bits(judge_t(p2(-151), 0, 1).t_float), bits(0.0f));
  EXPECT_EQ(judge_t(3 * p2(-151), 0, 1).t_float, q);  // 0.75 quantum
  // The largest subnormal plus half a quantum ties to the smallest normal (even).
  const float fmin = std::numeric_limits<float>::min();
  EXPECT_EQ(judge_t(static_cast<double>(fmin) - p2(-150), 0, 1).t_float, fmin);
  EXPECT_EQ(judge_t(static_cast<double>(fmin) - 3 * p2(-150), 0, 1).t_float, fmin - 2 * q);
  // An exact subnormal stays exact, in both formats.
  const auto v = judge_t(p2(-149) * 12345, 0, 1);
  EXPECT_EQ(v.t_float, 12345 * q);
  EXPECT_EQ(v.t_double, p2(-149) * 12345);
}

TEST(TriangleOracleMp, RoundsTInDoubleSubnormalRange) {
  const double q = std::numeric_limits<double>::denorm_min();  // 2^-1074
  EXPECT_EQ(bits(judge_t(q, 0, 2).t_double), bits(0.0));       // 1/2 quantum: tie -> 0
  EXPECT_EQ(judge_t(3 * q, 0, 2).t_double, 2 * q);             // 3/2: tie -> 2
  EXPECT_EQ(judge_t(5 * q, 0, 2).t_double, 2 * q);             // 5/2: tie -> 2
  EXPECT_EQ(judge_t(7 * q, 0, 2).t_double, 4 * q);             // 7/2: tie -> 4
  EXPECT_EQ(judge_t(q, 0, 0.75).t_double, q);                  // 4/3 -> 1
  EXPECT_EQ(bits(judge_t(q, 0, 3).t_double), bits(0.0));       // 1/3 -> 0
  EXPECT_EQ(judge_t(2 * q, 0, 3).t_double, q);                 // 2/3 -> 1
  EXPECT_EQ(judge_t(q, -p2(-1074), 2).t_double, q);            // 2/2 -> 1
  const double dmin = std::numeric_limits<double>::min();
  EXPECT_EQ(judge_t(dmin, q, 1).t_double, dmin - q);      // exact subnormal
  EXPECT_EQ(judge_t(2 * dmin - q, 0, 2).t_double, dmin);  // largest sub + 1/2: -> min
  // The hit stays a hit even when t underflows to zero.
  const auto v = judge_t(q, 0, p2(100));
  EXPECT_EQ(v.decision, Decision::hit);
  EXPECT_EQ(bits(v.t_double), bits(0.0));
  EXPECT_EQ(bits(v.t_float), bits(0.0f));
}

TEST(TriangleOracleMp, RoundsTOverflowToInfinity) {
  const double inf = std::numeric_limits<double>::infinity();
  const double dmax = std::numeric_limits<double>::max();  // ulp 2^971
  // dmax + half an ulp: a tie; dmax's mantissa is odd -> up, which overflows.
  EXPECT_EQ(judge_t(dmax, -p2(970), 1).t_double, inf);
  EXPECT_EQ(judge_t(dmax, -p2(969), 1).t_double, dmax);
  EXPECT_EQ(judge_t(p2(1000), 0, p2(-100)).t_double, inf);
  const float fmax = std::numeric_limits<float>::max();  // ulp 2^104
  EXPECT_EQ(judge_t(static_cast<double>(fmax), -p2(103), 1).t_float,
            std::numeric_limits<float>::infinity());
  EXPECT_EQ(judge_t(static_cast<double>(fmax), -p2(102), 1).t_float, fmax);
  const auto v = judge_t(p2(200), 0, 1);
  EXPECT_EQ(v.t_double, p2(200));
  EXPECT_EQ(v.t_float, std::numeric_limits<float>::infinity());
  EXPECT_EQ(v.decision, Decision::hit);
}

// ---- properties ----------------------------------------------------------------------

// Is r the value nearest x in T, ties to the even encoding, with IEEE overflow?
template <class T>
::testing::AssertionResult is_correctly_rounded(const Q& x, T r) {
  using L = std::numeric_limits<T>;
  if (x < 0) return is_correctly_rounded<T>(-x, -r);
  if (std::isnan(r) || r < 0 || (r == 0 && std::signbit(r))) {
    return ::testing::AssertionFailure() << "bad sign or NaN: " << r;
  }
  const Q top = pow2q(L::max_exponent);  // 2^(emax+1), the first unrepresentable power
  const Q overflow = (Q(static_cast<double>(L::max())) + top) / 2;
  if (std::isinf(r)) {
    return x >= overflow ? ::testing::AssertionSuccess()
                         : ::testing::AssertionFailure() << "overflowed below the threshold";
  }
  if (x >= overflow) return ::testing::AssertionFailure() << "should overflow, got " << r;
  const Q qr(static_cast<double>(r));
  const T down = std::nextafter(r, -L::infinity()), up = std::nextafter(r, L::infinity());
  const Q qdown(static_cast<double>(down));
  const Q qup = std::isinf(up) ? top : Q(static_cast<double>(up));
  const Q dr = abs(x - qr), dd = abs(x - qdown), du = abs(x - qup);
  if (dr > dd || dr > du) return ::testing::AssertionFailure() << r << " is not the nearest";
  if ((dr == dd || dr == du) && (bits(r) & 1u) != 0) {
    return ::testing::AssertionFailure() << r << " is a tie with an odd mantissa";
  }
  return ::testing::AssertionSuccess();
}

// Random doubles over much of the exponent range, and dyadic neighbours of float and
// double midpoints (where rounding goes wrong).
rc::Gen<double> wide_double() {
  return rc::gen::map(rc::gen::tuple(rc::gen::inRange<std::int64_t>(-(std::int64_t{1} << 53) + 1,
                                                                    std::int64_t{1} << 53),
                                     rc::gen::inRange(-1130, 971)),  // |x| < 2^1024
                      [](const std::tuple<std::int64_t, int>& t) {
                        return std::ldexp(static_cast<double>(std::get<0>(t)), std::get<1>(t));
                      });
}

RC_GTEST_PROP(TriangleOracleMpProperty, TIsCorrectlyRoundedToDoubleAndFloat, ()) {
  double c = 0, pz = 0, d = 0;
  if (*rc::gen::inRange(0, 2) == 0) {
    c = *wide_double();
    pz = *rc::gen::element(0.0, *wide_double());
    d = *wide_double();
  } else {  // c on a float midpoint, nudged by pz, scaled by a power of two
    const float f = std::ldexp(static_cast<float>(*rc::gen::inRange(1 << 23, 1 << 24)),
                               *rc::gen::inRange(-172, 104));
    const double half_ulp = (static_cast<double>(std::nextafter(f, 1e30f)) - f) / 2;
    c = f + half_ulp;
    pz = *rc::gen::element(0.0, p2(*rc::gen::inRange(-1074, -60)),
                           -p2(*rc::gen::inRange(-1074, -60)));
    pz = std::ldexp(pz, std::ilogb(c) + 60);
    d = *rc::gen::element(1.0, 0.5, 2.0, 3.0);
  }
  RC_PRE(d != 0.0 && c != pz);
  if ((c - pz > 0) != (d > 0)) d = -d;  // exact sign of c - pz: c != pz, both doubles
  const auto v = judge_t(c, pz, d);
  RC_ASSERT(v.decision == Decision::hit);
  const Q t = (Q(c) - Q(pz)) / Q(d);
  RC_ASSERT(v.t_exact == qstr(t));
  RC_ASSERT(is_correctly_rounded<double>(t, v.t_double));
  RC_ASSERT(is_correctly_rounded<float>(t, v.t_float));
  if (pz == 0) {  // then t = c / d, which IEEE division rounds correctly
    RC_ASSERT(bits(v.t_double) == bits(c / d));
  }
}

// ---- a plain cpp_rational reading of the contract ----------------------------------

Q3 operator-(const Q3& a, const Q3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Q3 cross(const Q3& a, const Q3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

struct Reference {
  Decision decision = Decision::miss;
  BoundaryKind boundary = BoundaryKind::none;
  int facing = 0;
  std::optional<Q> margin2;  // the exact margin squared, when not zero
  std::optional<Q> t;
  std::optional<std::array<Q, 3>> b;
};

// Coplanar meet test, independent of the oracle's 2D projection: in 3D, p + t u is in
// the closed triangle iff ((v_{i+1} - v_i) x (p + t u - v_i)) . n >= 0 for each edge;
// each is a_i + t c_i >= 0, and the ray meets the triangle iff some t >= 0 satisfies
// all three.
bool reference_coplanar_meets(const Q3& p, const Q3& u, const std::array<Q3, 3>& v, const Q3& n) {
  Q lo = 0;
  std::optional<Q> hi;
  for (int i = 0; i < 3; ++i) {
    const Q3 edge = v[(i + 1) % 3] - v[i];
    const Q a = dot(cross(edge, p - v[i]), n), c = dot(cross(edge, u), n);
    if (c > 0) {
      lo = std::max(lo, Q(-a / c));
    } else if (c < 0) {
      const Q bound = -a / c;
      hi = hi ? std::min(*hi, bound) : bound;
    } else if (a < 0) {
      return false;
    }
  }
  return !hi || lo <= *hi;
}

Reference reference_judge(const V& pd, const V& ud, const Triangle<double>& tri) {
  const Q3 p = q3(pd), u = q3(ud);
  const std::array<Q3, 3> v = {q3(tri.v0), q3(tri.v1), q3(tri.v2)};
  Reference r;
  const Q3 n = cross(v[1] - v[0], v[2] - v[0]);
  const Q nn = dot(n, n);
  if (nn == 0) {
    r.decision = Decision::boundary;
    r.boundary = BoundaryKind::degenerate;
    return r;
  }
  const Q S = dot(u, n), num = dot(n, v[0] - p);
  r.facing = S > 0 ? 1 : (S < 0 ? -1 : 0);
  Q L2 = 0;
  for (int i = 0; i < 3; ++i) {
    const Q3 e = v[(i + 1) % 3] - v[i];
    L2 = std::max(L2, dot(e, e));
  }
  const Q o2 = num * num / (nn * L2);
  if (S == 0) {
    if (num != 0) {
      r.margin2 = o2;
    } else if (reference_coplanar_meets(p, u, v, n)) {
      r.decision = Decision::boundary;
      r.boundary =
          (u.x == 0 && u.y == 0 && u.z == 0) ? BoundaryKind::degenerate : BoundaryKind::coplanar;
    }
    return r;
  }
  const Q s2 = S * S / (dot(u, u) * nn);
  const std::array<Q, 3> b = {dot(u, cross(v[1] - p, v[2] - p)) / S,
                              dot(u, cross(v[2] - p, v[0] - p)) / S,
                              dot(u, cross(v[0] - p, v[1] - p)) / S};
  r.b = b;
  const Q t = num / S, bmin = std::min({b[0], b[1], b[2]}), b2 = bmin * bmin;
  const int zeros = (b[0] == 0) + (b[1] == 0) + (b[2] == 0);
  if (t > 0 && bmin > 0) {
    r.decision = Decision::hit;
    r.margin2 = std::min({b2, o2, s2});
    r.t = t;
  } else if (t > 0 && bmin == 0) {
    r.decision = Decision::boundary;
    r.boundary = zeros >= 2 ? BoundaryKind::vertex : BoundaryKind::edge;
    r.t = t;
  } else if (t == 0 && bmin >= 0) {
    r.decision = Decision::boundary;
    r.boundary = BoundaryKind::origin;
    r.t = t;
  } else if (t >= 0) {
    r.margin2 = std::min(b2, s2);
  } else {
    r.margin2 = std::min(bmin < 0 ? std::max(o2, b2) : o2, s2);
  }
  return r;
}

// Coordinates in styles that reach every branch: small grids (edges, vertices, parallel
// and coplanar rays, degenerate triangles), random doubles of mixed magnitude.
rc::Gen<double> coordinate(int style) {
  switch (style) {
    case 0: return rc::gen::map(rc::gen::inRange(-3, 4), [](int k) { return double(k); });
    case 1: return rc::gen::map(rc::gen::inRange(-40, 41), [](int k) { return k / 8.0; });
    case 2:
      return rc::gen::map(rc::gen::tuple(rc::gen::inRange<std::int64_t>(
                                             -(std::int64_t{1} << 53) + 1, std::int64_t{1} << 53),
                                         rc::gen::inRange(-60, 10)),
                          [](const std::tuple<std::int64_t, int>& t) {
                            return std::ldexp(static_cast<double>(std::get<0>(t)), std::get<1>(t));
                          });
    default: return rc::gen::oneOf(coordinate(0), coordinate(1), coordinate(2));
  }
}

struct Case {
  V p, u;
  Triangle<double> tri;
};

// Styles 0-4: raw coordinates (style 4 in or parallel to a plane z = const); 5: rays
// aimed at a point of given barycentrics (on edges and vertices for the grid weights);
// 6: rays in the triangle's plane. Exact for the grid styles, approximate (which is as
// good) for the others.
Case random_case() {
  const int style =
      *rc::gen::weightedElement<int>({{1, 0}, {1, 1}, {1, 2}, {1, 3}, {1, 4}, {3, 5}, {2, 6}});
  const auto gen = coordinate(style >= 4 ? *rc::gen::inRange(0, 4) : style);
  auto vec = [&] { return V{*gen, *gen, *gen}; };
  Case c{vec(), vec(), {vec(), vec(), vec()}};
  const auto weight =
      *rc::gen::inRange(0, 2) == 0  // grid weights (edges, vertices) or interior
          ? rc::gen::map(rc::gen::inRange(-1, 6), [](int k) { return k / 4.0; })
          : rc::gen::map(rc::gen::inRange(1, 1 << 20), [](int k) { return std::ldexp(k, -21); });
  auto at = [&](double w1, double w2) {  // v0 + w1 (v1 - v0) + w2 (v2 - v0)
    const auto& t = c.tri;
    return t.v0 + (w1 * (t.v1 - t.v0) + w2 * (t.v2 - t.v0));
  };
  if (style == 4) {
    const double z = *gen;
    c.tri.v0.z = c.tri.v1.z = c.tri.v2.z = z;
    c.u.z = 0;
    if (*rc::gen::inRange(0, 3) != 0) c.p.z = z;
  } else if (style == 5) {
    const V target = at(*weight, *weight);
    const double s = *rc::gen::element(-1.0, 0.0, 0.5, 1.0, 2.0, 3.0);
    c.p = target - s * c.u;
  } else if (style == 6) {
    c.p = at(*weight, *weight);
    const auto& t = c.tri;
    c.u = *weight * (t.v1 - t.v0) + *weight * (t.v2 - t.v0);
  }
  return c;
}

void check_against_reference(const Case& c) {
  const auto v = rayrobust::oracle::mp::judge_triangle(Ray<double>{c.p, c.u}, c.tri, all);
  const Reference r = reference_judge(c.p, c.u, c.tri);
  RC_TAG(static_cast<int>(r.decision), static_cast<int>(r.boundary));
  RC_ASSERT(v.decision == r.decision);
  RC_ASSERT(v.boundary == r.boundary);
  RC_ASSERT(v.facing == r.facing);
  RC_ASSERT(!v.filter_decided);
  if (r.margin2) {  // 4^B <= margin^2 < 4^(B+1), B the bucket
    const long B = v.margin_bucket;
    RC_ASSERT(v.margin_bucket != zero_margin_bucket);
    RC_ASSERT(pow2q(2 * B) <= *r.margin2);
    RC_ASSERT(*r.margin2 < pow2q(2 * B + 2));
    RC_ASSERT((v.margin > 0) == (r.decision == Decision::hit));
    const double m2 = static_cast<double>(v.margin) * v.margin;
    const double e2 = r.margin2->convert_to<double>();
    if (e2 > 1e-290 && e2 < 1e290) RC_ASSERT(std::abs(m2 - e2) <= 1e-14 * e2);
  } else {
    RC_ASSERT(v.margin_bucket == zero_margin_bucket);
    RC_ASSERT(v.margin == 0.0);
  }
  if (r.t) {
    RC_ASSERT(v.t_exact == qstr(*r.t));
    RC_ASSERT(is_correctly_rounded<double>(*r.t, v.t_double));
    RC_ASSERT(is_correctly_rounded<float>(*r.t, v.t_float));
  } else {
    RC_ASSERT(std::isnan(v.t_double));
    RC_ASSERT(std::isnan(v.t_float));
    RC_ASSERT(v.t_exact.empty());
  }
  for (int k = 0; k < 3; ++k) {
    if (r.b) {
      RC_ASSERT(v.barycentric_exact[k] == qstr((*r.b)[k]));
      RC_ASSERT(is_correctly_rounded<double>((*r.b)[k], v.barycentric[k]));
    } else {
      RC_ASSERT(std::isnan(v.barycentric[k]));
      RC_ASSERT(v.barycentric_exact[k].empty());
    }
  }
}

V scaled(const V& x, int k) { return {std::ldexp(x.x, k), std::ldexp(x.y, k), std::ldexp(x.z, k)}; }

RC_GTEST_PROP(TriangleOracleMpProperty, AgreesWithAPlainRationalReading, ()) {
  Case c = random_case();
  // Scaling u apart from the points widens the integers past the oracle's fixed-width
  // path, so both integer types meet every branch.
  c.u = scaled(c.u, *rc::gen::element(0, 0, 200, -200));
  check_against_reference(c);
}

// Exact symmetries: relabelling the vertices, mirroring, and scaling by 2^k change
// nothing (beyond permuting the barycentrics).
RC_GTEST_PROP(TriangleOracleMpProperty, InvariantUnderExactSymmetries, ()) {
  const Case c = random_case();
  const auto base = rayrobust::oracle::mp::judge_triangle(Ray<double>{c.p, c.u}, c.tri, all);
  // perm: where each barycentric comes from; flip: whether the facing sign flips.
  auto same = [&](const TriangleVerdict& v, std::array<int, 3> perm, bool flip) {
    RC_ASSERT(v.decision == base.decision);
    RC_ASSERT(v.facing == (flip ? -base.facing : base.facing));
    RC_ASSERT(v.boundary == base.boundary);
    RC_ASSERT(v.margin_bucket == base.margin_bucket);
    RC_ASSERT(v.margin == base.margin);
    RC_ASSERT(v.t_exact == base.t_exact);
    RC_ASSERT(bits(v.t_double) == bits(base.t_double));
    RC_ASSERT(bits(v.t_float) == bits(base.t_float));
    for (int k = 0; k < 3; ++k)
      RC_ASSERT(v.barycentric_exact[k] == base.barycentric_exact[perm[k]]);
  };
  const auto& [a, b, d] = c.tri;
  auto run = [&](V p, V u, Triangle<double> t) {
    return rayrobust::oracle::mp::judge_triangle(Ray<double>{p, u}, t, all);
  };
  same(run(c.p, c.u, {b, d, a}), {1, 2, 0}, false);
  same(run(c.p, c.u, {a, d, b}), {0, 2, 1}, true);
  auto mirror = [](V x) { return V{-x.x, x.y, x.z}; };
  same(run(mirror(c.p), mirror(c.u), {mirror(a), mirror(b), mirror(d)}), {0, 1, 2}, true);
  const int k = *rc::gen::inRange(-40, 41);
  auto scale = [k](V x) { return scaled(x, k); };
  same(run(scale(c.p), scale(c.u), {scale(a), scale(b), scale(d)}), {0, 1, 2}, false);
  // Scaling u alone by 2^j scales t by 2^-j and keeps the rest (|j| large enough to
  // cross from the fixed-width integers to the unbounded ones).
  const int j = *rc::gen::inRange(-300, 301);
  const auto w = run(c.p, scaled(c.u, j), c.tri);
  RC_ASSERT(w.decision == base.decision);
  RC_ASSERT(w.boundary == base.boundary);
  RC_ASSERT(w.facing == base.facing);
  RC_ASSERT(w.margin_bucket == base.margin_bucket);
  RC_ASSERT(w.margin == base.margin);
  for (int i = 0; i < 3; ++i) RC_ASSERT(w.barycentric_exact[i] == base.barycentric_exact[i]);
  // Rounding commutes with the scaling when both values are well inside the normal range.
  const double lo = 2 * std::numeric_limits<double>::min(),
               hi = std::numeric_limits<double>::max() / 2;
  const double expected = std::ldexp(base.t_double, -j);
  if (base.t_double >= lo && base.t_double <= hi && expected >= lo && expected <= hi) {
    RC_ASSERT(w.t_double == expected);
  }
}

}  // namespace
