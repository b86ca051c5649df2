// Tests for rayrobust/kernels/cylinder.hpp and its defects.
//
// Hand-made cases use small dyadic coordinates, so every operation of the kernel is
// exact and the answers are checked bit for bit: the cylinder of radius 1 around the z
// axis between z = 0 and z = 2 (base 0, axis (0, 0, 2)), for float and double. Each
// deliberately wrong variant is shown misbehaving on a pinned case. The Bounds of the
// kernel (t_min, rim and cap tolerance, conservative slabs) are shown on pinned cases
// and tried as properties on the campaign's own generated cases, every class.
#include "rayrobust/kernels/cylinder.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <limits>

#include "rayrobust/kernels/cylinder_variants.hpp"
#include "rayrobust/verify/families/cylinder.hpp"
#include "support/bounds_properties.hpp"
#include "support/kernel_support.hpp"

namespace rayrobust::kernels {
namespace {

using geom::Cylinder;
using namespace test::kernel_test_names;  // Ray, Vec3, vec, hits_at, misses

template <class T>
constexpr Cylinder<T> unit_cylinder{vec<T>(0, 0, 0), vec<T>(0, 0, 2), T(1)};

// A hit at t, bit for bit, on the given part.
template <class T>
::testing::AssertionResult hits_part_at(const CylinderHit<T>& hit, T t, int part) {
  if (auto at_t = hits_at(hit, t); !at_t) return at_t << ", expected part " << part;
  if (hit.part != part)
    return ::testing::AssertionFailure() << test::describe(hit) << ", expected part " << part;
  return ::testing::AssertionSuccess();
}

template <class T>
using CylinderKernelTest = test::ScalarTest<T>;
TYPED_TEST_SUITE(CylinderKernelTest, test::Scalars, test::ScalarNames);

TYPED_TEST(CylinderKernelTest, EntersThroughTheSideAndTheCaps) {
  using T = TypeParam;
  const auto& c = unit_cylinder<T>;
  EXPECT_TRUE(
      hits_part_at(cylinder_slab<T>({vec<T>(-3, 0, 1), vec<T>(1, 0, 0)}, c), T(2), cylinder_side));
  EXPECT_TRUE(hits_part_at(cylinder_slab<T>({vec<T>(-3, 0, 1), vec<T>(4, 0, 0)}, c), T(0.5),
                           cylinder_side));
  EXPECT_TRUE(hits_part_at(cylinder_slab<T>({vec<T>(0, 0, -1), vec<T>(0, 0, 1)}, c), T(1),
                           cylinder_base_cap));
  EXPECT_TRUE(hits_part_at(cylinder_slab<T>({vec<T>(0.5, 0, 5), vec<T>(0, 0, -1)}, c), T(3),
                           cylinder_top_cap));
  // Oblique through the top cap: z = 4 - t reaches 2 at t = 2, at x = 0.5.
  EXPECT_TRUE(hits_part_at(cylinder_slab<T>({vec<T>(-0.5, 0, 4), vec<T>(0.5, 0, -1)}, c), T(2),
                           cylinder_top_cap));
}

TYPED_TEST(CylinderKernelTest, OriginInsideLeaves) {
  using T = TypeParam;
  const auto& c = unit_cylinder<T>;
  EXPECT_TRUE(
      hits_part_at(cylinder_slab<T>({vec<T>(0, 0, 1), vec<T>(1, 0, 0)}, c), T(1), cylinder_side));
  EXPECT_TRUE(hits_part_at(cylinder_slab<T>({vec<T>(0, 0, 1), vec<T>(0, 0, 1)}, c), T(1),
                           cylinder_top_cap));
  EXPECT_TRUE(hits_part_at(cylinder_slab<T>({vec<T>(0, 0, 1.5), vec<T>(0, 0, -0.5)}, c), T(3),
                           cylinder_base_cap));
}

TYPED_TEST(CylinderKernelTest, MissesBesideAboveBehindAndDiagonally) {
  using T = TypeParam;
  const auto& c = unit_cylinder<T>;
  EXPECT_TRUE(misses(cylinder_slab<T>({vec<T>(-3, 2, 1), vec<T>(1, 0, 0)}, c)));   // beside
  EXPECT_TRUE(misses(cylinder_slab<T>({vec<T>(-3, 0, 3), vec<T>(1, 0, 0)}, c)));   // above
  EXPECT_TRUE(misses(cylinder_slab<T>({vec<T>(-3, 0, 1), vec<T>(-1, 0, 0)}, c)));  // behind
  EXPECT_TRUE(misses(cylinder_slab<T>({vec<T>(2, 0, 1), vec<T>(0, 0, 1)}, c)));  // parallel outside
  // Through the infinite cylinder for t in [2, 4], the slab for t in [6, 10].
  EXPECT_TRUE(misses(cylinder_slab<T>({vec<T>(-3, 0, -3), vec<T>(1, 0, 0.5)}, c)));
}

TYPED_TEST(CylinderKernelTest, TangentAndSurfaceContacts) {
  using T = TypeParam;
  const auto& c = unit_cylinder<T>;
  // The line x = 1 touches the side at t = 3 (discriminant exactly 0).
  EXPECT_TRUE(
      hits_part_at(cylinder_slab<T>({vec<T>(1, -3, 1), vec<T>(0, 1, 0)}, c), T(3), cylinder_side));
  // From a point on the side, pointing in: the far side; pointing out: a miss.
  EXPECT_TRUE(
      hits_part_at(cylinder_slab<T>({vec<T>(1, 0, 1), vec<T>(-1, 0, 0)}, c), T(2), cylinder_side));
  EXPECT_TRUE(misses(cylinder_slab<T>({vec<T>(1, 0, 1), vec<T>(1, 0, 0)}, c)));
  // From a point on the base cap, pointing in: the top cap.
  EXPECT_TRUE(hits_part_at(cylinder_slab<T>({vec<T>(0, 0, 0), vec<T>(0, 0, 1)}, c), T(2),
                           cylinder_top_cap));
}

TYPED_TEST(CylinderKernelTest, DegenerateAndNaNInputIsMissedOrFinite) {
  using T = TypeParam;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const Ray<T> ray{vec<T>(-3, 0, 1), vec<T>(1, 0, 0)};
  EXPECT_TRUE(misses(cylinder_slab<T>({ray.origin, vec<T>(0, 0, 0)}, unit_cylinder<T>)));
  EXPECT_TRUE(
      misses(cylinder_slab<T>({Vec3<T>{nan, T(0), T(1)}, ray.direction}, unit_cylinder<T>)));
  EXPECT_TRUE(misses(cylinder_slab<T>({ray.origin, Vec3<T>{T(1), nan, T(0)}}, unit_cylinder<T>)));
  EXPECT_TRUE(misses(cylinder_slab<T>(ray, Cylinder<T>{vec<T>(0, 0, 0), vec<T>(0, 0, 2), nan})));
  EXPECT_TRUE(
      misses(cylinder_slab<T>(ray, Cylinder<T>{vec<T>(0, 0, 0), Vec3<T>{T(0), T(0), nan}, T(1)})));
  const auto flat = cylinder_slab<T>(ray, Cylinder<T>{vec<T>(0, 0, 0), vec<T>(0, 0, 0), T(1)});
  EXPECT_TRUE(!flat.hit || std::isfinite(flat.t));
  // t beyond the largest T: a miss.
  const int k = std::is_same_v<T, float> ? 60 : 500, m = std::is_same_v<T, float> ? 70 : 530;
  const Ray<T> slow{{-std::ldexp(T(2), k), T(0), T(0)}, {std::ldexp(T(1), -m), T(0), T(0)}};
  const Cylinder<T> big{
      {T(0), T(0), -std::ldexp(T(1), k)}, {T(0), T(0), std::ldexp(T(2), k)}, std::ldexp(T(1), k)};
  const auto h = cylinder_slab<T>(slow, big);
  EXPECT_TRUE(!h.hit || std::isfinite(h.t));
}

TYPED_TEST(CylinderKernelTest, WrongVariantsMisbehaveOnPinnedCases) {
  using T = TypeParam;
  const auto& c = unit_cylinder<T>;
  // Above the top cap: the infinite cylinder is hit.
  EXPECT_TRUE(hits_part_at(
      cylinder_slab<T, CylinderDefect::ignore_slab>({vec<T>(-3, 0, 3), vec<T>(1, 0, 0)}, c), T(2),
      cylinder_side));
  // The side before the slab: the seed's back test lets it through at fmax = 6.
  EXPECT_TRUE(hits_part_at(
      cylinder_slab<T, CylinderDefect::seed_back_test>({vec<T>(-3, 0, -3), vec<T>(1, 0, 0.5)}, c),
      T(6), cylinder_base_cap));
  // From outside, the far side.
  EXPECT_TRUE(hits_part_at(
      cylinder_slab<T, CylinderDefect::exit_point>({vec<T>(-3, 0, 1), vec<T>(1, 0, 0)}, c), T(4),
      cylinder_side));
  // From inside, nothing.
  EXPECT_TRUE(
      misses(cylinder_slab<T, CylinderDefect::no_inside>({vec<T>(0, 0, 1), vec<T>(1, 0, 0)}, c)));
  // And each is right where its defect does not matter.
  EXPECT_TRUE(hits_part_at(
      cylinder_slab<T, CylinderDefect::seed_back_test>({vec<T>(-3, 0, 1), vec<T>(1, 0, 0)}, c),
      T(2), cylinder_side));
  EXPECT_TRUE(hits_part_at(
      cylinder_slab<T, CylinderDefect::no_inside>({vec<T>(-3, 0, 1), vec<T>(1, 0, 0)}, c), T(2),
      cylinder_side));
}

// ---------------------------------------------------------------------------
// Bounds on pinned cases.

TYPED_TEST(CylinderKernelTest, TMinStartsTheRayLater) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(-3, 0, 1), vec<T>(1, 0, 0)};
  Bounds<T> b;
  b.t_min = T(2);  // the ray starts on the side: inside, it leaves at t = 4
  EXPECT_TRUE(hits_part_at(cylinder_slab<T>(ray, unit_cylinder<T>, b), T(4), cylinder_side));
  b.t_min = T(4);
  EXPECT_TRUE(misses(cylinder_slab<T>(ray, unit_cylinder<T>, b)));
}

