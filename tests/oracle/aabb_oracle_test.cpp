// The two ray-box oracles (the contract is oracle/aabb_verdict.hpp): hand-made exact
// cases on the box [-1, 1]^3, every decision and boundary kind, exact margin buckets and
// correctly rounded t, each checked on both oracles; then their agreement (every
// decision, boundary kind, axis, margin bucket, correctly rounded t and other end, bit
// for bit, and the exact lo and hi) on every class of the campaign generators moved by
// a few ULPs, on extreme magnitudes and on raw finite bit patterns. The primary runs
// twice: through its filter and exactly.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "oracle/aabb_verdict.hpp"
#include "rayrobust/fp/fp.hpp"
#include "rayrobust/verify/families/aabb.hpp"
#include "tests/oracle/agreement.hpp"
#include "tests/oracle/hand_cases.hpp"
#include "tests/support/test_support.hpp"

namespace ro = rayrobust::oracle;
namespace rg = rayrobust::geom;
namespace rv = rayrobust::verify;

namespace {

using ro::BoundaryKind;
using ro::Decision;
using namespace ro::test;  // tests/oracle/agreement.hpp
using Box = rg::Aabb<double>;

const Box unit_box{{-1, -1, -1}, {1, 1, 1}};

// ---------------------------------------------------------------------------
// Hand cases, on both oracles: judge(p, u) calls `check` with each verdict.

template <class Check>
void on_both(V p, V u, const Box& box, Check&& check) {
  ro::Request r;
  r.exact_strings = true;
  {
    SCOPED_TRACE("primary, exact");
    check(ro::judge_aabb({p, u}, box, r));
  }
  {
    SCOPED_TRACE("independent");
    check(ro::mp::judge_aabb({p, u}, box, r));
  }
  SCOPED_TRACE("primary, filtered");
  check(ro::judge_aabb({p, u}, box));
}

// The hits, as a table (tests/oracle/hand_cases.hpp): the core fields, and the axis of
// the face the ray meets at t and whether it enters there.
struct AabbHit {
  int axis;
  bool entering;
};
std::vector<HandCase<Box, AabbHit>> hand_hits() {
  return {
      // Through x = -1 at t = 1 and out at 2: the gap 1/3, slacks 2/4 and 4/4, depths of y
      // (0.75 / 1.25) and z (0.5 / 1.5 = 1/3): bucket -2.
      {"entering_hit",
       {{-3, 0.25, 0.5}, {2, 0, 0}},
       unit_box,
       {0, true},
       {Decision::hit, BoundaryKind::none, -2, 1, 1, 2}},
      // From inside, out through z = 1 at t = 1/6, correctly rounded; in at -1/2 behind.
      // The depth: z's slack 0.5 / 1.5.
      {"leaving_hit",
       {{0, 0, 0.5}, {0, 0, 3}},
       unit_box,
       {2, false},
       {Decision::hit, BoundaryKind::none, -2, 1.0 / 6, 1.0f / 6, -0.5}},
  };
}

TEST(AabbOracle, EnteringAndLeavingHits) {
  const auto on = [](auto judge) {
    return [=](const auto& c, const ro::Request& r) { return judge(c.ray, c.shape, r); };
  };
  const auto check = [](const auto& c, const ro::AabbVerdict& v, bool) {
    expect_core(c.expected, v);
    EXPECT_EQ(v.axis, c.extra.axis);
    EXPECT_EQ(v.entering, c.extra.entering);
  };
  for_each_hand_case(hand_hits(), both_paths, on(ro::judge_aabb), check);  // the primary
  for_each_hand_case(hand_hits(), {true}, on(ro::mp::judge_aabb), check);  // the independent
}

TEST(AabbOracle, Misses) {
  on_both({3, 0, 0}, {1, 0, 0}, unit_box, [](const ro::AabbVerdict& v) {
    EXPECT_EQ(v.decision, Decision::miss);  // behind: slack of x = 1, 2 / 4
    EXPECT_EQ(v.margin_bucket, -1);
    EXPECT_LT(v.margin, 0);
  });
  on_both({-3, 0, 0}, {1, 2, 0}, unit_box, [](const ro::AabbVerdict& v) {
    EXPECT_EQ(v.decision, Decision::miss);  // beside: I = [2, 1/2], gap 1.5 / 2.5
    EXPECT_EQ(v.margin_bucket, -1);
  });
  on_both({-3, 2, 0}, {1, 0, 0}, unit_box, [](const ro::AabbVerdict& v) {
    EXPECT_EQ(v.decision, Decision::miss);  // parallel outside: depth 1 / 3
    EXPECT_EQ(v.margin_bucket, -2);
    EXPECT_TRUE(v.lo_exact.empty());
  });
}

TEST(AabbOracle, RayInASlabPlaneHitsWithZeroMargin) {
  for (const double uy : {0.0, -0.0})
    on_both({-3, 1, 0}, {1, uy, 0}, unit_box, [](const ro::AabbVerdict& v) {
      EXPECT_EQ(v.decision, Decision::hit);
      EXPECT_EQ(v.t_double, 2.0);
      EXPECT_EQ(v.margin_bucket, ro::zero_margin_bucket);
    });
}

TEST(AabbOracle, TouchesAndThroughAnEdge) {
  on_both({-2, 0, 0}, {1, 0, 1}, unit_box, [](const ro::AabbVerdict& v) {
    EXPECT_EQ(v.decision, Decision::boundary);
    EXPECT_EQ(v.boundary, BoundaryKind::edge);
    EXPECT_EQ(v.t_double, 1.0);
  });
  on_both({-2, 2, 0}, {1, -1, 1}, unit_box, [](const ro::AabbVerdict& v) {
    EXPECT_EQ(v.boundary, BoundaryKind::vertex);
    EXPECT_EQ(v.t_float, 1.0f);
  });
  on_both({-2, 0, 2}, {1, 0, -1}, unit_box, [](const ro::AabbVerdict& v) {
    EXPECT_EQ(v.decision, Decision::hit);  // through the edge into the interior
    EXPECT_EQ(v.axis, 0);                  // x and z tie: the smaller axis
    EXPECT_EQ(v.t_double, 1.0);
  });
  ro::Request strings;
  strings.exact_strings = true;
  for (const auto& v : {ro::judge_aabb({{-2, 0, 2}, {1, 0, -1}}, unit_box, strings),
                        ro::mp::judge_aabb({{-2, 0, 2}, {1, 0, -1}}, unit_box, strings)}) {
    EXPECT_EQ(v.lo_exact, "1");  // x and z: [1, 3]
    EXPECT_EQ(v.hi_exact, "3");
  }
  on_both({0, 0, 2}, {1, 0, 1}, unit_box, [](const ro::AabbVerdict& v) {
    EXPECT_EQ(v.decision, Decision::miss);  // a touch behind the origin is a miss
  });
}

TEST(AabbOracle, OriginOnTheSurfaceAndDegenerateCases) {
  on_both({1, 0, 0}, {-1, 0, 0}, unit_box, [](const ro::AabbVerdict& v) {
    EXPECT_EQ(v.boundary, BoundaryKind::origin);
    EXPECT_EQ(v.t_double, 0.0);
  });
  on_both({-3, 0, 0}, {0, 0, 0}, unit_box,
          [](const ro::AabbVerdict& v) { EXPECT_EQ(v.boundary, BoundaryKind::degenerate); });
  on_both({-3, 0, 0}, {1, 0, 0}, Box{{1, 1, 1}, {-1, -1, -1}}, [](const ro::AabbVerdict& v) {
    EXPECT_EQ(v.boundary, BoundaryKind::degenerate);  // empty
  });
  on_both({0, 0, -1}, {0, 0, 1}, Box{{-1, -1, 0}, {1, 1, 0}}, [](const ro::AabbVerdict& v) {
    EXPECT_EQ(v.boundary, BoundaryKind::degenerate);  // a flat box crossed at one point
    EXPECT_EQ(v.t_double, 1.0);
  });
}

// ---------------------------------------------------------------------------
// Agreement.

// The core fields, the axis and whether it enters, and the exact ends of the interval.
const auto expect_agreement = agreement_check<rv::AabbSpec>(
    ro::judge_aabb, ro::mp::judge_aabb, members(&ro::AabbVerdict::axis, &ro::AabbVerdict::entering),
    members(&ro::AabbVerdict::lo_exact, &ro::AabbVerdict::hi_exact));

}  // namespace

// Every class of the campaign generators, one test a class.
RAYROBUST_AGREEMENT_ON_CAMPAIGN_CLASSES(AabbOracleAgreementOnClass, rv::AabbSpec, expect_agreement);

RC_GTEST_PROP(AabbOracleAgreement, ExtremeMagnitudes, ()) {
  expect_agreement({extreme_vector(), extreme_vector()}, {extreme_vector(), extreme_vector()});
}

RC_GTEST_PROP(AabbOracleAgreement, RawFiniteBitPatterns, ()) {
  const V p = raw_finite_vector();
  // The origin on a corner's planes, sometimes; a zero direction component, sometimes.
  // Ordered corners (a non-empty box), mostly.
  const V lo = uniform(0, 2) == 0 ? p : raw_finite_vector(), q = raw_finite_vector();
  V u = raw_finite_vector();
  if (uniform(0, 2) == 0) u[static_cast<std::size_t>(uniform(0, 3))] = 0;
  Box box{lo, q};
  if (uniform(0, 4) != 0)
    for (std::size_t k = 0; k < 3; ++k) {
      box.lo[k] = std::min(lo[k], q[k]);
      box.hi[k] = std::max(lo[k], q[k]);
    }
  expect_agreement({p, u}, box);
}
