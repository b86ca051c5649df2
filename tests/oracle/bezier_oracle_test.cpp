// The ray-Bezier patch oracles (oracle/bezier_verdict.hpp): hand cases with exact answers on
// the primary (and the independent check where it decides). Their agreement on generated
// cases: bezier_oracle_agreement_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "oracle/bezier_verdict.hpp"
#include "oracle/bilinear_verdict.hpp"
#include "rayrobust/verify/families/bezier.hpp"
#include "rayrobust/verify/families/bilinear.hpp"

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
  for (auto& p : flat.used()) p.z = 0;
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

// ---- degrees m x n -----------------------------------------------------------------------

// The patch raised by one degree along u (or v), exactly where the weights i / (d + 1) and
// the points' sums are: from degree 3 (weights in quarters) on small integers.
geom::BezierPatch<double> elevated(const geom::BezierPatch<double>& b, bool along_u) {
  geom::BezierPatch<double> out;
  out.degree_u = b.degree_u + (along_u ? 1 : 0);
  out.degree_v = b.degree_v + (along_u ? 0 : 1);
  for (int i = 0; i <= out.degree_u; ++i)
    for (int j = 0; j <= out.degree_v; ++j) {
      const int d = along_u ? b.degree_u : b.degree_v, k = along_u ? i : j;
      const double a = double(k) / (d + 1);
      auto at = [&](int kk) { return along_u ? b.point(kk, j) : b.point(i, kk); };
      geom::Vec3<double> p{0, 0, 0};
      if (k > 0) p = p + a * at(k - 1);
      if (k <= d) p = p + (1 - a) * at(k);
      out.point(i, j) = p;
    }
  return out;
}

// Degree elevation does not change the surface, so it changes no decision and no rounded t:
// the dome as 4 x 3, 3 x 4 and 4 x 4, on rays through a grid above it, down and slanted.
TEST(BezierOracleDegrees, AnElevatedPatchIsTheSameSurface) {
  const auto cubic = dome();
  const geom::BezierPatch<double> raised[] = {elevated(cubic, true), elevated(cubic, false),
                                              elevated(elevated(cubic, true), false)};
  int hits = 0, compared = 0;
  for (int x = -2; x <= 14; ++x)
    for (int y = -2; y <= 14; ++y)
      for (const geom::Vec3<double> d : {geom::Vec3<double>{0, 0, -1}, {0.25, -0.125, -1}}) {
        const geom::Ray<double> ray{{x / 4.0 + 0.01, y / 4.0 - 0.02, 4}, d};
        oracle::Request q;
        q.t_float = q.t_double = true;
        const auto want = oracle::judge_bezier(ray, cubic, q);
        for (const auto& b : raised) {
          const auto got = oracle::judge_bezier(ray, b, q);
          ++compared;
          EXPECT_EQ(got.decision, want.decision) << x << " " << y;
          EXPECT_EQ(got.boundary, want.boundary) << x << " " << y;
          if (want.decision != Decision::hit) continue;
          ++hits;
          EXPECT_EQ(got.t_double, want.t_double) << x << " " << y;
          EXPECT_EQ(got.t_float, want.t_float) << x << " " << y;
          EXPECT_EQ(got.delta_bucket, want.delta_bucket) << x << " " << y;
        }
      }
  EXPECT_EQ(compared, 3 * 17 * 17 * 2);
  EXPECT_GT(hits, 3 * 100);
}

// A degree 1 x 1 patch is the bilinear patch of its four points: the bilinear family's exact
// closed-form oracle (oracle/bilinear_verdict.hpp, sharing nothing with this one) decides the
// same and rounds t the same, on every class of that family's generator, in both scalars.
TEST(BezierOracleDegrees, ABilinearPatchAgreesWithTheBilinearOracle) {
  int compared = 0, hits = 0;
  for (const auto cls : verify::bilinear_classes)
    for (int scalar = 0; scalar < 2; ++scalar)
      for (std::uint64_t i = 0; i < 40; ++i) {
        geom::Ray<double> ray;
        verify::BilinearSurface<double> s;
        if (scalar == 0) {
          const auto c = verify::BilinearSpec::generate<float>(5, std::string(cls), i);
          ray = geom::convert<double>(c.ray), s = convert<double>(c.surface);
        } else {
          const auto c = verify::BilinearSpec::generate<double>(5, std::string(cls), i);
          ray = c.ray, s = c.surface;
        }
        if (!verify::BilinearSpec::finite(verify::BilinearCase<double>{ray, s})) continue;
        geom::BezierPatch<double> b;
        b.degree_u = b.degree_v = 1;
        b.point(0, 0) = s.first.q00, b.point(1, 0) = s.first.q10;
        b.point(0, 1) = s.first.q01, b.point(1, 1) = s.first.q11;
        oracle::Request q;
        q.t_float = q.t_double = true;
        const auto a = oracle::judge_bezier(ray, b, q);
        const auto w = oracle::judge_bilinear(ray, s.first, q);
        if (a.decision == Decision::boundary || w.decision == Decision::boundary) continue;
        ++compared;
        EXPECT_EQ(a.decision, w.decision) << cls << " " << scalar << " " << i;
        if (a.decision != Decision::hit || w.decision != Decision::hit) continue;
        ++hits;
        EXPECT_EQ(a.t_double, w.t_double) << cls << " " << scalar << " " << i;
        EXPECT_EQ(a.t_float, w.t_float) << cls << " " << scalar << " " << i;
      }
  EXPECT_GT(compared, 500);
  EXPECT_GT(hits, 150);
}

