// Tests for rayrobust/kernels/kdop.hpp and its wrong variant.
//
// Hand cases on the tight k-DOPs of the cube [-1, 1]^3 (|x|, |y|, |z| <= 1, corner
// diagonals within 3, edge diagonals within 2: the cube itself, whose diagonal faces touch
// it at its vertices and edges) and of a cut cube (edge diagonals within 1.5: every edge
// bevelled), small dyadic, so every operation is exact; then the claim conservative on the
// campaign's exact face-plane and edge cases (obb_test.cpp's argument), and the Bounds
// properties of kdop.slab on every generated class.
#include "rayrobust/kernels/kdop.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "rayrobust/kernels/kdop_variants.hpp"
#include "rayrobust/verify/families/kdop.hpp"
#include "support/bounds_properties.hpp"
#include "support/culling.hpp"
#include "support/kernel_support.hpp"

namespace rayrobust::kernels {

namespace {

using geom::Kdop;
using namespace test::kernel_test_names;  // Ray, Vec3, vec, hits_at, misses

// The k-DOP of the cube, its edge diagonals' slabs at +-edge (2: tight, 1.5: bevelled).
template <class T>
Kdop<T> cube(int k, double edge = 2) {
  Kdop<T> d;
  d.k = k;
  for (std::size_t j = 0; j < geom::kdop_slab_count(k); ++j) {
    const auto n = geom::kdop_normal<double>(k, j);
    const double extent = std::abs(n.x) + std::abs(n.y) + std::abs(n.z);
    const double h = extent == 2 ? edge : extent;
    d.lo[j] = T(-h);
    d.hi[j] = T(h);
  }
  return d;
}

template <class T>
using KdopKernelTest = test::ScalarTest<T>;
TYPED_TEST_SUITE(KdopKernelTest, test::Scalars, test::ScalarNames);

TYPED_TEST(KdopKernelTest, EveryVariantEntersAndLeavesEveryK) {
  using T = TypeParam;
  for (const auto& v : kdop_variants)
    for (const int k : {14, 18, 26}) {
      SCOPED_TRACE(std::string(v.name) + " k = " + std::to_string(k));
      const auto f = v.template kernel<T>();
      EXPECT_TRUE(hits_at(f({vec<T>(-3, 0.25, 0.5), vec<T>(1, 0, 0)}, cube<T>(k)), T(2), 64));
      EXPECT_TRUE(hits_at(f({vec<T>(0, 0, 0), vec<T>(0, 0, 4)}, cube<T>(k)), T(0.25), 64));
      EXPECT_TRUE(misses(f({vec<T>(-3, 2, 0), vec<T>(1, 0, 0)}, cube<T>(k))));
      EXPECT_TRUE(misses(f({vec<T>(3, 0, 0), vec<T>(1, 0, 0)}, cube<T>(k))));
    }
}

TYPED_TEST(KdopKernelTest, BevelledEdgesCutTheCorner) {
  using T = TypeParam;
  // Along x at y = 0.875, z = 0: the plane x - y = -1.5 of the 18-DOP is met at
  // x = -0.625 (t = 2.375), after the cube's face x = -1; the 14-DOP has no such slab (t = 2).
  const Ray<T> ray{vec<T>(-3, 0.875, 0), vec<T>(1, 0, 0)};
  EXPECT_TRUE(hits_at(kdop_slab<T>(ray, cube<T>(18, 1.5)), T(2.375)));
  EXPECT_TRUE(hits_at(kdop_slab<T>(ray, cube<T>(14, 1.5)), T(2)));
  // Exactly in the bevel's plane x - y = -1.5 (n . u == 0): the 0 / 0 of the slab test.
  const Ray<T> in_plane{vec<T>(-2.5, -1, 0), vec<T>(1, 1, 0)};
  EXPECT_TRUE(kdop_slab<T>(in_plane, cube<T>(18, 1.5)).hit);
  EXPECT_TRUE(kdop_robust<T>(in_plane, cube<T>(18, 1.5)).hit);
}

TYPED_TEST(KdopKernelTest, UnknownKAndNonFiniteInput) {
  using T = TypeParam;
  Kdop<T> bad = cube<T>(26);
  bad.k = 12;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  for (const auto& v : kdop_variants) {
    SCOPED_TRACE(std::string(v.name));
    const auto f = v.template kernel<T>();
    EXPECT_TRUE(misses(f({vec<T>(-3, 0, 0), vec<T>(1, 0, 0)}, bad)));
    // A zero direction is degenerate (either answer is accepted): the answer is finite.
    for (const auto& h : {f({vec<T>(-3, 0, 0), vec<T>(0, 0, 0)}, cube<T>(14)),
                          f({Vec3<T>{nan, T(0), T(0)}, vec<T>(1, 0, 0)}, cube<T>(26))})
      EXPECT_TRUE(!h.hit || std::isfinite(h.t));
  }
}

TYPED_TEST(KdopKernelTest, RobustIsConservativeOnFacePlanesAndEdges) {
  test::expect_conservative_on<verify::KdopSpec, TypeParam>(
      "face_plane", &kdop_robust<TypeParam>,
      [](const auto& r, const auto& d) { return kdop_slab<TypeParam>(r, d); },
      &kdop_robust_unrounded_diagonals<TypeParam>);
  test::expect_conservative_on<verify::KdopSpec, TypeParam>(
      "diagonal_edge", &kdop_robust<TypeParam>,
      [](const auto& r, const auto& d) { return kdop_slab<TypeParam>(r, d); },
      &kdop_robust_unrounded_diagonals<TypeParam>);
}

RAYROBUST_BOUNDS_PROPERTIES(KdopBounds, kdop_variants, verify::kdop_classes,
                            verify::KdopSpec::generate)

}  // namespace
}  // namespace rayrobust::kernels
