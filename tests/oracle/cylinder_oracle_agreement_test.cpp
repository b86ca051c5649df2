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
using V = rg::Vec3<double>;

void expect_agreement(const rg::Ray<double>& ray, const rg::Cylinder<double>& cyl) {
  RC_PRE(rg::all_finite(ray.origin) && rg::all_finite(ray.direction) && rg::all_finite(cyl.base) &&
         rg::all_finite(cyl.axis) && std::isfinite(cyl.radius));
  RC_LOG() << "p=" << hex(ray.origin) << " u=" << hex(ray.direction) << " a=" << hex(cyl.base)
           << " w=" << hex(cyl.axis) << " r=" << hex(cyl.radius) << "\n";
  ro::Request exact;
  exact.exact_strings = true;
  const auto a = ro::judge_cylinder(ray, cyl, exact);
  const auto f = ro::judge_cylinder(ray, cyl);
  const auto b = ro::mp::judge_cylinder(ray, cyl, exact);
  ro::test::assert_agreement(b, {&f, &a},
                             [](const auto& x, const auto& y) { RC_ASSERT(x.part == y.part); });
  RC_ASSERT(a.x_exact == b.x_exact);
  RC_ASSERT(a.z_exact == b.z_exact);
  RC_TAG(std::string(ro::to_string(b.decision)) + "/" + ro::to_string(b.boundary));
}

template <class T>
T uniform(T lo, T hi) {
  return *rc::gen::resize(rc::kNominalSize, rc::gen::inRange<T>(lo, hi));
}

// A generated case of class `cls`, in double and rounded to float, and its ray moved by
// up to 4 ULPs in one origin and one direction coordinate.
void generated(std::string_view cls) {
  const auto seed = *rc::gen::arbitrary<std::uint32_t>();
  const auto index = uniform<std::uint64_t>(0, 1u << 20);
  const auto d = rv::generate_cylinder_case<double>(seed, cls, index);
  const auto f = rv::generate_cylinder_case<float>(seed, cls, index);
  expect_agreement(d.ray, d.cylinder);
  expect_agreement(rg::convert<double>(f.ray), rg::convert<double>(f.cylinder));
  rg::Ray<double> c = d.ray;
  const auto i = static_cast<std::size_t>(uniform(0, 3)),
             j = static_cast<std::size_t>(uniform(0, 3));
  c.origin[i] = rayrobust::fp::step_ulps(c.origin[i], uniform(-4, 5));
  c.direction[j] = rayrobust::fp::step_ulps(c.direction[j], uniform(-4, 5));
  expect_agreement(c, d.cylinder);
}

double extreme() {
  if (uniform(0, 8) == 0) return 0.0;
  const double m =
      std::ldexp(static_cast<double>(uniform<std::int64_t>(1, std::int64_t{1} << 53)), -53);
  return (uniform(0, 2) ? -1 : 1) * std::ldexp(m, uniform(-300, 301));
}
V extreme_vector() { return {extreme(), extreme(), extreme()}; }

double raw() {
  for (;;) {
    const double x = std::bit_cast<double>(
        *rc::gen::resize(rc::kNominalSize, rc::gen::arbitrary<std::uint64_t>()));
    if (std::isfinite(x)) return x;
  }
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
  const V p{raw(), raw(), raw()};
  const V a = uniform(0, 2) == 0 ? p : V{raw(), raw(), raw()};  // origin on the base, sometimes
  expect_agreement({p, {raw(), raw(), raw()}}, {a, {raw(), raw(), raw()}, raw()});
}
