// The two ray-oriented box oracles (the slab-set judges of oracle/slab_set.hpp on an
// oriented box, oracle/obb_verdict.hpp): hand cases on the diamond |x + y| <= 1,
// |y - x| <= 1, |z| <= 1 (exact unnormalised axes) on both oracles, every decision and
// boundary kind, with exact buckets and t; the slab-set judge on the coordinate axes
// against the aabb oracle (a separate exact oracle of the same box) on every aabb class;
// then the two oracles' agreement on every obb class, on extreme magnitudes and on raw
// finite bit patterns.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "oracle/aabb_verdict.hpp"
#include "oracle/obb_verdict.hpp"
#include "rayrobust/verify/families/aabb.hpp"
#include "rayrobust/verify/families/obb.hpp"
#include "tests/oracle/agreement.hpp"
#include "tests/oracle/hand_cases.hpp"
#include "tests/oracle/slab_set_hand_cases.hpp"
#include "tests/support/test_support.hpp"

namespace ro = rayrobust::oracle;
namespace rg = rayrobust::geom;
namespace rv = rayrobust::verify;

namespace {

using ro::BoundaryKind;
using ro::Decision;
using namespace ro::test;  // tests/oracle/agreement.hpp
using Box = rg::Obb<double>;
constexpr int zero = ro::zero_margin_bucket;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

const Box diamond{{0, 0, 0}, {V{1, 1, 0}, V{-1, 1, 0}, V{0, 0, 1}}, {1, 1, 1}};

std::vector<HandCase<Box, SlabHit>> hand_cases() {
  return {
      // Along x at y = 1/4: into y - x <= 1 at t = 9/4 (slab 1), out of x + y <= 1 at 15/4;
      // the gap 1.5 / 6: bucket -2 (the slacks 2.25 / 4.25 and 3.75 / 4.25 are above it).
      {"entering",
       {{-3, 0.25, 0}, {1, 0, 0}},
       diamond,
       {1, true},
       {Decision::hit, BoundaryKind::none, -2, 2.25, 2.25f, 3.75}},
      // From the centre up: out through z = 1 at 1/2; depths 1 (x + y, y - x), 1 (z).
      {"leaving",
       {{0, 0, 0}, {0, 0, 2}},
       diamond,
       {2, false},
       {Decision::hit, BoundaryKind::none, 0, 0.5, 0.5f, -0.5}},
      // In the plane y - x = 1 (a_1 . u == 0, a_1 . p == 1): met on [2, 3] at margin 0.
      {"face_plane",
       {{-3, -2, 0.5}, {1, 1, 0}},
       diamond,
       {0, true},
       {Decision::hit, BoundaryKind::none, zero, 2, 2.0f, 3.0}},
      // Up the vertical edge x = -1, y = 0: only that edge is met, at t = 2.
      {"edge_touch",
       {{-1, -2, 0}, {0, 1, 0}},
       diamond,
       {-1, false},
       {Decision::boundary, BoundaryKind::edge, zero, 2, 2.0f}},
      // Through the corner (-1, 0, 1) of the prism, grazing it.
      {"vertex_touch",
       {{-1, -2, 3}, {0, 1, -1}},
       diamond,
       {-1, false},
       {Decision::boundary, BoundaryKind::vertex, zero, 2, 2.0f}},
      // From the edge x = 0, y = 1, heading in: the origin on the surface, out at 2.
      {"origin_on_edge",
       {{0, 1, 0}, {0, -1, 0}},
       diamond,
       {-1, false},
       {Decision::boundary, BoundaryKind::origin, zero, 0, 0.0f, 2.0}},
      // Behind: I = [-4, -2]; the far plane's slack 2 / 4: bucket -1.
      {"behind",
       {{3, 0, 0}, {1, 0, 0}},
       diamond,
       {-1, false},
       {Decision::miss, BoundaryKind::none, -1, nan, std::numeric_limits<float>::quiet_NaN()}},
      {"dependent_axes",
       {{-3, 0, 0}, {1, 0, 0}},
       Box{{0, 0, 0}, {V{1, 1, 0}, V{2, 2, 0}, V{0, 0, 1}}, {1, 1, 1}},
       {-1, false},
       {Decision::boundary, BoundaryKind::degenerate, zero, nan,
        std::numeric_limits<float>::quiet_NaN()}},
      {"negative_half",
       {{-3, 0, 0}, {1, 0, 0}},
       Box{{0, 0, 0}, diamond.axis, {1, -1, 1}},
       {-1, false},
       {Decision::boundary, BoundaryKind::degenerate, zero, nan,
        std::numeric_limits<float>::quiet_NaN()}},
  };
}

TEST(ObbOracle, HandCasesOnBothOracles) {
  check_slab_hand_cases(hand_cases(), ro::judge_obb, ro::mp::judge_obb);
}

// The slab set of the coordinate axes, anchored at the coordinate origin, is the
// axis-aligned box: both slab-set judges give the aabb oracles' verdicts (decision,
// boundary, t, the other end, the face), and their margins wherever the two margins are
// defined alike (all but the misses beside the box, whose slab-set margin also takes the
// planes' slacks and conditions). Two exact oracles of one set, written apart.
TEST(ObbOracle, AxisSlabSetsAreTheAabbOraclesVerdicts) {
  int compared = 0;
  for (const std::string_view cls : rv::aabb_classes) {
    SCOPED_TRACE(std::string(cls));
    for (std::uint64_t i = 0; i < 300; ++i) {
      const auto c = rv::AabbSpec::generate<double>(3, std::string(cls), i);
      if (!rv::AabbSpec::finite(c)) continue;
      ro::SlabSet set;
      set.count = 3;
      for (std::size_t k = 0; k < 3; ++k) {
        set.normal[k][k] = 1;
        set.lo[k] = c.box.lo[k];
        set.hi[k] = c.box.hi[k];
      }
      const ro::AabbVerdict a = ro::judge_aabb(c.ray, c.box);
      ro::Request exact;
      exact.exact_strings = true;
      for (const ro::SlabSetVerdict& o :
           {ro::judge_slab_set(c.ray, set, {}), ro::mp::judge_slab_set(c.ray, set, exact)}) {
        ASSERT_EQ(a.decision, o.decision) << i;
        ASSERT_EQ(a.boundary, o.boundary) << i;
        ASSERT_TRUE(rayrobust::test::same_or_both_nan(a.t_double, o.t_double)) << i;
        ASSERT_TRUE(rayrobust::test::same_or_both_nan(a.other_double, o.other_double)) << i;
        if (a.decision != Decision::miss) {
          ASSERT_EQ(a.axis, o.slab) << i;
          ASSERT_EQ(a.margin_bucket, o.margin_bucket) << i;
        }
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 3000);
}

const auto expect_agreement = agreement_check<rv::ObbSpec>(
    ro::judge_obb, ro::mp::judge_obb, members(&ro::ObbVerdict::slab, &ro::ObbVerdict::entering),
    members(&ro::ObbVerdict::lo_exact, &ro::ObbVerdict::hi_exact));

}  // namespace

RAYROBUST_AGREEMENT_ON_CAMPAIGN_CLASSES(ObbOracleAgreementOnClass, rv::ObbSpec, expect_agreement);

RC_GTEST_PROP(ObbOracleAgreement, ExtremeMagnitudes, ()) {
  expect_agreement({extreme_vector(), extreme_vector()},
                   Box{extreme_vector(),
                       {extreme_vector(), extreme_vector(), extreme_vector()},
                       extreme_vector()});
}

RC_GTEST_PROP(ObbOracleAgreement, RawFiniteBitPatterns, ()) {
  V u = raw_finite_vector();
  if (uniform(0, 2) == 0) u[static_cast<std::size_t>(uniform(0, 3))] = 0;
  Box box{raw_finite_vector(),
          {raw_finite_vector(), raw_finite_vector(), raw_finite_vector()},
          raw_finite_vector()};
  for (std::size_t k = 0; k < 3; ++k) box.half[k] = std::abs(box.half[k]);
  expect_agreement({raw_finite_vector(), u}, box);
}
