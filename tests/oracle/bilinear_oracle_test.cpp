// The ray-bilinear patch oracles (oracle/bilinear_verdict.hpp): hand cases with exact answers
// on both (hits, edges, corners, misses beyond the edges with their margin, two crossings,
// an exact tangent, the origin on the patch, a ray in a planar patch's plane, a ray through
// a collapsed edge's point, a zero direction), then their agreement, as RapidCheck
// properties on every campaign class (the generated case in double, rounded to float, and
// nudged by ULPs: every field of the core, bit for bit, exact boundaries included), and an
// exhaustive count over the first cases of every class.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <stdexcept>
#include <string>

#include "oracle/bilinear_verdict.hpp"
#include "rayrobust/verify/families/bilinear.hpp"
#include "tests/oracle/agreement.hpp"

namespace {

using namespace rayrobust;
using oracle::BoundaryKind;
using oracle::Decision;
using P = geom::BilinearPatch<double>;

const P saddle{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 1}};     // z = u v
const P twisted{{0, 0, 1}, {1, 0, -1}, {0, 1, -1}, {1, 1, 1}};  // z = (1 - 2u)(1 - 2v)
const P square{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
geom::Ray<double> down(double x, double y) { return {{x, y, 5}, {0, 0, -1}}; }

// Both oracles' verdicts, which must agree on the core.
std::array<oracle::BilinearVerdict, 2> both(const geom::Ray<double>& ray, const P& patch) {
  const auto a = oracle::judge_bilinear(ray, patch);
  const auto b = oracle::mp::judge_bilinear(ray, patch);
  EXPECT_EQ(a.decision, b.decision);
  EXPECT_EQ(a.boundary, b.boundary);
  EXPECT_EQ(a.margin_bucket, b.margin_bucket);
  EXPECT_TRUE(test::same_or_both_nan(a.t_double, b.t_double));
  EXPECT_TRUE(test::same_or_both_nan(a.t_float, b.t_float));
  EXPECT_TRUE(test::same_or_both_nan(a.other_double, b.other_double));
  return {a, b};
}

TEST(BilinearOracle, TheSaddleIsHitAtTheExactT) {
  for (const auto& v : both(down(0.5, 0.5), saddle)) {
    EXPECT_EQ(v.decision, Decision::hit);
    EXPECT_EQ(v.t_double, 4.75);
    EXPECT_EQ(v.t_float, 4.75f);
    // delta = 1/2 (tau = 4.75 / sqrt(6) is capped at 1); gamma = max |g_i| / (|d| sqrt(r^2 +
    // L^2) L) = 1 / sqrt(6.5 * 6) = 0.160: bucket -3.
    EXPECT_EQ(v.margin_bucket, -3);
    EXPECT_EQ(v.points, 1);  // a == 0: the other point at infinity
  }
}

TEST(BilinearOracle, AnIrrationalTIsCorrectlyRounded) {
  // The twisted patch along its diagonal at height 1/2 is crossed where (1 - 2s)^2 = 1/2,
  // s = (1 -+ 1/sqrt 2) / 2: t = s + 1/2, irrational.
  const geom::Ray<double> ray{{-0.5, -0.5, 0.5}, {1, 1, 0}};
  for (const auto& v : both(ray, twisted)) {
    ASSERT_EQ(v.decision, Decision::hit);
    const double exact = 0.5 + (1 - 1 / std::sqrt(2.0)) / 2;  // s + 1/2, within an ulp
    EXPECT_NEAR(v.t_double, exact, 1e-15);
    EXPECT_GT(v.other_double, v.t_double);
  }
}

TEST(BilinearOracle, EdgesAndCornersAreBoundaries) {
  for (const auto& v : both(down(1, 0.5), saddle)) {
    EXPECT_EQ(v.decision, Decision::boundary);
    EXPECT_EQ(v.boundary, BoundaryKind::edge);
    EXPECT_EQ(v.t_double, 4.5);
  }
  for (const auto& v : both(down(1, 1), saddle)) {
    EXPECT_EQ(v.boundary, BoundaryKind::vertex);
    EXPECT_EQ(v.t_double, 4);
  }
}

TEST(BilinearOracle, BeyondTheEdgeIsAMissWithItsDistance) {
  // v = 1 + 2^-20: delta = -2^-20.
  for (const auto& v : both(down(0.5, 1 + std::ldexp(1.0, -20)), saddle)) {
    EXPECT_EQ(v.decision, Decision::miss);
    EXPECT_EQ(v.margin_bucket, -20);
  }
  for (const auto& v : both({{0.5, 0.5, 5}, {0, 0, 1}}, saddle)) {  // behind: tau capped, gamma
    EXPECT_EQ(v.decision, Decision::miss);
    EXPECT_EQ(v.margin_bucket, -3);
  }
}

TEST(BilinearOracle, TheNearerOfTwoCrossingsIsTheHit) {
  const geom::Ray<double> forth{{-0.5, -0.5, 0.25}, {1, 1, 0}};
  for (const auto& v : both(forth, twisted)) {
    ASSERT_EQ(v.decision, Decision::hit);
    EXPECT_EQ(v.t_double, 0.75);
    EXPECT_EQ(v.other_double, 1.25);
    EXPECT_EQ(v.points, 2);
    // Terms: delta 1/4 (bucket -2), the crossings' distance sqrt(2) / 2 / L, L = sqrt(12):
    // 0.204 (bucket -3), gamma 0.139 (bucket -3).
    EXPECT_EQ(v.margin_bucket, -3);
  }
}

TEST(BilinearOracle, AnExactTangentIsABoundary) {
  // Through q(1/2, 1/2) of z = u v along q_u - q_v = (1, -1, 0): (s - 1)^2 = 0.
  for (const auto& v : both({{-0.5, 1.5, 0.25}, {1, -1, 0}}, saddle)) {
    EXPECT_EQ(v.decision, Decision::boundary);
    EXPECT_EQ(v.boundary, BoundaryKind::tangent);
    EXPECT_EQ(v.t_double, 1);
  }
  // Lifted by 2^-30: no real crossing, a miss whose margin is the roots' complex separation.
  const auto m = both({{-0.5, 1.5, 0.25 + std::ldexp(1.0, -30)}, {1, -1, 0}}, saddle);
  EXPECT_EQ(m[0].decision, Decision::miss);
  EXPECT_LT(m[0].margin_bucket, -10);
  // Lowered: two crossings close together, a hit of small margin.
  const auto h = both({{-0.5, 1.5, 0.25 - std::ldexp(1.0, -30)}, {1, -1, 0}}, saddle);
  EXPECT_EQ(h[0].decision, Decision::hit);
  EXPECT_LT(h[0].margin_bucket, -10);
}

TEST(BilinearOracle, TheOriginOnThePatchIsABoundary) {
  for (const auto& v : both({{0.5, 0.5, 0.25}, {0, 0, 1}}, saddle)) {
    EXPECT_EQ(v.boundary, BoundaryKind::origin);
    EXPECT_EQ(v.t_double, 0);
  }
}

TEST(BilinearOracle, DegenerateAndCoplanarCases) {
  for (const auto& v : both({{-1, 0.5, 0}, {1, 0, 0}}, square)) {
    EXPECT_EQ(v.boundary, BoundaryKind::coplanar);
  }
  // A ray along the rule line u = 1/2 of the saddle (from (1/2, -1, -1/2), direction
  // (0, 1, 1/2)) lies in the surface.
  for (const auto& v : both({{0.5, -1, -0.5}, {0, 1, 0.5}}, saddle)) {
    EXPECT_EQ(v.boundary, BoundaryKind::coplanar);
  }
  // The collapsed edge q10 = q00 (a triangle): a ray through that point meets every rule.
  P triangle = saddle;
  triangle.q10 = triangle.q00;
  for (const auto& v : both({{0, 0, 5}, {0, 0, -1}}, triangle)) {
    EXPECT_EQ(v.boundary, BoundaryKind::coplanar);
  }
  // ... and one through its interior is an ordinary hit.
  for (const auto& v : both(down(0.25, 0.75), triangle)) EXPECT_EQ(v.decision, Decision::hit);
  for (const auto& v : both({{0.5, 0.5, 5}, {0, 0, 0}}, saddle)) {
    EXPECT_EQ(v.boundary, BoundaryKind::degenerate);
  }
}

// A planar patch's map to its plane is two to one: this ray meets the plane y = -1 at
// t = 4 (found by the campaign), at a point with two (u, v) preimages outside the square,
// both at t = 4 (no separation term: they are one space point). A miss.
TEST(BilinearOracle, APlanarPatchsTwoPreimagesAreOnePoint) {
  const P planar{{0, -1, 0}, {0, -1, 3}, {4, -1, 0}, {3, -1, 2}};
  for (const auto& v : both({{1, -0.99951171875, 6}, {-3, -0.0001220703125, 2}}, planar)) {
    EXPECT_EQ(v.decision, Decision::miss);
    EXPECT_EQ(v.points, 2);
  }
}

TEST(BilinearOracle, NonFiniteInputIsRefusedByTheIndependentOracle) {
  P b = saddle;
  b.q11.x = std::nan("");
  EXPECT_THROW(oracle::mp::judge_bilinear(down(0.5, 0.5), b), std::invalid_argument);
  verify::BilinearCase<double> c{down(0.5, 0.5), {b, {}, false}};
  EXPECT_FALSE(verify::BilinearSpec::judge(c, false).input_finite);
}

TEST(BilinearOracle, ARayThroughASharedEdgeHitsTheUnion) {
  const P right{saddle.q10, {2, 0, 0}, saddle.q11, {2, 1, 0}};
  const verify::BilinearCase<double> c{down(1, 0.5), {saddle, right, true}};
  const auto truth = verify::BilinearSpec::judge(c, false);
  EXPECT_EQ(truth.verdict.decision, Decision::hit);
  EXPECT_TRUE(truth.verdict.through_seam);
  EXPECT_EQ(truth.verdict.t_double, 4.5);
}

// ---- agreement on generated cases ------------------------------------------------------

using namespace rayrobust::oracle::test;  // tests/oracle/agreement.hpp

// Each patch of a surface by the independent oracle, and their union by the family's rule.
ro::BilinearVerdict independent(const rg::Ray<double>& ray, const rv::BilinearSurface<double>& s,
                                const ro::Request& request) {
  const auto a = ro::mp::judge_bilinear(ray, s.first, request);
  if (!s.pair) return a;
  return rv::bilinear_union(ray, s, a, ro::mp::judge_bilinear(ray, s.second, request),
                            !request.t_double);
}
void expect_agreement(const rg::Ray<double>& ray, const rv::BilinearSurface<double>& s) {
  const auto v = agreement_check<rv::BilinearSpec>(
      &rv::BilinearSpec::judge_surface, &independent,
      members(&ro::BilinearVerdict::points, &ro::BilinearVerdict::through_seam,
              &ro::BilinearVerdict::delta_bucket),
      members())(ray, s);
  (void)v;
}
RAYROBUST_AGREEMENT_ON_CAMPAIGN_CLASSES(BilinearOracleAgreement, rv::BilinearSpec,
                                        expect_agreement);

// The first cases of every class, both scalars: every one compared (none skipped).
TEST(BilinearOracleAgreementCount, TheFirstCasesOfEveryClassAgree) {
  long compared = 0, disagreed = 0;
  for (const auto cls : verify::bilinear_classes)
    for (int scalar = 0; scalar < 2; ++scalar)
      for (std::uint64_t i = 0; i < 150; ++i) {
        ro::Request q;
        q.t_double = scalar == 1;
        q.t_float = scalar == 0;
        rg::Ray<double> ray;
        rv::BilinearSurface<double> s;
        if (scalar == 0) {
          const auto c = rv::BilinearSpec::generate<float>(1, std::string(cls), i);
          ray = rg::convert<double>(c.ray), s = convert<double>(c.surface);
        } else {
          const auto c = rv::BilinearSpec::generate<double>(1, std::string(cls), i);
          ray = c.ray, s = c.surface;
        }
        if (!rv::BilinearSpec::finite(rv::BilinearCase<double>{ray, s})) continue;
        const auto a = rv::BilinearSpec::judge_surface(ray, s, q);
        const auto b = independent(ray, s, q);
        ++compared;
        const bool same = a.decision == b.decision && a.boundary == b.boundary &&
                          a.margin_bucket == b.margin_bucket &&
                          same_or_both_nan(a.t_double, b.t_double) &&
                          same_or_both_nan(a.t_float, b.t_float) &&
                          same_or_both_nan(a.other_double, b.other_double) &&
                          same_or_both_nan(a.other_float, b.other_float);
        if (!same) {
          ++disagreed;
          ADD_FAILURE() << cls << " scalar " << scalar << " index " << i << ": "
                        << describe_case<rv::BilinearSpec>(ray, s);
        }
      }
  std::cout << "bilinear oracles: " << compared << " cases compared, " << disagreed
            << " disagreements\n";
  EXPECT_GT(compared, 3000);
}

}  // namespace
