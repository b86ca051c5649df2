// Tests for rayrobust/kernels/obb.hpp and its wrong variant.
//
// Hand cases use small dyadic boxes whose axes are exact (the identity, and the 45-degree
// diamond of the unnormalised axes (1, 1, 0), (-1, 1, 0), (0, 0, 1)), so every operation is
// exact and answers are checked bit for bit, in float and double. Then the claim the robust
// form is written for, conservative, is tried on the campaign's exact face-plane and
// edge cases (every one the oracle finds met ahead must be hit), where the textbook form
// and the wrong variant are shown to lose some; and the Bounds properties of obb.slab on
// every generated class.
#include "rayrobust/kernels/obb.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "rayrobust/kernels/obb_variants.hpp"
#include "rayrobust/verify/families/obb.hpp"
#include "support/bounds_properties.hpp"
#include "support/culling.hpp"
#include "support/kernel_support.hpp"

namespace rayrobust::kernels {

namespace {

using geom::Obb;
using namespace test::kernel_test_names;  // Ray, Vec3, vec, hits_at, misses

template <class T>
Obb<T> identity_box() {
  return {vec<T>(0, 0, 0), {vec<T>(1, 0, 0), vec<T>(0, 1, 0), vec<T>(0, 0, 1)}, vec<T>(1, 1, 1)};
}
// |x + y| <= 1, |y - x| <= 1, |z| <= 1: a square turned by 45 degrees, vertices (+-1, 0)
// and (0, +-1).
template <class T>
Obb<T> diamond() {
  return {vec<T>(0, 0, 0), {vec<T>(1, 1, 0), vec<T>(-1, 1, 0), vec<T>(0, 0, 1)}, vec<T>(1, 1, 1)};
}

template <class T>
using ObbKernelTest = test::ScalarTest<T>;
TYPED_TEST_SUITE(ObbKernelTest, test::Scalars, test::ScalarNames);

TYPED_TEST(ObbKernelTest, EveryVariantEntersAndLeaves) {
  using T = TypeParam;
  for (const auto& v : obb_variants) {
    SCOPED_TRACE(std::string(v.name));
    const auto k = v.template kernel<T>();
    // Within 64 ULPs: obb.robust reports the lower end of its widened interval.
    EXPECT_TRUE(hits_at(k({vec<T>(-3, 0.25, 0.5), vec<T>(1, 0, 0)}, identity_box<T>()), T(2), 64));
    // The diamond's face y - x = 1 at x = -0.75.
    EXPECT_TRUE(hits_at(k({vec<T>(-3, 0.25, 0), vec<T>(1, 0, 0)}, diamond<T>()), T(2.25), 64));
    EXPECT_TRUE(hits_at(k({vec<T>(0, 0, 0), vec<T>(0, 0, 2)}, diamond<T>()), T(0.5), 64));
    EXPECT_TRUE(misses(k({vec<T>(-3, 2, 0), vec<T>(1, 0, 0)}, diamond<T>())));
    EXPECT_TRUE(misses(k({vec<T>(3, 0, 0), vec<T>(1, 0, 0)}, diamond<T>())));
  }
}

TYPED_TEST(ObbKernelTest, TextbookIsTheSlabTestInTheBoxFrame) {
  using T = TypeParam;
  // Exact axes: the face-plane ray (0 * inf) and the vertex touch of the slab test.
  EXPECT_TRUE(hits_at(
      obb_slab<T>({vec<T>(-3, 1, 0), Vec3<T>{T(1), -T(0), T(0)}}, identity_box<T>()), T(2)));
  EXPECT_TRUE(hits_at(obb_slab<T>({vec<T>(-3, 0, 0), vec<T>(1, 0, 0)}, diamond<T>()), T(2)));
}

TYPED_TEST(ObbKernelTest, ProjectedFormRejectsBelowItsEpsilon) {
  using T = TypeParam;
  // a_1 . u = 1e-30 (below the book's 1e-20) and the origin outside that slab: the ray
  // enters at t = 1e30, yet the parallel branch rejects it; the slab form finds it.
  const Ray<T> ray{vec<T>(0, 2, 0), vec<T>(0, T(-1e-30), 0)};
  EXPECT_TRUE(misses(obb_projected<T>(ray, identity_box<T>())));
  EXPECT_TRUE(obb_slab<T>(ray, identity_box<T>()).hit);
  EXPECT_TRUE(obb_robust<T>(ray, identity_box<T>()).hit);
}

TYPED_TEST(ObbKernelTest, NonFiniteAndDegenerateInputIsAMissOrFinite) {
  using T = TypeParam;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  for (const auto& v : obb_variants) {
    SCOPED_TRACE(std::string(v.name));
    const auto k = v.template kernel<T>();
    // A zero direction is degenerate (either answer is accepted): the answer is finite.
    for (const auto& h : {k({vec<T>(-3, 0, 0), vec<T>(0, 0, 0)}, diamond<T>()),
                          k({Vec3<T>{nan, T(0), T(0)}, vec<T>(1, 0, 0)}, diamond<T>()),
                          k({vec<T>(-3, 0, 0), vec<T>(1, 0, 0)},
                            Obb<T>{vec<T>(0, 0, 0),
                                   {vec<T>(nan, 0, 0), vec<T>(0, 1, 0), vec<T>(0, 0, 1)},
                                   vec<T>(1, 1, 1)})})
      EXPECT_TRUE(!h.hit || std::isfinite(h.t));
  }
}

// The conservative claim on the exact strata: every case the oracle finds met ahead (a hit,
// or a touch it counts) is hit by obb.robust; obb.slab and the wrong variant each lose some
// of the same cases (the rotation's rounding, which they leave uncovered).
TYPED_TEST(ObbKernelTest, RobustIsConservativeOnFacePlanesAndEdges) {
  test::expect_conservative_on<verify::ObbSpec, TypeParam>(
      "face_plane", &obb_robust<TypeParam>,
      [](const auto& r, const auto& b) { return obb_slab<TypeParam>(r, b); },
      &obb_robust_unrotated_error<TypeParam>);
  test::expect_conservative_on<verify::ObbSpec, TypeParam>(
      "edge_corner", &obb_robust<TypeParam>,
      [](const auto& r, const auto& b) { return obb_slab<TypeParam>(r, b); },
      &obb_robust_unrotated_error<TypeParam>);
}

RAYROBUST_BOUNDS_PROPERTIES(ObbBounds, obb_variants, verify::obb_classes, verify::ObbSpec::generate)

}  // namespace
}  // namespace rayrobust::kernels
