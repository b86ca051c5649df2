// Tests for rayrobust/kernels/plane.hpp and plane_wrong.hpp.
//
// Hand-made cases use dyadic coordinates so that every operation is exact: the answers
// are checked bit for bit, for float and double. Each deliberately wrong variant is
// shown misbehaving on a pinned case.
#include "rayrobust/kernels/plane.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rayrobust/kernels/plane_wrong.hpp"
#include "support/kernel_support.hpp"

namespace rayrobust::kernels {
namespace {

using geom::Plane;
using geom::Ray;
using test::hits_at;
using test::misses;
using test::vec;

template <class T>
using Kernel = PlaneHit<T> (*)(const Ray<T>&, const Plane<T>&);

template <class T>
using PlaneKernelTest = test::ScalarTest<T>;
TYPED_TEST_SUITE(PlaneKernelTest, test::Scalars, test::ScalarNames);

// z = 2, with a normal of length 4 (offset 8).
template <class T>
constexpr Plane<T> z_two{vec<T>(0, 0, 4), T(8)};

template <class T>
constexpr Kernel<T> ray_kernels[] = {&plane_ray<T>, &plane_ray_signs<T>};

TYPED_TEST(PlaneKernelTest, RayAndLineHitAheadExactly) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(1, -1, 0), vec<T>(0, 0, 4)};      // t = 2 / 4
  const Ray<T> oblique{vec<T>(0, 0, -2), vec<T>(3, 4, 2)};  // t = 2
  for (auto kernel : ray_kernels<T>) {
    EXPECT_TRUE(hits_at(kernel(ray, z_two<T>), T(0.5)));
    EXPECT_TRUE(hits_at(kernel(oblique, z_two<T>), T(2)));
  }
  EXPECT_TRUE(hits_at(line_plane(ray, z_two<T>), T(0.5)));
  EXPECT_TRUE(hits_at(line_plane(oblique, z_two<T>), T(2)));
}

TYPED_TEST(PlaneKernelTest, BehindIsAMissForTheRayAndANegativeTForTheLine) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(0, 0, 0), vec<T>(0, 0, -1)};
  for (auto kernel : ray_kernels<T>) EXPECT_TRUE(misses(kernel(ray, z_two<T>)));
  EXPECT_TRUE(hits_at(line_plane(ray, z_two<T>), T(-2)));
}

TYPED_TEST(PlaneKernelTest, ParallelAndCoplanarMiss) {
  using T = TypeParam;
  const Ray<T> parallel{vec<T>(0, 0, 0), vec<T>(1, 1, 0)};
  const Ray<T> coplanar{vec<T>(0, 0, 2), vec<T>(1, 1, 0)};
  for (auto kernel : ray_kernels<T>) {
    EXPECT_TRUE(misses(kernel(parallel, z_two<T>)));
    EXPECT_TRUE(misses(kernel(coplanar, z_two<T>)));
  }
  EXPECT_TRUE(misses(line_plane(parallel, z_two<T>)));
  EXPECT_TRUE(misses(line_plane(coplanar, z_two<T>)));
}

TYPED_TEST(PlaneKernelTest, OriginOnThePlane) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(5, 0, 2), vec<T>(0, 1, 1)};
  for (auto kernel : ray_kernels<T>) EXPECT_TRUE(misses(kernel(ray, z_two<T>)));  // t > 0
  EXPECT_TRUE(hits_at(line_plane(ray, z_two<T>), T(0)));
}

TYPED_TEST(PlaneKernelTest, NaNAndOverflowAreMisses) {
  using T = TypeParam;
  constexpr T nan = std::numeric_limits<T>::quiet_NaN();
  constexpr T big = std::numeric_limits<T>::max() / 4;
  const Ray<T> nan_origin{{nan, T(0), T(0)}, vec<T>(0, 0, 1)};
  const Ray<T> nan_direction{vec<T>(0, 0, 0), {T(0), T(0), nan}};
  // t = big / 2^-20: beyond the largest T.
  const Ray<T> overflow{vec<T>(0, 0, 0), {T(0), T(0), std::ldexp(T(1), -20)}};
  const Plane<T> far{vec<T>(0, 0, 1), big};
  for (Kernel<T> kernel : {&plane_ray<T>, &plane_ray_signs<T>, &line_plane<T>}) {
    EXPECT_TRUE(misses(kernel(nan_origin, z_two<T>)));
    EXPECT_TRUE(misses(kernel(nan_direction, z_two<T>)));
    EXPECT_TRUE(misses(kernel(overflow, far)));
  }
}

