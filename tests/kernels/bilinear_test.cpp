// Tests for rayrobust/kernels/bilinear.hpp and its defects.
//
// Hand cases on the saddle z = u v over the unit square (corners (0, 0, 0), (1, 0, 0),
// (0, 1, 0), (1, 1, 1)) and the saddle z = (1 - 2u)(1 - 2v): small dyadic coordinates on
// which reshetov's arithmetic is exact (each coefficient, root and quotient below is a
// short dyadic), so the answers are checked bit for bit, in float and double. Each
// deliberately wrong variant is shown misbehaving on a pinned case. The Bounds (t_min
// only) are tried as properties on the campaign's own generated cases, every class.
#include "rayrobust/kernels/bilinear.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>

#include "rayrobust/kernels/bilinear_variants.hpp"
#include "rayrobust/verify/families/bilinear.hpp"
#include "support/bounds_properties.hpp"
#include "support/kernel_support.hpp"

namespace rayrobust::kernels {
namespace {

template <class T>
using V = geom::Vec3<T>;

template <class T>
geom::BilinearPatch<T> saddle() {  // z = u v
  return {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 1}};
}
template <class T>
geom::BilinearPatch<T> twisted() {  // z = (1 - 2u)(1 - 2v)
  return {{0, 0, 1}, {1, 0, -1}, {0, 1, -1}, {1, 1, 1}};
}
template <class T>
geom::BilinearPatch<T> square() {  // z = 0
  return {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
}
template <class T>
geom::Ray<T> down(T x, T y) {
  return {{x, y, 5}, {0, 0, -1}};
}

template <class T>
class BilinearKernels : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(BilinearKernels, Scalars);

TYPED_TEST(BilinearKernels, ReshetovHitsTheSaddleAtTheExactPoint) {
  using T = TypeParam;
  // q(1/2, 1/2) = (1/2, 1/2, 1/4): t = 5 - 1/4.
  const auto h = bilinear_reshetov(down<T>(0.5, 0.5), saddle<T>());
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.t, T(4.75));
  EXPECT_EQ(h.u, T(0.5));
  EXPECT_EQ(h.v, T(0.5));
  // q(1/4, 3/4) = (1/4, 3/4, 3/16).
  const auto g = bilinear_reshetov(down<T>(0.25, 0.75), saddle<T>());
  ASSERT_TRUE(g.hit);
  EXPECT_EQ(g.t, T(5 - 3.0 / 16));
  EXPECT_EQ(g.u, T(0.25));
  EXPECT_EQ(g.v, T(0.75));
}

TYPED_TEST(BilinearKernels, EdgesAndCornersAreInsideBeyondIsNot) {
  using T = TypeParam;
  const auto edge = bilinear_reshetov(down<T>(1, 0.5), saddle<T>());  // u = 1, z = 1/2
  ASSERT_TRUE(edge.hit);
  EXPECT_EQ(edge.t, T(4.5));
  const auto corner = bilinear_reshetov(down<T>(1, 1), saddle<T>());  // z = 1
  ASSERT_TRUE(corner.hit);
  EXPECT_EQ(corner.t, T(4));
  EXPECT_FALSE(bilinear_reshetov(down<T>(0.5, 1.5), saddle<T>()).hit);
  EXPECT_FALSE(bilinear_reshetov(down<T>(1.25, 0.5), saddle<T>()).hit);
  // Behind the origin: the patch is below and the ray goes up.
  EXPECT_FALSE(bilinear_reshetov<T>({{0.5, 0.5, 5}, {0, 0, 1}}, saddle<T>()).hit);
}

TYPED_TEST(BilinearKernels, TheNearerOfTwoCrossingsIsKept) {
  using T = TypeParam;
  // Along the diagonal at height 1/4 the twisted patch is (1 - 2s)^2: crossings at
  // s = 1/4 and 3/4, from either end at t = 3/4 and 5/4.
  const geom::Ray<T> forth{{-0.5, -0.5, 0.25}, {1, 1, 0}}, back{{1.5, 1.5, 0.25}, {-1, -1, 0}};
  for (const auto& ray : {forth, back}) {
    const auto h = bilinear_reshetov(ray, twisted<T>());
    ASSERT_TRUE(h.hit);
    EXPECT_EQ(h.t, T(0.75));
  }
  // first_root keeps u1's crossing whichever is nearer: one of the two rays gets the far one.
  const auto f = bilinear_reshetov<T, BilinearDefect::first_root>(forth, twisted<T>());
  const auto b = bilinear_reshetov<T, BilinearDefect::first_root>(back, twisted<T>());
  ASSERT_TRUE(f.hit && b.hit);
  EXPECT_TRUE(f.t == T(1.25) || b.t == T(1.25)) << f.t << " " << b.t;
}

TYPED_TEST(BilinearKernels, NoVTestHitsBeyondTheEdge) {
  using T = TypeParam;
  // u = 1/2, v = 3/2: the rule line at u = 1/2 crossed beyond v = 1.
  EXPECT_FALSE(bilinear_reshetov(down<T>(0.5, 1.5), saddle<T>()).hit);
  const auto h = bilinear_reshetov<T, BilinearDefect::no_v_test>(down<T>(0.5, 1.5), saddle<T>());
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.t, T(5 - 0.75));
}