// A 7 x 5 patch over [0, 7] x [0, 5], points (i, j, z_ij): by the Bernstein basis's linear
// precision q(u, v) = (7 u, 5 v, z(u, v)), so a ray down through (7/4, 5/2), that is
// (u, v) = (1/4, 1/2), hits at t = 4 - z(1/4, 1/2), and z there is the integer sum
// sum_ij C(7, i) 3^(7 - i) C(5, j) z_ij over 4^7 2^5: a double, which t must be exactly.
TEST(BezierOracleDegrees, ASeventhByFifthDegreePatchIsHitAtTheExactT) {
  geom::BezierPatch<double> b;
  b.degree_u = 7, b.degree_v = 5;
  const int binomial7[] = {1, 7, 21, 35, 35, 21, 7, 1}, binomial5[] = {1, 5, 10, 10, 5, 1};
  std::int64_t sum = 0;
  for (int i = 0; i <= 7; ++i)
    for (int j = 0; j <= 5; ++j) {
      const int z = (3 * i + 5 * j) % 7 - 3;  // heights -3 .. 3
      b.point(i, j) = {double(i), double(j), double(z)};
      std::int64_t three = 1;
      for (int k = 0; k < 7 - i; ++k) three *= 3;
      sum += binomial7[i] * three * binomial5[j] * z;
    }
  const double z = double(sum) / (16384.0 * 32.0);
  const geom::Ray<double> down{{1.75, 2.5, 4}, {0, 0, -1}};
  oracle::Request q;
  q.t_float = q.t_double = true;
  const auto v = oracle::judge_bezier(down, b, q);
  ASSERT_EQ(v.decision, Decision::hit);
  EXPECT_EQ(v.t_double, 4 - z);
  EXPECT_EQ(v.t_float, float(4 - z));
  EXPECT_EQ(v.delta_bucket, -2);  // u = 1/4 from the boundary
  // The independent check, where it decides, says the same.
  const auto w = oracle::mp::judge_bezier(down, b, q);
  if (w.decided) {
    EXPECT_EQ(w.t_double, v.t_double);
  }
}

// A case file with a degree: written with "degree": [m, n] and its (m + 1)(n + 1) points, read
// back the same; a degree out of 1 .. 7 or a missing point is refused, naming it.
TEST(BezierOracleDegrees, ACaseFileCarriesTheDegree) {
  verify::BezierCase<double> c{{{0.25, 0.5, 4}, {0, 0, -1}}, {}};
  c.surface.first.degree_u = 2, c.surface.first.degree_v = 5;
  for (int i = 0; i <= 2; ++i)
    for (int j = 0; j <= 5; ++j) c.surface.first.point(i, j) = {i / 2.0, j / 5.0, double(i * j)};
  nlohmann::json j;
  verify::BezierSpec::primitive_to_json<double>(c.surface, j);
  EXPECT_EQ(j["patch"]["degree"], nlohmann::json({2, 5}));
  EXPECT_TRUE(j["patch"].contains("p25"));
  EXPECT_FALSE(j["patch"].contains("p33"));
  verify::BezierSurface<double> back;
  verify::BezierSpec::primitive_from_json<double>(j, back);
  EXPECT_EQ(back.first, c.surface.first);
  EXPECT_FALSE(back.pair);
  auto bad = j;
  bad["patch"]["degree"] = {2, 8};
  EXPECT_THROW(verify::BezierSpec::primitive_from_json<double>(bad, back), verify::CaseFormatError);
  bad = j;
  bad["patch"].erase("p14");
  EXPECT_THROW(verify::BezierSpec::primitive_from_json<double>(bad, back), verify::CaseFormatError);
  // A bicubic patch is written as before: no "degree".
  verify::BezierSpec::primitive_to_json<double>(verify::BezierSurface<double>{dome(), {}, false},
                                                j);
  EXPECT_FALSE(j["patch"].contains("degree"));
}

}  // namespace
