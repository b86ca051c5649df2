// The two ray-ball oracles agree (every decision, boundary kind, root, margin bucket,
// correctly rounded t and other root, bit for bit, and the exact X and Z) on every class
// of the campaign generators moved by a few ULPs, on zero radii at extreme magnitudes and
// on raw finite bit patterns. The primary runs three times: through its filter, from its
// ring stage, and exactly.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <string>

#include "oracle/bsphere_verdict.hpp"
#include "rayrobust/verify/families/bsphere.hpp"
#include "tests/oracle/agreement.hpp"

namespace {

using namespace rayrobust::oracle::test;  // tests/oracle/agreement.hpp

using Case = RayCase<rg::Sphere<double>>;

const auto expect = agreement_check<rv::BsphereSpec>(
    ro::judge_bsphere, ro::mp::judge_bsphere, members(&ro::SphereVerdict::root),
    members(&ro::SphereVerdict::x_exact, &ro::SphereVerdict::z_exact));

void expect_agreement(const Case& k) { expect(k.ray, k.shape); }

RAYROBUST_AGREEMENT_ON_CAMPAIGN_CLASSES(BsphereAgreement, rv::BsphereSpec, expect);

// A zero radius at extreme magnitudes: the point, and a ray through it (exactly, when the
// product t u is exact) or near it.
Case extreme_point() {
  Case k{{extreme_vector(), extreme_vector()}, {extreme_vector(), 0.0}};
  if (*rc::gen::element(0, 1)) k.ray.origin = k.shape.centre - 2.0 * k.ray.direction;
  return k;
}
Case raw_case() { return raw_finite_case<rv::BsphereSpec>(); }
Case raw_point() {
  Case k = raw_finite_case<rv::BsphereSpec>();
  k.shape.radius = 0;
  return k;
}
const NamedGenerator<Case> generators[] = {
    {"extreme_point", extreme_point}, {"raw", raw_case}, {"raw_point", raw_point}};
RAYROBUST_AGREEMENT_ON_GENERATORS(BsphereGenerators, Case, generators, expect_agreement);

}  // namespace