TYPED_TEST(BilinearKernels, TwoTrianglesOnAPlanarPatchIsThePatch) {
  using T = TypeParam;
  const auto h = bilinear_two_triangles(down<T>(0.25, 0.75), square<T>());
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.t, T(5));
  EXPECT_EQ(h.u, T(0.25));
  EXPECT_EQ(h.v, T(0.75));
  const auto r = bilinear_reshetov(down<T>(0.25, 0.75), square<T>());
  ASSERT_TRUE(r.hit);
  EXPECT_EQ(r.t, T(5));
  EXPECT_FALSE(bilinear_two_triangles(down<T>(1.25, 0.75), square<T>()).hit);
  // On the saddle the chord (q00, q11) is above the surface at its middle (z 1/2 against 1/4).
  const auto s = bilinear_two_triangles(down<T>(0.5, 0.5), saddle<T>());
  ASSERT_TRUE(s.hit);
  EXPECT_EQ(s.t, T(4.5));
}

TYPED_TEST(BilinearKernels, AParallelRayAndNonFiniteInputAreMisses) {
  using T = TypeParam;
  // In the plane of the flat square, along x: a == 0 and b == 0: no root.
  EXPECT_FALSE(bilinear_reshetov<T>({{-1, 0.5, 0}, {1, 0, 0}}, square<T>()).hit);
  const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
  for (const auto& v : bilinear_variants) {
    EXPECT_FALSE(v.template kernel<T>()(down<T>(nan, 0.5), saddle<T>()).hit) << v.name;
    EXPECT_FALSE(v.template kernel<T>()({{0.5, 0.5, 5}, {0, 0, inf}}, saddle<T>()).hit) << v.name;
    EXPECT_FALSE(v.template kernel<T>()({{0.5, 0.5, 5}, {0, 0, 0}}, saddle<T>()).hit) << v.name;
  }
}

TYPED_TEST(BilinearKernels, TMinRejectsTheNearCrossingAndKeepsTheFar) {
  using T = TypeParam;
  const geom::Ray<T> forth{{-0.5, -0.5, 0.25}, {1, 1, 0}};
  Bounds<T> b;
  b.t_min = T(1);
  const auto h = bilinear_reshetov(forth, twisted<T>(), b);
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.t, T(1.25));
}

// A campaign case's ray and its first patch (the kernels take one patch).
template <class T>
struct RayPatch {
  geom::Ray<T> ray;
  geom::BilinearPatch<T> patch;
};
template <class T>
RayPatch<T> first_patch(std::uint64_t seed, std::string_view cls, std::uint64_t index) {
  const auto c = verify::BilinearSpec::generate<T>(seed, cls, index);
  return {c.ray, c.surface.first};
}

}  // namespace

RAYROBUST_BOUNDS_PROPERTIES(BilinearBounds, bilinear_variants, verify::bilinear_classes,
                            first_patch)

}  // namespace rayrobust::kernels
