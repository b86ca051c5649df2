// Ray-Bezier patch kernels (kernels/bezier.hpp): hand cases with exact answers, the two
// deliberate defects each shown on a case that exposes it, and non-finite input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>

#include "rayrobust/kernels/bezier_variants.hpp"

namespace {

using namespace rayrobust;
using kernels::BezierHit;

// The dome: control grid (i, j, z), z = 1 on the four inner points, 0 elsewhere. Its top
// q(1/2, 1/2) = (1.5, 1.5, 9/16) (the inner weights 3/8 + 3/8 squared), every boundary
// curve in z = 0.
template <class T>
geom::BezierPatch<T> dome() {
  geom::BezierPatch<T> b;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      b.point(i, j) = {T(i), T(j), (i == 1 || i == 2) && (j == 1 || j == 2) ? T(1) : T(0)};
  return b;
}

// The bulge: the dome with its inner points at z = 4 (q(1/2, v) reaches 9/4 at v = 1/2), and
// a ray grazing along x at height z = 1, through its two walls.
template <class T>
geom::BezierPatch<T> bulge() {
  auto b = dome<T>();
  for (int i = 1; i < 3; ++i)
    for (int j = 1; j < 3; ++j) b.point(i, j).z = T(4);
  return b;
}
template <class T>
const geom::Ray<T> along_the_bulge{{T(-2), T(1.5), T(1)}, {T(1), T(0), T(0)}};

template <class T>
class BezierKernels : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(BezierKernels, Scalars);

TYPED_TEST(BezierKernels, EveryKernelHitsTheDomeTopAtItsExactT) {
  using T = TypeParam;
  const geom::Ray<T> down{{T(1.5), T(1.5), T(5)}, {T(0), T(0), T(-1)}};
  for (const auto& v : kernels::bezier_variants) {
    const BezierHit<T> h = v.template kernel<T>()(down, dome<T>());
    ASSERT_TRUE(h.hit) << v.name;
    // t = 5 - 9/16, exact in both scalars; Newton and the polish reach it within 4 ULPs,
    // the tessellations' grid contains the top exactly (N even).
    EXPECT_NEAR(double(h.t), 5 - 9.0 / 16, 4 * 5 * std::numeric_limits<T>::epsilon()) << v.name;
    EXPECT_NEAR(double(h.u), 0.5, 1e-3) << v.name;
    EXPECT_NEAR(double(h.v), 0.5, 1e-3) << v.name;
    EXPECT_GT(h.work, 0) << v.name;
  }
}

TYPED_TEST(BezierKernels, NoKernelHitsBeyondTheSquare) {
  using T = TypeParam;
  // The dome's surface continued beyond u = 1 (x > 3) is not the patch: a ray down at
  // x = 3.25 meets the polynomial surface (near z = 0 there) but not the patch.
  const geom::Ray<T> down{{T(3.25), T(1.5), T(5)}, {T(0), T(0), T(-1)}};
  for (const auto& v : kernels::bezier_variants)
    EXPECT_FALSE(v.template kernel<T>()(down, dome<T>()).hit) << v.name;
}

TYPED_TEST(BezierKernels, NewtonOutsideDomainKeepsTheRootBeyondTheSquare) {
  using T = TypeParam;
  const geom::Ray<T> down{{T(3.25), T(1.5), T(5)}, {T(0), T(0), T(-1)}};
  const auto h = kernels::bezier_newton_outside_domain(down, dome<T>());
  ASSERT_TRUE(h.hit);
  EXPECT_GT(double(h.u), 1.0);  // the root of the continued surface, x = 3.25 at u > 1
}

TYPED_TEST(BezierKernels, CornerBoxCullsTheBulge) {
  using T = TypeParam;
  // The bulge's four corners are at z = 0: the ray crosses the bulge but passes above the
  // corners' box (flat at z = 0), which culls the whole patch.
  const auto b = bulge<T>();
  const auto& along = along_the_bulge<T>;
  EXPECT_TRUE(kernels::bezier_subdivision(along, b).hit);
  EXPECT_FALSE(kernels::bezier_subdivision_corner_bbox(along, b).hit);
}

// Clipping on the bulge (a ray grazing along x at z = 1, through the two walls of the bulge):
// the nearer crossing, on the wall facing the origin (x < 1.5), as subdivision finds it; and
// the clips did the work (no more clips than the budget).
TYPED_TEST(BezierKernels, ClippingFindsTheNearerWallOfTheBulge) {
  using T = TypeParam;
  const auto b = bulge<T>();
  const auto& along = along_the_bulge<T>;
  const auto c = kernels::bezier_clipping(along, b);
  const auto s = kernels::bezier_subdivision(along, b);
  ASSERT_TRUE(c.hit);
  ASSERT_TRUE(s.hit);
  EXPECT_LT(double(c.t), 3.5);  // x = -2 + t < 1.5
  EXPECT_NEAR(double(c.t), double(s.t), 64 * double(std::numeric_limits<T>::epsilon()) * 4);
  EXPECT_GT(c.work, 0);
  EXPECT_LE(c.work, kernels::clipping_budget);
}

// Clipping with a huge direction (float, |d| = 2^46, t about 2^-44): the ray-space frame is
// made from the direction scaled to unit size, so the clips' products of distances stay in
// range (unscaled, n2 = d x (d x e) is 2^92 and the clips overflow: a false miss).
TEST(BezierClipping, AHugeDirectionStillHits) {
  const auto b = dome<float>();
  const geom::Ray<float> down{{1.25f, 1.75f, 5.0f}, {0.0f, 0.0f, -0x1p46f}};
  const auto c = kernels::bezier_clipping(down, b);
  const auto s = kernels::bezier_subdivision(down, b);
  ASSERT_TRUE(s.hit);
  ASSERT_TRUE(c.hit);
  EXPECT_NEAR(double(c.t) / double(s.t), 1.0, 1e-5);
}

// Clipping on a patch at 2^28 to 2^29 from the origin, a few units wide (double; the grid
// class's case 660 of seed 1, whose exact answer is a hit at (1/2, 1/2), t = 327/128, margin
// 1/2): Newton's step test (2^6 unit roundoffs of u and v) is below what q(u, v) can be
// evaluated to at such coordinates, so the final step's Newton never converges by it; the
// root is accepted by its residual instead (a false miss before, as 17 of the grid class's
// 1500 were).
TEST(BezierClipping, APatchAtLargeCoordinatesStillHits) {
  const char* grid[16][3] = {{"0x1.812b168p+28", "-0x1.85b59a78p+29", "0x1.99826c6p+29"},
                             {"0x1.812b168p+28", "-0x1.85b59a7p+29", "0x1.99826c5p+29"},
                             {"0x1.812b168p+28", "-0x1.85b59a68p+29", "0x1.99826c5p+29"},
                             {"0x1.812b168p+28", "-0x1.85b59a6p+29", "0x1.99826c68p+29"},
                             {"0x1.812b169p+28", "-0x1.85b59a78p+29", "0x1.99826c6p+29"},
                             {"0x1.812b169p+28", "-0x1.85b59a7p+29", "0x1.99826c5p+29"},
                             {"0x1.812b169p+28", "-0x1.85b59a68p+29", "0x1.99826c6p+29"},
                             {"0x1.812b169p+28", "-0x1.85b59a6p+29", "0x1.99826c6p+29"},
                             {"0x1.812b16ap+28", "-0x1.85b59a78p+29", "0x1.99826c6p+29"},
                             {"0x1.812b16ap+28", "-0x1.85b59a7p+29", "0x1.99826c7p+29"},
                             {"0x1.812b16ap+28", "-0x1.85b59a68p+29", "0x1.99826c68p+29"},
                             {"0x1.812b16ap+28", "-0x1.85b59a6p+29", "0x1.99826c68p+29"},
                             {"0x1.812b16bp+28", "-0x1.85b59a78p+29", "0x1.99826c5p+29"},
                             {"0x1.812b16bp+28", "-0x1.85b59a7p+29", "0x1.99826c58p+29"},
                             {"0x1.812b16bp+28", "-0x1.85b59a68p+29", "0x1.99826c58p+29"},
                             {"0x1.812b16bp+28", "-0x1.85b59a6p+29", "0x1.99826c6p+29"}};
  geom::BezierPatch<double> b;
  for (int k = 0; k < 16; ++k)
    b.points[std::size_t(k)] = {std::strtod(grid[k][0], nullptr), std::strtod(grid[k][1], nullptr),
                                std::strtod(grid[k][2], nullptr)};
  const geom::Ray<double> down{
      {std::strtod("0x1.812b1698p+28", nullptr), std::strtod("-0x1.85b59a6cp+29", nullptr),
       std::strtod("0x1.99826c88p+29", nullptr)},
      {0.0, 0.0, -2.0}};
  const auto c = kernels::bezier_clipping(down, b);
  ASSERT_TRUE(c.hit);
  EXPECT_NEAR(c.t, 327.0 / 128.0, 1e-6);
  EXPECT_NEAR(c.u, 0.5, 1e-6);
  EXPECT_NEAR(c.v, 0.5, 1e-6);
}

TYPED_TEST(BezierKernels, NonFiniteInputIsAMissNeverACrash) {
  using T = TypeParam;
  auto b = dome<T>();
  b.point(1, 1).z = std::numeric_limits<T>::quiet_NaN();
  const geom::Ray<T> down{{T(1.5), T(1.5), T(5)}, {T(0), T(0), T(-1)}};
  for (const auto& v : kernels::bezier_variants) {
    const auto h = v.template kernel<T>()(down, b);
    EXPECT_TRUE(!h.hit || (std::isfinite(h.t) && std::isfinite(h.u))) << v.name;
  }
  const geom::Ray<T> nowhere{{T(1.5), T(1.5), T(5)}, {T(0), T(0), T(0)}};
  for (const auto& v : kernels::bezier_variants)
    EXPECT_FALSE(v.template kernel<T>()(nowhere, dome<T>()).hit) << v.name;
}

}  // namespace
