// Tests for rayrobust/kernels/convex.hpp and its defects, on hand-made cases
// whose arithmetic is exact (small dyadic boxes and octahedra, axis rays): the answers
// are checked bit for bit, for float and double. Each deliberately wrong variant is
// shown misbehaving on a pinned case. The Bounds of the kernel (t_min, face tolerance,
// conservative slabs) are shown on pinned cases and tried as properties on the
// campaign's own generated cases, every class.
#include "rayrobust/kernels/convex.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <limits>

#include "rayrobust/kernels/convex_variants.hpp"
#include "rayrobust/verify/families/convex.hpp"
#include "support/bounds_properties.hpp"
#include "support/test_support.hpp"

namespace rayrobust::kernels {
namespace {

using geom::ConvexPolyhedron;
using geom::Ray;
using geom::Vec3;
using test::vec;

// The box [lo, hi]^3 with faces in the order +x, +y, +z, -x, -y, -z (front faces of a
// ray along +x come after its back face: the order the seed's misprint cannot handle).
template <class T>
ConvexPolyhedron<T> box(double lo, double hi) {
  ConvexPolyhedron<T> p;
  for (int axis = 0; axis < 3; ++axis) {
    Vec3<T> n{};
    n[static_cast<std::size_t>(axis)] = T(1);
    p.normal[p.count] = n;
    p.offset[p.count++] = static_cast<T>(hi);
  }
  for (int axis = 0; axis < 3; ++axis) {
    Vec3<T> n{};
    n[static_cast<std::size_t>(axis)] = T(-1);
    p.normal[p.count] = n;
    p.offset[p.count++] = static_cast<T>(-lo);
  }
  return p;
}

template <class T>
using ConvexKernelTest = test::ScalarTest<T>;
TYPED_TEST_SUITE(ConvexKernelTest, test::Scalars, test::ScalarNames);

TYPED_TEST(ConvexKernelTest, EntersThroughTheNearFace) {
  using T = TypeParam;
  const auto p = box<T>(-1, 1);
  const auto hit = convex_kay_kajiya(Ray<T>{vec<T>(-3, 0.25, 0.5), vec<T>(2, 0, 0)}, p);
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.t, T(1));
  EXPECT_EQ(hit.face, 3);  // -x
}

TYPED_TEST(ConvexKernelTest, LeavesFromInside) {
  using T = TypeParam;
  const auto hit = convex_kay_kajiya(Ray<T>{vec<T>(0, 0, 0), vec<T>(0, 0, 0.5)}, box<T>(-1, 1));
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.t, T(2));
  EXPECT_EQ(hit.face, 2);  // +z
}

TYPED_TEST(ConvexKernelTest, MissesBehindBesideAndParallelOutside) {
  using T = TypeParam;
  const auto p = box<T>(-1, 1);
  EXPECT_FALSE(convex_kay_kajiya(Ray<T>{vec<T>(3, 0, 0), vec<T>(1, 0, 0)}, p).hit);   // behind
  EXPECT_FALSE(convex_kay_kajiya(Ray<T>{vec<T>(-3, 0, 0), vec<T>(1, 2, 0)}, p).hit);  // beside
  EXPECT_FALSE(convex_kay_kajiya(Ray<T>{vec<T>(-3, 2, 0), vec<T>(1, 0, 0)}, p).hit);  // parallel
}

