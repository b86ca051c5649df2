// The two ray-box oracles' agreement (every decision, boundary kind, axis, margin
// bucket, correctly rounded t and other end, bit for bit, and the exact lo and hi) on every
// class of the campaign generators moved by a few ULPs, on extreme magnitudes and on raw
// finite bit patterns. The primary runs twice: through its filter and exactly.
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
