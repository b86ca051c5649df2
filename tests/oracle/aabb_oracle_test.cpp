// The two ray-box oracles (the contract is oracle/aabb_verdict.hpp): hand-made exact
// cases on the box [-1, 1]^3, every decision and boundary kind, exact margin buckets and
// correctly rounded t, each checked on both oracles.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>

#include "oracle/aabb_verdict.hpp"
#include "rayrobust/fp/fp.hpp"
#include "rayrobust/verify/families/aabb.hpp"
#include "tests/oracle/agreement.hpp"
#include "tests/support/test_support.hpp"

namespace ro = rayrobust::oracle;
namespace rg = rayrobust::geom;
namespace rv = rayrobust::verify;

namespace {

using rayrobust::test::hex;
using ro::BoundaryKind;
using ro::Decision;
using V = rg::Vec3<double>;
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

TEST(AabbOracle, EnteringHit) {
  on_both({-3, 0.25, 0.5}, {2, 0, 0}, unit_box, [](const ro::AabbVerdict& v) {
    EXPECT_EQ(v.decision, Decision::hit);
    EXPECT_TRUE(v.entering);
    EXPECT_EQ(v.axis, 0);
    EXPECT_EQ(v.t_double, 1.0);
    EXPECT_EQ(v.t_float, 1.0f);
    EXPECT_EQ(v.other_double, 2.0);
    // gap 1/3, slacks 2/4 and 4/4, depths of y (0.75 / 1.25) and z (0.5 / 1.5 = 1/3).
    EXPECT_EQ(v.margin_bucket, -2);
  });
}

TEST(AabbOracle, LeavingHitIsCorrectlyRounded) {
  on_both({0, 0, 0.5}, {0, 0, 3}, unit_box, [](const ro::AabbVerdict& v) {
    EXPECT_EQ(v.decision, Decision::hit);
    EXPECT_FALSE(v.entering);
    EXPECT_EQ(v.axis, 2);
    EXPECT_EQ(v.t_double, 1.0 / 6);
    EXPECT_EQ(v.t_float, 1.0f / 6);
    EXPECT_EQ(v.other_double, -0.5);
    EXPECT_EQ(v.margin_bucket, -2);  // depth: z's slack 0.5 / 1.5
  });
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

}  // namespace
