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

namespace {

using namespace rayrobust::oracle::test;  // tests/oracle/agreement.hpp

// The core fields, the part, and the exact X and Z of the side's quadratic.
const auto expect_agreement = agreement_check<rv::CylinderSpec>(
    ro::judge_cylinder, ro::mp::judge_cylinder, members(&ro::CylinderVerdict::part),
    members(&ro::CylinderVerdict::x_exact, &ro::CylinderVerdict::z_exact));

}  // namespace

// Every class of the campaign generators, one test a class.
RAYROBUST_AGREEMENT_ON_CAMPAIGN_CLASSES(CylinderOracleAgreementOnClass, rv::CylinderSpec,
                                        expect_agreement);

RC_GTEST_PROP(CylinderOracleAgreement, ExtremeMagnitudes, ()) {
  expect_agreement({extreme_vector(), extreme_vector()},
                   {extreme_vector(), extreme_vector(), extreme()});
}

RC_GTEST_PROP(CylinderOracleAgreement, RawFiniteBitPatterns, ()) {
  const V p = raw_finite_vector();
  const V a = uniform(0, 2) == 0 ? p : raw_finite_vector();  // origin on the base, sometimes
  expect_agreement({p, raw_finite_vector()}, {a, raw_finite_vector(), raw_finite()});
}