// g / s below the smallest subnormal: the seed's t > 0 test turns a sure hit into a
// miss; the sign test keeps it, at the smallest t > 0 (never at 0, the origin).
TYPED_TEST(PlaneKernelTest, UnderflowingTIsKeptOnlyByTheSignTest) {
  using T = TypeParam;
  using L = std::numeric_limits<T>;
  const Ray<T> ray{vec<T>(0, 0, 0), {T(0), T(0), std::ldexp(T(1), L::digits + 4)}};
  const Plane<T> plane{vec<T>(0, 0, 1), L::min()};
  EXPECT_TRUE(misses(plane_ray(ray, plane)));
  EXPECT_TRUE(hits_at(plane_ray_signs(ray, plane), L::denorm_min()));
}

// Found by plane_fuzz (fuzz/corpus/plane/structured_nudged_false_hit_at_t_zero_underflow_double):
// the plane is just behind the origin (g = d - p . n is 2^-102 - 2^-1074 exactly, s < 0), but
// p . n rounds to 0 and g = d = -2^-1074 takes s's sign: a false hit (a measured failure
// mode), whose quotient underflows. It was reported at t = 0, breaking the claim t_positive.
TEST(PlaneKernel, FalseHitWithUnderflowingTIsNotAtZero) {
  using L = std::numeric_limits<double>;
  const Ray<double> ray{{-0x1.8p-48, -0x1.fffffffffffffp-50, 0x1p-48},
                        {0x1.8p+64, -0x1p+64, 0x1p+64}};
  const Plane<double> plane{{-1.0, -1.0, -2.0}, -L::denorm_min()};
  EXPECT_TRUE(misses(plane_ray(ray, plane)));
  EXPECT_TRUE(hits_at(plane_ray_signs(ray, plane), L::denorm_min()));
}

// s = u . n past the largest float (2^140): g / s would be 0 for an exact t of 2^-140, a hit
// at the origin (claim t_positive); the sign test reports the overflow as a miss, as every
// overflow is. In double s is finite and the hit is exact.
TYPED_TEST(PlaneKernelTest, OverflowedDenominatorIsAMissNotAHitAtZero) {
  using T = TypeParam;
  const T big = std::ldexp(T(1), 70);
  const Ray<T> ray{vec<T>(0, 0, 0), geom::Vec3<T>{T(0), T(0), big}};
  const Plane<T> plane{geom::Vec3<T>{T(0), T(0), big}, T(1)};
  if constexpr (std::is_same_v<T, float>) {
    EXPECT_TRUE(misses(plane_ray_signs(ray, plane)));
  } else {
    EXPECT_TRUE(hits_at(plane_ray_signs(ray, plane), std::ldexp(T(1), -140)));
  }
}

// ---------------------------------------------------------------------------
// The deliberately wrong variants, each on a case that shows its defect.

TYPED_TEST(PlaneKernelTest, StrayBranchHitsBehind) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(0, 0, 0), vec<T>(0, 0, -1)};
  EXPECT_TRUE(hits_at(wrong::plane_stray_branch(ray, z_two<T>), T(-2)));
}

TYPED_TEST(PlaneKernelTest, NoParallelCheckHitsAtInfinity) {
  using T = TypeParam;
  const Ray<T> parallel{vec<T>(0, 0, 0), vec<T>(1, 1, 0)};  // g = 8 > 0, s = +0
  const PlaneHit<T> hit = wrong::plane_no_parallel_check(parallel, z_two<T>);
  EXPECT_TRUE(hit.hit);
  EXPECT_TRUE(std::isinf(hit.t));
}

TYPED_TEST(PlaneKernelTest, LineAsRayMissesBehind) {
  using T = TypeParam;
  const Ray<T> line{vec<T>(0, 0, 0), vec<T>(0, 0, -1)};
  EXPECT_TRUE(misses(wrong::line_as_ray(line, z_two<T>)));
}

TYPED_TEST(PlaneKernelTest, OffsetSignHitsTheMirrorPlane) {
  using T = TypeParam;
  const Ray<T> line{vec<T>(0, 0, 0), vec<T>(0, 0, 1)};
  EXPECT_TRUE(hits_at(wrong::line_offset_sign(line, z_two<T>), T(-2)));
}

}  // namespace
}  // namespace rayrobust::kernels
