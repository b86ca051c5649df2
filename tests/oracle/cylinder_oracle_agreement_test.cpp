// The two cylinder oracles, written independently (CGAL interval filter + GMP + MPFR;
// Boost.Multiprecision alone), agree on every decision, boundary kind, part, margin
// bucket, correctly rounded t and other end (bit for bit, signed zeros included) and
// exact X and Z, on adversarial cases: every class of the campaign generators (exact
// tangents, rays in a cap's plane, rays through the rim, origins on the surface) moved
// by a few ULPs, extreme magnitudes (log-uniform over 2^-300..2^300) and raw finite bit
// patterns. The primary runs twice: through its filter and exactly.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <string>

#include "oracle/cylinder_oracle.hpp"
#include "oracle/cylinder_oracle_mp.hpp"
#include "rayrobust/fp/fp.hpp"
#include "rayrobust/verify/families/cylinder.hpp"
#include "tests/oracle/agreement.hpp"
#include "tests/support/test_support.hpp"

namespace ro = rayrobust::oracle;
namespace rg = rayrobust::geom;
namespace rv = rayrobust::verify;

namespace {

using rayrobust::test::hex;
using namespace ro::test;  // tests/oracle/agreement.hpp
using V = rg::Vec3<double>;

void expect_agreement(const rg::Ray<double>& ray, const rg::Cylinder<double>& cyl) {
  RC_PRE(rg::all_finite(ray.origin) && rg::all_finite(ray.direction) && rg::all_finite(cyl.base) &&
         rg::all_finite(cyl.axis) && std::isfinite(cyl.radius));
  RC_LOG() << "p=" << hex(ray.origin) << " u=" << hex(ray.direction) << " a=" << hex(cyl.base)
           << " w=" << hex(cyl.axis) << " r=" << hex(cyl.radius) << "\n";
  const ro::Request exact = ro::test::exact_request();
  const auto a = ro::judge_cylinder(ray, cyl, exact);
  const auto f = ro::judge_cylinder(ray, cyl);
  const auto b = ro::mp::judge_cylinder(ray, cyl, exact);
  ro::test::assert_agreement(b, {&f, &a},
                             [](const auto& x, const auto& y) { RC_ASSERT(x.part == y.part); });
  RC_ASSERT(a.x_exact == b.x_exact);
  RC_ASSERT(a.z_exact == b.z_exact);
  RC_TAG(ro::test::decision_tag(b));
}

void generated(std::string_view cls) {
  ro::test::expect_agreement_on_class(
      cls,
      [](auto type, auto... at) {
        return rv::generate_cylinder_case<typename decltype(type)::type>(at...);
      },
      [](const auto& c) { return c.cylinder; }, expect_agreement);
}

}  // namespace

RC_GTEST_PROP(CylinderOracleAgreement, Generic, ()) { generated("generic"); }
RC_GTEST_PROP(CylinderOracleAgreement, Grazing, ()) { generated("grazing"); }
RC_GTEST_PROP(CylinderOracleAgreement, ParallelPlane, ()) { generated("parallel_plane"); }
RC_GTEST_PROP(CylinderOracleAgreement, NearEdge, ()) { generated("near_edge"); }
RC_GTEST_PROP(CylinderOracleAgreement, InsideOrigin, ()) { generated("inside_origin"); }
RC_GTEST_PROP(CylinderOracleAgreement, FarOrigin, ()) { generated("far_origin"); }
RC_GTEST_PROP(CylinderOracleAgreement, ExtremeScale, ()) { generated("extreme_scale"); }

RC_GTEST_PROP(CylinderOracleAgreement, ExtremeMagnitudes, ()) {
  expect_agreement({extreme_vector(), extreme_vector()},
                   {extreme_vector(), extreme_vector(), extreme()});
}

RC_GTEST_PROP(CylinderOracleAgreement, RawFiniteBitPatterns, ()) {
  const V p = raw_finite_vector();
  const V a = uniform(0, 2) == 0 ? p : raw_finite_vector();  // origin on the base, sometimes
  expect_agreement({p, raw_finite_vector()}, {a, raw_finite_vector(), raw_finite()});
}
