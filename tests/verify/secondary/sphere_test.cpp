// Properties of verify/secondary/sphere.hpp on generated cases, and of the exact sphere
// checks it reads (oracle/secondary_oracle.hpp): where pbrt-v4's reprojection and
// offset put a spawned origin, what the generator promises, and that a case survives its
// JSON form.
#include "rayrobust/verify/secondary/sphere.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "oracle/secondary_oracle.hpp"
#include "oracle/sphere_oracle.hpp"
#include "rayrobust/kernels/sphere_variants.hpp"
#include "rayrobust/policy/offset.hpp"
#include "verify/secondary/secondary_test_util.hpp"

using namespace rayrobust::verify::secondary::testing;  // rv, rs, rk, ro, rp, rg and helpers
using Sphere = rs::SphereSurface;
using rayrobust::geom::convert;

namespace {

template <class T>
void offset_error_bound_leaves_for_the_right_side() {
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const auto index = *rc::gen::inRange<std::uint64_t>(0, 1512);
  const auto c = rv::secondary::generate<rv::secondary::SphereSurface, T>(seed, index);
  RC_CLASSIFY(c.spawn == rv::SpawnKind::transmit, "transmit");
  const auto sphere = convert<double>(c.surface);
  for (const auto& v : rk::sphere_variants) {
    const auto s = rs::spawn(c, v.name);
    RC_ASSERT(s.primary_hit);
    // The box around the reprojected point meets the sphere (exact).
    RC_ASSERT(
        ro::error_box_meets_sphere(sphere, convert<double>(s.boxed.p), convert<double>(s.err)));
    const auto r = rs::defend(c, s, v.name, {rp::Kind::offset_error_bound, 0});
    // Outside the sphere for reflection and shadow rays, inside for transmission (exact).
    const int want = c.spawn == rv::SpawnKind::transmit ? -1 : 1;
    RC_ASSERT(ro::sphere_side(sphere, convert<double>(r.ray.origin)) == want);
    RC_ASSERT(r.origin_side == 1);
  }
}

RC_GTEST_PROP(SphereSecondary, OffsetErrorBoundOriginLiesOnTheSideTheRayLeavesForFloat, ()) {
  offset_error_bound_leaves_for_the_right_side<float>();
}
RC_GTEST_PROP(SphereSecondary, OffsetErrorBoundOriginLiesOnTheSideTheRayLeavesForDouble, ()) {
  offset_error_bound_leaves_for_the_right_side<double>();
}

// The generator: the primary ray starts outside; the inner shell is met by the exact
// primary ray (its chord passes inside it); the light is outside the enclosing shell.
template <class T>
void generated_cases_are_as_described() {
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const auto index = *rc::gen::inRange<std::uint64_t>(0, 1512);
  const auto c = rv::secondary::generate<rv::secondary::SphereSurface, T>(seed, index);
  const auto sphere = convert<double>(c.surface);
  RC_ASSERT(ro::sphere_side(sphere, convert<double>(c.primary.origin)) == 1);
  const auto v = ro::judge_sphere(convert<double>(c.primary), sphere);
  RC_ASSERT(v.decision == ro::Decision::hit && v.root == 1);
  if (c.nearby == rv::NearbyKind::shell) {
    RC_ASSERT(c.spawn == rv::SpawnKind::transmit);
    RC_ASSERT(c.near_surface.radius < c.surface.radius);
    RC_ASSERT(
        ro::judge_sphere(convert<double>(c.primary), convert<double>(c.near_surface)).decision ==
        ro::Decision::hit);
  }
  if (c.nearby == rv::NearbyKind::enclosing) RC_ASSERT(c.near_surface.radius > c.surface.radius);
  if (c.spawn == rv::SpawnKind::shadow) {
    const auto outer = c.nearby == rv::NearbyKind::enclosing ? c.near_surface : c.surface;
    RC_ASSERT(ro::sphere_side(convert<double>(outer), convert<double>(c.light)) == 1);
  }
}

RC_GTEST_PROP(SphereSecondary, GeneratedCasesAreAsDescribedFloat, ()) {
  generated_cases_are_as_described<float>();
}
RC_GTEST_PROP(SphereSecondary, GeneratedCasesAreAsDescribedDouble, ()) {
  generated_cases_are_as_described<double>();
}

// The deliberately wrong side re-enters the sphere it left: self-hits are found.
TEST(SphereSecondary, WrongOffsetSideSelfHits) {
  const auto [spawned, self_hits] =
      rs::testing::count_self_hits<Sphere>(1, 54, "sphere.press", {rp::Kind::wrong_offset_side, 0});
  EXPECT_EQ(spawned, 54u);  // every primary ray of the class hits (GeneratedCasesAreAsDescribed)
  EXPECT_GT(self_hits, 27u);
}

TEST(SphereSecondary, CaseJsonReplays) {
  for (std::uint64_t i : {0u, 20u, 40u, 60u, 100u}) {
    const auto j = rv::secondary::case_to_json(
        rv::secondary::generate<rv::secondary::SphereSurface, double>(7, i), {7, "secondary", i});
    ASSERT_TRUE(rv::secondary::is_case<rv::secondary::SphereSurface>(j));
    EXPECT_NE(rs::testing::replayed<Sphere>(j).find("offset_error_bound"), std::string::npos);
  }
}

// The exact checks on hand cases: the unit sphere at (2, 0, 0).
TEST(SecondaryOracle, SphereSideAndErrorBox) {
  const rayrobust::geom::Sphere<double> s{{2, 0, 0}, 1};
  EXPECT_EQ(ro::sphere_side(s, {3, 0, 0}), 0);
  EXPECT_EQ(ro::sphere_side(s, {std::nextafter(3.0, 4.0), 0, 0}), 1);
  EXPECT_EQ(ro::sphere_side(s, {std::nextafter(3.0, 2.0), 0, 0}), -1);
  EXPECT_EQ(ro::sphere_side(s, {2, 0, 0}), -1);
  // A box around the centre, inside the ball, misses the surface; one reaching it meets.
  EXPECT_FALSE(ro::error_box_meets_sphere(s, {2, 0, 0}, {0.5, 0.5, 0.5}));
  EXPECT_TRUE(ro::error_box_meets_sphere(s, {2, 0, 0}, {1, 0, 0}));
  // A box just outside: its nearest corner is at distance 1 + 2^-40.
  EXPECT_FALSE(ro::error_box_meets_sphere(s, {3 + 0x1p-39, 0, 0}, {0x1p-40, 0, 0}));
  EXPECT_TRUE(ro::error_box_meets_sphere(s, {3 + 0x1p-40, 0, 0}, {0x1p-40, 0, 0}));
  // A box enclosing the whole ball meets it.
  EXPECT_TRUE(ro::error_box_meets_sphere(s, {2, 0, 0}, {2, 2, 2}));
}

}  // namespace