TYPED_TEST(ConvexKernelTest, UnboundedAndEmptyPolyhedra) {
  using T = TypeParam;
  ConvexPolyhedron<T> half;  // z <= 1
  half.normal[0] = vec<T>(0, 0, 1);
  half.offset[0] = T(1);
  half.count = 1;
  const auto in = convex_kay_kajiya(Ray<T>{vec<T>(0, 0, -3), vec<T>(0, 0, 1)}, half);
  ASSERT_TRUE(in.hit);  // from inside, it leaves at z = 1
  EXPECT_EQ(in.t, T(4));
  EXPECT_FALSE(
      convex_kay_kajiya(Ray<T>{vec<T>(0, 0, 0), vec<T>(0, 0, -1)}, half).hit);  // never leaves
  ConvexPolyhedron<T> empty = half;
  empty.normal[1] = vec<T>(0, 0, 0);
  empty.offset[1] = T(-1);  // 0 <= -1: nothing
  empty.count = 2;
  EXPECT_FALSE(convex_kay_kajiya(Ray<T>{vec<T>(0, 0, 0), vec<T>(0, 0, 1)}, empty).hit);
  EXPECT_FALSE(
      convex_kay_kajiya(Ray<T>{vec<T>(0, 0, 0), vec<T>(0, 0, 1)}, ConvexPolyhedron<T>{}).hit);
}

// overflow_no_false_hit: with M = 2^(max - 1), face A is x 2 <= -1.9 M and face F is -x <=
// M / 2; from p.x = -1.5 M along +x the line leaves A at t = 1.1 (the exact gap -1.9 M +
// 3 M is finite) before it enters F at t = 2: a miss. p . n_A = -3 M overflows, so the
// computed gap of A is +inf, its parameter +inf, and A seemed to impose nothing: before
// the kernel tested g and s for finiteness it reported a hit at t = 2 through F (found on
// near_overflow, at margins up to 2^-3). Now: a miss.
TYPED_TEST(ConvexKernelTest, AnOverflowedGapIsAMissNotAHit) {
  using T = TypeParam;
  const T m = std::ldexp(T(1), std::numeric_limits<T>::max_exponent - 1);
  ConvexPolyhedron<T> p;
  p.normal[0] = vec<T>(2, 0, 0);
  p.offset[0] = T(-1.9) * m;
  p.normal[1] = vec<T>(-1, 0, 0);
  p.offset[1] = m / 2;
  p.count = 2;
  const Ray<T> ray{{T(-1.5) * m, T(0), T(0)}, {m / 2, T(0), T(0)}};
  ASSERT_TRUE(std::isinf(dot(ray.origin, p.normal[0]))) << "p . n_A should overflow";
  EXPECT_FALSE(convex_kay_kajiya(ray, p).hit);
}

TYPED_TEST(ConvexKernelTest, NonFiniteInputIsAMissAndTinyDirectionsDoNotOverflow) {
  using T = TypeParam;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  EXPECT_FALSE(convex_kay_kajiya(Ray<T>{vec<T>(-3, 0, 0), Vec3<T>{nan, 0, 0}}, box<T>(-1, 1)).hit);
  const T tiny = std::numeric_limits<T>::denorm_min();
  const auto h = convex_kay_kajiya(Ray<T>{vec<T>(-3, 0, 0), Vec3<T>{tiny, 0, 0}}, box<T>(-1, 1));
  EXPECT_TRUE(!h.hit || std::isfinite(h.t));
}

TYPED_TEST(ConvexKernelTest, SeedPrintedAcceptsALineThatLeavesBeforeItEnters) {
  using T = TypeParam;
  // Along +x and +y at once, beside the box's corner: it enters the x slab at t = 1 and
  // leaves the y slab at t = 0.5 (face +y before face -x in the list).
  const Ray<T> ray{vec<T>(-2, 0.5, 0), vec<T>(1, 1, 0)};
  const auto p = box<T>(-1, 1);
  EXPECT_FALSE(convex_kay_kajiya(ray, p).hit);
  // The seed's form rejects it only when a front face comes after: reorder to
  // +y, -x, ... and the misprint takes the front alpha.
  ConvexPolyhedron<T> q = p;
  std::swap(q.normal[0], q.normal[1]);  // +y first
  std::swap(q.offset[0], q.offset[1]);
  std::swap(q.normal[1], q.normal[3]);  // then -x
  std::swap(q.offset[1], q.offset[3]);
  EXPECT_FALSE(convex_kay_kajiya(ray, q).hit);
  ConvexPolyhedron<T> front_first = p;
  std::swap(front_first.normal[0], front_first.normal[3]);  // -x first
  std::swap(front_first.offset[0], front_first.offset[3]);
  EXPECT_FALSE(convex_kay_kajiya(ray, front_first).hit);
  EXPECT_TRUE((convex_kay_kajiya<T, ConvexDefect::seed_printed>(ray, front_first).hit));
}

