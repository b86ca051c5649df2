// Tests for rayrobust/kernels/bsphere.hpp and its defects.
//
// Hand-made cases use small dyadic coordinates, so every operation of every kernel is exact:
// the unit ball at the origin and the point ball (radius zero), for float and double. Each
// deliberately wrong variant is shown misbehaving on a pinned case. The derived error
// bounds of the conservative form are checked against the exact errors of its computed
// quantities on the campaign's own cases (where the standard model holds), and the robust
// form against the exact oracle: it never rejects a ray that meets the ball.
#include "rayrobust/kernels/bsphere.hpp"

#include <gmpxx.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "rayrobust/kernels/bsphere_variants.hpp"
#include "rayrobust/verify/families/bsphere.hpp"
#include "support/bounds_properties.hpp"
#include "support/kernel_support.hpp"

namespace rayrobust::kernels {

namespace {

using geom::Sphere;
using namespace test::kernel_test_names;  // Ray, Vec3, vec, hits_at, misses

template <class T>
constexpr Sphere<T> unit_ball{vec<T>(0, 0, 0), T(1)};
template <class T>
constexpr Sphere<T> point_ball{vec<T>(0, 0, 0), T(0)};

// Every correct variant's decision on one case: all must agree with `meets`.
template <class T>
void expect_all(const Vec3<T>& p, const Vec3<T>& u, const Sphere<T>& ball, bool meets) {
  for (const auto& v : bsphere_variants) {
    SCOPED_TRACE(std::string(v.name));
    EXPECT_EQ(v.template kernel<T>()(Ray<T>{p, u}, ball).hit, meets);
  }
}

template <class T>
using BsphereKernelTest = test::ScalarTest<T>;
TYPED_TEST_SUITE(BsphereKernelTest, test::Scalars, test::ScalarNames);

TYPED_TEST(BsphereKernelTest, AheadBehindAndBeside) {
  using T = TypeParam;
  expect_all<T>(vec<T>(0, 0, -2), vec<T>(0, 0, 1), unit_ball<T>, true);
  expect_all<T>(vec<T>(0, 0.5, -8), vec<T>(0, 0, 0.25), unit_ball<T>, true);
  expect_all<T>(vec<T>(0, 0, 2), vec<T>(0, 0, 1), unit_ball<T>, false);   // behind
  expect_all<T>(vec<T>(0, 2, -2), vec<T>(0, 0, 1), unit_ball<T>, false);  // beside
  // Aimed past the ball from the side: H < 0, the line 1.25 from the centre.
  expect_all<T>(vec<T>(-4, 1.25, 0), vec<T>(2, 0, 0), unit_ball<T>, false);
}

TYPED_TEST(BsphereKernelTest, TangentsAheadMeetTheClosedBall) {
  using T = TypeParam;
  // A K - H^2 = 1 (5 - 1) - 4 = 0 exactly: the touch at (0, 1, 0), t = 2.
  expect_all<T>(vec<T>(0, 1, -2), vec<T>(0, 0, 1), unit_ball<T>, true);
  expect_all<T>(vec<T>(0, 1, 2), vec<T>(0, 0, 1), unit_ball<T>, false);  // the touch behind
}

TYPED_TEST(BsphereKernelTest, OriginsInsideOrOnTheBallMeetIt) {
  using T = TypeParam;
  expect_all<T>(vec<T>(0, 0, 0.5), vec<T>(0, 0, 1), unit_ball<T>, true);  // leaving
  expect_all<T>(vec<T>(0, 0, 0.5), vec<T>(0, 0, -1), unit_ball<T>, true);
  expect_all<T>(vec<T>(0, 0, 1), vec<T>(0, 0, 1), unit_ball<T>, true);  // on it, leaving
  expect_all<T>(vec<T>(3, 4, 0), vec<T>(0, 1, 0), Sphere<T>{vec<T>(0, 0, 0), T(5)}, true);
}

TYPED_TEST(BsphereKernelTest, AZeroRadiusIsThePoint) {
  using T = TypeParam;
  expect_all<T>(vec<T>(1, 2, 3), vec<T>(-1, -2, -3), point_ball<T>, true);   // through it
  expect_all<T>(vec<T>(1, 2, 3), vec<T>(1, 2, 3), point_ball<T>, false);     // behind
  expect_all<T>(vec<T>(1, 2, 3), vec<T>(-1, -2, -2), point_ball<T>, false);  // beside
  expect_all<T>(vec<T>(0, 0, 0), vec<T>(0, 0, 1), point_ball<T>, true);      // from it
  const Sphere<T> negative_zero{vec<T>(0, 0, 0), -T(0)};
  expect_all<T>(vec<T>(1, 2, 3), vec<T>(-1, -2, -3), negative_zero, true);
}

TYPED_TEST(BsphereKernelTest, TheDefectsMisbehave) {
  using T = TypeParam;
  // The origin inside, leaving: culled without the inside test.
  const Ray<T> leaving{vec<T>(0, 0, 0.5), vec<T>(0, 0, 1)};
  EXPECT_TRUE(bsphere_discriminant<T>(leaving, unit_ball<T>).hit);
  EXPECT_FALSE((bsphere_discriminant<T, BsphereDefect::no_inside_test>(leaving, unit_ball<T>).hit));
  // Inside and heading in: A K - H^2 < 0, kept even without it.
  EXPECT_TRUE((bsphere_discriminant<T, BsphereDefect::no_inside_test>(
                   {vec<T>(0, 0, 0.5), vec<T>(0, 0, -1)}, unit_ball<T>)
                   .hit));
  // The exact tangent: culled by the strict comparison.
  const Ray<T> tangent{vec<T>(0, 1, -2), vec<T>(0, 0, 1)};
  EXPECT_FALSE((bsphere_discriminant<T, BsphereDefect::strict_tangent>(tangent, unit_ball<T>).hit));
  EXPECT_TRUE((bsphere_discriminant<T, BsphereDefect::strict_tangent>(
                   {vec<T>(0, 0.5, -2), vec<T>(0, 0, 1)}, unit_ball<T>)
                   .hit));
}

// Rounded exact tangents: the ball of radius 5 at the origin and the axis ray from
// (3, 4, -20) (the sphere's grazing stratum) with u_z = 0.7 i / 4096 rounded to T. With
// f = (3, 4, -20), K = 400 and H = -20 u_z exactly, so A K - H^2 = 0 for every u_z: each
// case is an exact tangent, a meet. fl(u_z^2) 400 and fl(-20 u_z)^2 round apart, and the
// plain test culls some; the robust one keeps every one.
TYPED_TEST(BsphereKernelTest, TheBoundsKeepWhatRoundingLoses) {
  using T = TypeParam;
  const Sphere<T> ball{vec<T>(0, 0, 0), T(5)};
  int lost = 0;
  for (int i = 1; i <= 4096; ++i) {
    const T uz = T(0.7) * T(i) / T(4096);
    const Ray<T> ray{vec<T>(3, 4, -20), vec<T>(0, 0, uz)};
    const bool plain = bsphere_discriminant<T>(ray, ball).hit;
    lost += !plain;
    EXPECT_TRUE(bsphere_robust<T>(ray, ball).hit) << "u_z = " << uz;
  }
  EXPECT_GT(lost, 0);  // rounding loses some of these exact tangents
}

// ---------------------------------------------------------------------------
// The derived bounds (bsphere_error_bounds) against the exact errors, and the robust form
// against the oracle, on the campaign's cases of the classes where the standard model
// holds (the claim conservative's).

constexpr std::string_view model_classes[] = {"generic",    "grazing", "inside_origin",
                                              "far_origin", "grid",    "degenerate"};

template <class T>
void bounds_hold() {
  const auto [ray, ball] = test::campaign_case(model_classes, verify::BsphereSpec::generate<T>);
  const auto x = bsphere_quantities(ray, ball, true);
  RC_PRE(std::isfinite(x.q) && std::isfinite(x.e_q));
  const auto q = [](T v) { return mpq_class(double(v)); };
  const geom::Vec3<mpq_class> f{q(ray.origin.x) - q(ball.centre.x),
                                q(ray.origin.y) - q(ball.centre.y),
                                q(ray.origin.z) - q(ball.centre.z)};
  const geom::Vec3<mpq_class> u{q(ray.direction.x), q(ray.direction.y), q(ray.direction.z)};
  const mpq_class k = dot(f, f) - q(ball.radius) * q(ball.radius), h = dot(f, u);
  const mpq_class exact_q = dot(u, u) * k - h * h;
  RC_ASSERT(abs(q(x.k) - k) <= q(x.e_k));
  RC_ASSERT(abs(q(x.h) - h) <= q(x.e_h));
  RC_ASSERT(abs(q(x.q) - exact_q) <= q(x.e_q));
}
template <class T>
void robust_keeps_every_meet() {
  const auto c = test::campaign_case(model_classes, verify::BsphereSpec::generate<T>);
  const auto truth = verify::BsphereSpec::judge(c, false);
  RC_PRE(truth.verdict.decision == oracle::Decision::hit);
  RC_ASSERT(bsphere_robust<T>(c.ray, c.ball).hit);
}
RAYROBUST_RC_PROP_FOR_SCALARS(BsphereBounds, DerivedBoundsCoverTheExactErrors, bounds_hold)
RAYROBUST_RC_PROP_FOR_SCALARS(BsphereBounds, RobustKeepsEveryMeet, robust_keeps_every_meet)

// Bounds as properties on generated cases, every class: Bounds{} is the plain kernel bit
// for bit, and conservative only adds hits.
using BsphereCases = test::CampaignCases<bsphere_variants, verify::bsphere_classes,
                                         RAYROBUST_BOTH(verify::BsphereSpec::generate)>;
RAYROBUST_RC_PROP_FOR_SCALARS(BsphereBounds, DefaultBoundsIsThePlainKernel,
                              test::BoundsProperties<BsphereCases>::default_bounds_is_plain)
RAYROBUST_RC_PROP_FOR_SCALARS(BsphereBounds, ConservativeOnlyAddsHits,
                              test::BoundsProperties<BsphereCases>::conservative_only_adds_hits)

}  // namespace
}  // namespace rayrobust::kernels
