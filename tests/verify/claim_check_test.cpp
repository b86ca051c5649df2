// Tests for rayrobust/verify/claim_check.hpp: which classes a claim covers, by family.
#include "rayrobust/verify/claim_check.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <string>

#include "rayrobust/policy/policy.hpp"
#include "rayrobust/verify/campaign.hpp"
#include "rayrobust/verify/tally.hpp"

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

// tolerance_bounded's margin scales with the policy's parameter (Claim::param_margin): at
// eps = 2^-6 it covers |margin| >= 1.25 eps, i.e. the buckets from -5 up (2^-5 >= 1.25 eps >
// 2^-6), so a false hit in bucket -6 (outside by less than 2 eps) is the tolerance's accepted
// cost and one in bucket -5 breaks it.
TEST(ClaimCheck, ToleranceBoundedScalesWithThePolicysParameter) {
  const auto with_false_hit_at = [](int bucket) {
    rv::Tally t;
    t.kernel = "triangle.woop_watertight";
    t.scalar = "double";
    t.cls = "near_edge";
    t.policy = std::string(rp::name(rp::Kind::edge_tolerance));
    t.param = 0x1p-6;
    t.add(rv::Outcome::false_hit, bucket, 0);
    t.add(rv::Outcome::correct_hit, 0, 0);
    return t;
  };
  const auto broken = [](const rv::Tally& t) {
    for (const auto& r : rv::evaluate_claims({t}, {"triangle.woop_watertight"}))
      if (r.claim == rp::claims::tolerance_bounded.name)
        return std::optional<std::uint64_t>(r.broken);
    return std::optional<std::uint64_t>();
  };
  ASSERT_TRUE(broken(with_false_hit_at(-6)).has_value());
  EXPECT_EQ(*broken(with_false_hit_at(-6)), 0u);
  EXPECT_EQ(*broken(with_false_hit_at(-5)), 1u);
  EXPECT_EQ(*broken(with_false_hit_at(-4)), 1u);
  // Without the scaling (eps below 2^-12) 2^-10 is the threshold.
  auto small = with_false_hit_at(-10);
  small.param = 0x1p-14;
  EXPECT_EQ(*broken(small), 1u);
  small = with_false_hit_at(-11);
  small.param = 0x1p-14;
  EXPECT_EQ(*broken(small), 0u);
}
