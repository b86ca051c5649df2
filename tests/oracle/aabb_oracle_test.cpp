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
using namespace ro::test;  // tests/oracle/agreement.hpp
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

// ---------------------------------------------------------------------------
// Agreement.

void expect_agreement(const rg::Ray<double>& ray, const Box& box) {
  RC_PRE(rg::all_finite(ray.origin) && rg::all_finite(ray.direction) && rg::all_finite(box.lo) &&
         rg::all_finite(box.hi));
  RC_LOG() << "p=" << hex(ray.origin) << " u=" << hex(ray.direction) << " lo=" << hex(box.lo)
           << " hi=" << hex(box.hi) << "\n";
  const ro::Request exact = ro::test::exact_request();
  const auto a = ro::judge_aabb(ray, box, exact);
  const auto f = ro::judge_aabb(ray, box);
  const auto b = ro::mp::judge_aabb(ray, box, exact);
  ro::test::assert_agreement(b, {&f, &a}, [](const auto& x, const auto& y) {
    RC_ASSERT(x.axis == y.axis);
    RC_ASSERT(x.entering == y.entering);
  });
  RC_ASSERT(a.lo_exact == b.lo_exact);
  RC_ASSERT(a.hi_exact == b.hi_exact);
  RC_TAG(ro::test::decision_tag(b));
}

void generated(std::string_view cls) {
  ro::test::expect_agreement_on_class(
      cls,
      [](auto type, auto... at) {
        return rv::generate_aabb_case<typename decltype(type)::type>(at...);
      },
      [](const auto& c) { return c.box; }, expect_agreement);
}

}  // namespace

RC_GTEST_PROP(AabbOracleAgreement, Generic, ()) { generated("generic"); }
RC_GTEST_PROP(AabbOracleAgreement, Grazing, ()) { generated("grazing"); }
RC_GTEST_PROP(AabbOracleAgreement, ParallelPlane, ()) { generated("parallel_plane"); }
RC_GTEST_PROP(AabbOracleAgreement, InsideOrigin, ()) { generated("inside_origin"); }
RC_GTEST_PROP(AabbOracleAgreement, FarOrigin, ()) { generated("far_origin"); }
RC_GTEST_PROP(AabbOracleAgreement, ExtremeScale, ()) { generated("extreme_scale"); }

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