TYPED_TEST(ConvexKernelTest, ParallelAsFrontDividesByZero) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(-3, 0.25, 0.5), vec<T>(1, 0, 0)};
  const auto p = box<T>(-1, 1);
  EXPECT_TRUE(convex_kay_kajiya(ray, p).hit);
  // +y: alpha = 0.75 / +0
  EXPECT_FALSE((convex_kay_kajiya<T, ConvexDefect::parallel_as_front>(ray, p).hit));
}

TYPED_TEST(ConvexKernelTest, OutsideOnlyMissesFromInside) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(0, 0, 0), vec<T>(1, 0, 0)};
  EXPECT_TRUE(convex_kay_kajiya(ray, box<T>(-1, 1)).hit);
  EXPECT_FALSE((convex_kay_kajiya<T, ConvexDefect::outside_only>(ray, box<T>(-1, 1)).hit));
}

// ---------------------------------------------------------------------------
// Bounds on pinned cases.

TYPED_TEST(ConvexKernelTest, TMinStartsTheRayLater) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(-3, 0, 0), vec<T>(1, 0, 0)};
  const auto p = box<T>(-1, 1);
  Bounds<T> b;
  b.t_min = T(2);  // the ray starts on the entering face: inside, it leaves at t = 4
  const auto leaves = convex_kay_kajiya(ray, p, b);
  ASSERT_TRUE(leaves.hit);
  EXPECT_EQ(leaves.t, T(4));
  EXPECT_EQ(leaves.face, 0);  // +x
  b.t_min = T(4);
  EXPECT_FALSE(convex_kay_kajiya(ray, p, b).hit);
}

TYPED_TEST(ConvexKernelTest, FaceToleranceAcceptsARayJustOutsideAFace) {
  using T = TypeParam;
  // Parallel to the face y = 1, 2^-16 outside it: g = 1 - (1 + 2^-16) = -2^-16, and the
  // tolerance is eps (1 + 1 + 2^-16), so eps = 2^-16 accepts it and 2^-18 does not.
  const Ray<T> ray{vec<T>(-3, 1 + std::ldexp(1.0, -16), 0), vec<T>(1, 0, 0)};
  const auto p = box<T>(-1, 1);
  EXPECT_FALSE(convex_kay_kajiya(ray, p).hit);
  EXPECT_FALSE(convex_kay_kajiya(ray, p, Bounds<T>{T(0), T(std::ldexp(1.0, -18))}).hit);
  const auto h = convex_kay_kajiya(ray, p, Bounds<T>{T(0), T(std::ldexp(1.0, -16))});
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.t, T(2));  // t is the plain entering alpha, not the widened one
  EXPECT_EQ(h.face, 3);  // -x
}

TYPED_TEST(ConvexKernelTest, ConservativeFarScaleIsIzesFactor) {
  using T = TypeParam;
  EXPECT_EQ(far_scale(Bounds<T>{}), T(1));
  Bounds<T> b;
  b.conservative = true;
  EXPECT_EQ(far_scale(b), T(1) + T(2) * fp::gamma<T>(3));
  EXPECT_GT(far_scale(b), T(1));
}

// ---------------------------------------------------------------------------
// Bounds as properties on generated cases: the campaign's generators (every class),
// so the cases sit at the edges, vertices and parallel faces where bounds decide.

RAYROBUST_BOUNDS_PROPERTIES(ConvexBounds, convex_variants, verify::convex_classes,
                            verify::ConvexSpec::generate)

}  // namespace
}  // namespace rayrobust::kernels