// The ray misses the cylinder without a tolerance and with eps = 2^-18, and hits the side
// at t with eps = 2^accepting_log2: the tolerance reaches exactly as far as it should.
template <class T>
void expect_accepted_only_from(const Ray<T>& ray, int accepting_log2, T t) {
  EXPECT_TRUE(misses(cylinder_slab<T>(ray, unit_cylinder<T>)));
  EXPECT_TRUE(
      misses(cylinder_slab<T>(ray, unit_cylinder<T>, Bounds<T>{T(0), T(std::ldexp(1.0, -18))})));
  EXPECT_TRUE(hits_part_at(
      cylinder_slab<T>(ray, unit_cylinder<T>, Bounds<T>{T(0), T(std::ldexp(1.0, accepting_log2))}),
      t, cylinder_side));
}

TYPED_TEST(CylinderKernelTest, RimToleranceGrowsTheRadiusAndReportsTheClosestApproach) {
  using T = TypeParam;
  // The line x = 1 + 2^-16 passes 2^-16 outside the side; the radius 1 + eps reaches it
  // for eps = 2^-15, not for 2^-18. The discriminant is negative: t is -B / A = 3.
  expect_accepted_only_from(Ray<T>{vec<T>(1 + std::ldexp(1.0, -16), -3, 1), vec<T>(0, 1, 0)}, -15,
                            T(3));
}

TYPED_TEST(CylinderKernelTest, CapToleranceWidensTheSlabByEpsTimesTheLength) {
  using T = TypeParam;
  // Parallel to the top cap, 2^-16 above it (the length is 2): eps = 2^-16 moves the cap
  // out by 2^-15 and accepts it, 2^-18 does not. t is the side's plain entering root.
  expect_accepted_only_from(Ray<T>{vec<T>(-3, 0, 2 + std::ldexp(1.0, -16)), vec<T>(1, 0, 0)}, -16,
                            T(2));
}

// ---------------------------------------------------------------------------
// Bounds as properties on generated cases: the campaign's generators (every class),
// so the cases graze the side, run along the caps and aim at the rim.

RAYROBUST_BOUNDS_PROPERTIES(CylinderBounds, cylinder_variants, verify::cylinder_classes,
                            verify::CylinderSpec::generate)

}  // namespace
}  // namespace rayrobust::kernels
