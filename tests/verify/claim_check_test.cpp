// Tests for rayrobust/verify/claim_check.hpp: which classes a claim covers, by family.
#include "rayrobust/verify/claim_check.hpp"

#include <gtest/gtest.h>

#include "rayrobust/policy/policy.hpp"

namespace rv = rayrobust::verify;
namespace rp = rayrobust::policy;

static_assert(rv::claim_covers_class("*", "secondary", "sphere"));
static_assert(rv::claim_covers_class("generic,secondary", "secondary", "sphere"));
static_assert(rv::claim_covers_class("triangle:secondary", "secondary", "triangle"));
static_assert(!rv::claim_covers_class("triangle:secondary", "secondary", "sphere"));
static_assert(!rv::claim_covers_class("triangle:secondary", "secondary"));
static_assert(!rv::claim_covers_class("triangle:secondary", "generic", "triangle"));

// The flat-primitive claims speak of the triangle's secondary class only: the sphere's
// is measured, not claimed (its error-box claim excepted).
TEST(ClaimCheck, PolicyClaimsAreScopedByFamily) {
  EXPECT_TRUE(rv::claim_covers_class(rp::claims::no_self_hit.classes, "secondary", "triangle"));
  EXPECT_FALSE(rv::claim_covers_class(rp::claims::no_self_hit.classes, "secondary", "sphere"));
  for (const auto& c : rp::counter_claims_of(rp::Kind::offset_error_bound)) {
    const bool sphere = c.name == "error_box_meets_sphere";
    EXPECT_EQ(rv::claim_covers_class(c.classes, "secondary", "sphere"), sphere) << c.name;
    EXPECT_EQ(rv::claim_covers_class(c.classes, "secondary", "triangle"), !sphere) << c.name;
  }
}
