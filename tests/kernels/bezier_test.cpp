// Ray-Bezier patch kernels (kernels/bezier.hpp): hand cases with exact answers, the two
// deliberate defects each shown on a case that exposes it, and non-finite input; then the
// degrees other than bicubic: exact degree elevation (the same surface, so the same hits and
// bit-identical evaluations), de Casteljau's halves, a bilinear patch, a ruled (1, 5) patch
// and a 7 x 5 patch at known points, and out-of-range degrees.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "rayrobust/kernels/bezier_variants.hpp"
#include "support/test_support.hpp"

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
    b.point(k / 4, k % 4) = {std::strtod(grid[k][0], nullptr), std::strtod(grid[k][1], nullptr),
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

// Degrees other than bicubic.

// A patch of degrees m x n with control points f(i, j).
template <class T, class F>
geom::BezierPatch<T> patch_of(int m, int n, F&& f) {
  geom::BezierPatch<T> b;
  b.degree_u = m, b.degree_v = n;
  for (int i = 0; i <= m; ++i)
    for (int j = 0; j <= n; ++j) b.point(i, j) = f(i, j);
  return b;
}

// Degree elevation along u (along_u) or v, degree k to k + 1: P'_i = (i / (k + 1)) P_(i-1) +
// (1 - i / (k + 1)) P_i (Farin, "Curves and Surfaces for CAGD", degree elevation), the same
// surface with one more row (or column) of control points. Exact where k + 1 is 2 or 4 and
// the points are small dyadic numbers (the weights are halves or quarters).
template <class T>
geom::BezierPatch<T> elevate(const geom::BezierPatch<T>& b, bool along_u) {
  const int k = along_u ? b.degree_u : b.degree_v, across = along_u ? b.degree_v : b.degree_u;
  const auto at = [&](int i, int j) { return along_u ? b.point(i, j) : b.point(j, i); };
  geom::BezierPatch<T> e;
  e.degree_u = b.degree_u + (along_u ? 1 : 0), e.degree_v = b.degree_v + (along_u ? 0 : 1);
  for (int i = 0; i <= k + 1; ++i)
    for (int j = 0; j <= across; ++j) {
      const T a = T(i) / T(k + 1);
      const geom::Vec3<T> p = i == 0       ? at(0, j)
                              : i == k + 1 ? at(k, j)
                                           : a * at(i - 1, j) + (T(1) - a) * at(i, j);
      (along_u ? e.point(i, j) : e.point(j, i)) = p;
    }
  return e;
}
// b elevated along u, along v, and both.
template <class T>
std::array<geom::BezierPatch<T>, 3> elevations(const geom::BezierPatch<T>& b) {
  return {elevate(b, true), elevate(b, false), elevate(elevate(b, true), false)};
}

// The bilinear saddle, degree 1 x 1: corners (0, 0, 0), (4, 0, 0), (0, 4, 0), (4, 4, 4), so
// q(u, v) = (4u, 4v, 4uv): z = xy / 4 over [0, 4]^2.
template <class T>
geom::BezierPatch<T> saddle() {
  return patch_of<T>(1, 1, [](int i, int j) {
    return geom::Vec3<T>{T(4 * i), T(4 * j), T(4 * i * j)};
  });
}

// A twisted strip ruled along u, degree 1 x 5: rows at x = 0 and 4, y = j, z = 1 (row 0) and
// -1 (row 1) on the inner points, 0 on the ends. Linear precision gives x = 4u, y = 5v, and
// z = (1 - 2u)(1 - (1 - v)^5 - v^5) (the inner weights are 1 less the two end ones); each
// line u -> q(u, v) is straight.
template <class T>
geom::BezierPatch<T> ruled() {
  return patch_of<T>(1, 5, [](int i, int j) {
    const T z = j == 0 || j == 5 ? T(0) : i == 0 ? T(1) : T(-1);
    return geom::Vec3<T>{T(4 * i), T(j), z};
  });
}

// A bump of degree 7 x 5: P_ij = (i, j, a_i b_j), a_i, b_j 1 inside and 0 at the ends, so
// q(u, v) = (7u, 5v, A(u) B(v)), A = 1 - (1 - u)^7 - u^7, B = 1 - (1 - v)^5 - v^5.
template <class T>
geom::BezierPatch<T> bump75() {
  return patch_of<T>(7, 5, [](int i, int j) {
    const bool inner = i > 0 && i < 7 && j > 0 && j < 5;
    return geom::Vec3<T>{T(i), T(j), inner ? T(1) : T(0)};
  });
}

// Where every kernel must hit at a known t: within 4 ulps of t, and (u, v) within 2^-10 of
// the known point (for the tessellations, whose (u, v) is the quad's, the point is on their
// grid, where their triangles meet the patch).
template <class T>
void expect_hit_at(const char* what, const geom::BezierPatch<T>& b, const geom::Ray<T>& ray,
                   double t, double u, double v) {
  for (const auto& k : kernels::bezier_variants) {
    const BezierHit<T> h = k.template kernel<T>()(ray, b);
    ASSERT_TRUE(h.hit) << what << ": " << k.name << ", ray " << test::hex(ray);
    EXPECT_LE(fp::ulp_distance(h.t, T(t)), 4u) << what << ": " << k.name << " t " << test::hex(h.t);
    EXPECT_NEAR(double(h.u), u, 0x1p-10) << what << ": " << k.name;
    EXPECT_NEAR(double(h.v), v, 0x1p-10) << what << ": " << k.name;
  }
}

// The saddle down at (1, 2) = q(1/4, 1/2), z = 1/2: t = 9/2.
TYPED_TEST(BezierKernels, EveryKernelHitsTheBilinearSaddleAtItsExactT) {
  using T = TypeParam;
  expect_hit_at<T>("saddle", saddle<T>(), {{T(1), T(2), T(5)}, {T(0), T(0), T(-1)}}, 4.5, 0.25,
                   0.5);
}

// Obliquely through q(3/8, 5/8) = (3/2, 5/2, 15/16), from (7/2, 1/2, 79/16) along (-1, 1, -2):
// z - xy/4 along the ray is (t^2 - 11 t + 18) / 4, roots t = 2 (in the square) and 9 (at x =
// -11/2, beyond it). Newton, subdivision and clipping within 4 ulps of 2. The tessellations
// hit their chords: at N = 4 the point is the centre of a quad of side h = 1, where the
// diagonal's chord is h^2 / 16 = 1/16 above the saddle (measured: t = 2 - 1/32), and N = 16
// has it on its grid: t within 1/8.
TYPED_TEST(BezierKernels, TheBilinearSaddleIsHitObliquelyAtItsNearerRoot) {
  using T = TypeParam;
  const geom::Ray<T> ray{{T(3.5), T(0.5), T(4.9375)}, {T(-1), T(1), T(-2)}};
  for (const auto& k : kernels::bezier_variants) {
    const BezierHit<T> h = k.template kernel<T>()(ray, saddle<T>());
    ASSERT_TRUE(h.hit) << k.name;
    if (std::string(k.name).find("tessellate") != std::string::npos) {
      EXPECT_NEAR(double(h.t), 2.0, 0.125) << k.name;
    } else {
      EXPECT_LE(fp::ulp_distance(h.t, T(2)), 4u) << k.name << " t " << test::hex(h.t);
      EXPECT_NEAR(double(h.u), 0.375, 0x1p-10) << k.name;
      EXPECT_NEAR(double(h.v), 0.625, 0x1p-10) << k.name;
    }
  }
}

// The ruled strip down at (1, 5/4) = q(1/4, 1/4), z = (1/2)(1 - 243/1024 - 1/1024) = 195/512,
// and at (3, 5/2) = q(3/4, 1/2), z = (-1/2)(15/16) = -15/32 (both on the tessellations' grids).
TYPED_TEST(BezierKernels, EveryKernelHitsTheRuledStripAtItsExactT) {
  using T = TypeParam;
  const auto b = ruled<T>();
  expect_hit_at<T>("ruled, upper half", b, {{T(1), T(1.25), T(5)}, {T(0), T(0), T(-1)}},
                   5 - 195.0 / 512, 0.25, 0.25);
  expect_hit_at<T>("ruled, lower half", b, {{T(3), T(2.5), T(5)}, {T(0), T(0), T(-1)}},
                   5 + 15.0 / 32, 0.75, 0.5);
}

// The 7 x 5 bump along its normal at q(1/4, 1/2) = (7/4, 5/2, A B): A = 1 - (3/4)^7 - (1/4)^7 =
// 3549/4096, B = 15/16, so z = 53235/65536; qu = (7, 0, A' B) with A' = 7 ((3/4)^6 - (1/4)^6) =
// 637/512, qv = (0, 5, 0) (B' = 0 at 1/2); the normal qu x qv = (-47775/8192, 0, 35). The ray
// from q + n along -n meets the patch at t = 1 (it comes down on the bump from above: nowhere
// nearer is it below the surface), all exact in float.
TYPED_TEST(BezierKernels, EveryKernelHitsTheDegree7x5BumpAlongItsNormal) {
  using T = TypeParam;
  const geom::Ray<T> ray{{T(-33439.0 / 8192), T(2.5), T(2346995.0 / 65536)},
                         {T(47775.0 / 8192), T(0), T(-35)}};
  expect_hit_at<T>("bump 7 x 5", bump75<T>(), ray, 1.0, 0.25, 0.5);
  // And down onto its top, q(1/2, 1/2) = (7/2, 5/2, (63/64)(15/16)).
  expect_hit_at<T>("bump 7 x 5, top", bump75<T>(), {{T(3.5), T(2.5), T(3)}, {T(0), T(0), T(-1)}},
                   3 - 945.0 / 1024, 0.5, 0.5);
}

// Exact degree elevation changes the control net, not the surface: every kernel hits the
// elevated dome (4 x 3, 3 x 4, 4 x 4) and the elevated saddle (2 x 1, 1 x 2, 2 x 2) where it
// hits the original, at a t within 4 ulps (the two nets round their evaluations differently:
// Newton's roots, and the tessellations' grid points, move by an ulp or so; measured: at most
// 1), (u, v) within 2^-16.
TYPED_TEST(BezierKernels, ExactDegreeElevationKeepsEveryKernelsHit) {
  using T = TypeParam;
  const auto dome_aim = kernels::bezier_detail::evaluate(dome<T>(), T(0.375), T(0.625)).q;
  const geom::Vec3<T> oblique{T(-1), T(0.5), T(-2)};
  struct Case {
    const char* what;
    geom::BezierPatch<T> b;
    geom::Ray<T> ray;
  };
  const Case cases[] = {
      {"dome, down on its top", dome<T>(), {{T(1.5), T(1.5), T(5)}, {T(0), T(0), T(-1)}}},
      {"dome, obliquely at q(3/8, 5/8)", dome<T>(), {dome_aim - T(2) * oblique, oblique}},
      {"saddle, down", saddle<T>(), {{T(1), T(2), T(5)}, {T(0), T(0), T(-1)}}},
      {"saddle, obliquely", saddle<T>(), {{T(3.5), T(0.5), T(4.9375)}, {T(-1), T(1), T(-2)}}},
  };
  for (const auto& c : cases) {
    for (const auto& k : kernels::bezier_variants) {
      const auto kernel = k.template kernel<T>();
      const BezierHit<T> h0 = kernel(c.ray, c.b);
      ASSERT_TRUE(h0.hit) << c.what << ": " << k.name;
      for (const auto& e : elevations(c.b)) {
        const BezierHit<T> h = kernel(c.ray, e);
        const std::string where = std::string(c.what) + ", elevated to " +
                                  std::to_string(e.degree_u) + " x " + std::to_string(e.degree_v) +
                                  ": " + std::string(k.name);
        ASSERT_TRUE(h.hit) << where;
        EXPECT_LE(fp::ulp_distance(h.t, h0.t), 4u)
            << where << " t " << test::hex(h.t) << " vs " << test::hex(h0.t);
        EXPECT_NEAR(double(h.u), double(h0.u), 0x1p-16) << where;
        EXPECT_NEAR(double(h.v), double(h0.v), 0x1p-16) << where;
      }
    }
  }
}

// Degrees out of 1 .. 7 are no patch: every kernel misses, having done nothing (and reads no
// point past the net).
TYPED_TEST(BezierKernels, AnOutOfRangeDegreeIsAMiss) {
  using T = TypeParam;
  const geom::Ray<T> down{{T(1.5), T(1.5), T(5)}, {T(0), T(0), T(-1)}};
  for (const auto& [m, n] :
       {std::pair{0, 3}, std::pair{3, 0}, std::pair{8, 3}, std::pair{3, 8}, std::pair{-1, 3}}) {
    auto b = dome<T>();
    b.degree_u = m, b.degree_v = n;
    for (const auto& k : kernels::bezier_variants) {
      const auto h = k.template kernel<T>()(down, b);
      EXPECT_FALSE(h.hit) << k.name << " at " << m << " x " << n;
      EXPECT_EQ(h.work, 0) << k.name;
    }
    for (const auto& k : kernels::bezier_wrong_variants)
      EXPECT_FALSE(k.template kernel<T>()(down, b).hit) << k.name << " at " << m << " x " << n;
  }
}

// An integer uniform in [lo, hi) whatever RapidCheck's size (its inRange narrows the range
// at small sizes), and a double uniform in [lo, hi] on a grid of 2^20 steps.
int uniform_int(int lo, int hi) {
  return *rc::gen::resize(rc::kNominalSize, rc::gen::inRange(lo, hi));
}
double uniform(double lo, double hi) {
  return lo + (hi - lo) * double(uniform_int(0, (1 << 20) + 1)) / double(1 << 20);
}
// Generated nets of small integers (coordinates in [-4, 4]), degrees m x n.
template <class T>
geom::BezierPatch<T> integer_net(int m, int n) {
  return patch_of<T>(m, n, [](int, int) {
    const T x = T(uniform_int(-4, 5)), y = T(uniform_int(-4, 5)), z = T(uniform_int(-4, 5));
    return geom::Vec3<T>{x, y, z};
  });
}
// A parameter in {0, 1/4, 1/2, 3/4, 1}.
template <class T>
T quarter() {
  return T(uniform_int(0, 5)) / T(4);
}

// evaluate on a net of degree 1 or 3 and on its exact elevation (to 2 or 4) gives the same
// q, qu and qv, exactly: at quarter parameters every weight (the cubic's closed forms, the
// other degrees' recurrence, and the derivatives') is a dyadic number of at most 8 bits per
// factor, and every product and sum of them with the nets' points fits in a float's 24 bits.
template <class T>
void elevation_keeps_the_evaluation_exactly() {
  const int m = 2 * uniform_int(0, 2) + 1, n = 2 * uniform_int(0, 2) + 1;
  const auto b = integer_net<T>(m, n);
  const auto e = elevations(b)[std::size_t(uniform_int(0, 3))];
  const T u = quarter<T>(), v = quarter<T>();
  RC_CLASSIFY(b.bicubic(), "bicubic");
  const auto x = kernels::bezier_detail::evaluate(b, u, v);
  const auto y = kernels::bezier_detail::evaluate(e, u, v);
  RC_ASSERT(x.q == y.q);
  RC_ASSERT(x.qu == y.qu);
  RC_ASSERT(x.qv == y.qv);
}
RAYROBUST_RC_PROP_FOR_SCALARS(BezierEvaluation, ElevationKeepsTheEvaluationExactly,
                              elevation_keeps_the_evaluation_exactly)

// de Casteljau's halves of a net of any degrees (1 .. 7 each), split along u or v, are the
// patch over [0, 1/2] and [1/2, 1]: lo at s is b at s / 2 and hi at s is b at (1 + s) / 2,
// exactly in double at quarter parameters (weights of at most 21 bits, points of 7 fractional
// bits: every term and partial sum fits in 53 bits), with b's degrees and the storage past
// their points zero.
RC_GTEST_PROP(BezierEvaluation, DeCasteljauHalvesAreThePatchExactly, ()) {
  const int m = uniform_int(1, 8), n = uniform_int(1, 8);
  const auto b = integer_net<double>(m, n);
  const bool along_u = uniform_int(0, 2) == 0;
  geom::BezierPatch<double> lo, hi;
  kernels::bezier_detail::split(b, along_u, lo, hi);
  for (const auto* half : {&lo, &hi}) {
    RC_ASSERT(half->degree_u == m && half->degree_v == n);
    RC_ASSERT(std::all_of(half->net.begin() + std::ptrdiff_t(half->count()), half->net.end(),
                          [](const geom::Vec3<double>& p) { return p == geom::Vec3<double>{}; }));
  }
  const double s = quarter<double>(), r = quarter<double>();
  using kernels::bezier_detail::evaluate;
  const auto at = [&](const geom::BezierPatch<double>& x, double a) {
    return along_u ? evaluate(x, a, r).q : evaluate(x, r, a).q;
  };
  RC_ASSERT(at(lo, s) == at(b, s / 2));
  RC_ASSERT(at(hi, s) == at(b, (1 + s) / 2));
}

// Every hit of Newton, subdivision and clipping on a patch of random degrees (1 .. 7 each) is
// a point of the patch: (u, v) in the square, t > 0, and q(u, v) within rounding of the ray at
// t (2^10 unit roundoffs of the magnitudes involved: a root Newton converged to is within a
// few, and clipping's residual test accepts 16). Patches: heights uniform in [-1, 1] over the
// lattice (3i / m, 3j / n); rays aimed at q(u*, v*), (u*, v*) in [0.1, 0.9]^2, from 4 above it and
// up to 4 aside (some grazing).
template <class T>
void hits_are_on_the_patch() {
  const int m = uniform_int(1, 8), n = uniform_int(1, 8);
  const auto b = patch_of<T>(m, n, [&](int i, int j) {
    return geom::Vec3<T>{T(3 * i) / T(m), T(3 * j) / T(n), T(uniform(-1, 1))};
  });
  const T us = T(uniform(0.1, 0.9)), vs = T(uniform(0.1, 0.9));
  const auto aim = kernels::bezier_detail::evaluate(b, us, vs).q;
  const geom::Vec3<T> origin = aim + geom::Vec3<T>{T(uniform(-4, 4)), T(uniform(-4, 4)), T(4)};
  const geom::Ray<T> ray{origin, aim - origin};
  RC_CLASSIFY(m == 1 || n == 1, "a straight direction");
  RC_CLASSIFY(b.bicubic(), "bicubic");
  const auto largest = [](const geom::Vec3<T>& x) {
    return std::max({std::abs(x.x), std::abs(x.y), std::abs(x.z)});
  };
  T pmax = 0;
  for (const auto& p : b.used()) pmax = std::max(pmax, largest(p));
  for (const char* name : {"bezier.newton", "bezier.subdivision", "bezier.clipping"}) {
    const BezierHit<T> h =
        test::variant_named(kernels::bezier_variants, name).template kernel<T>()(ray, b);
    RC_CLASSIFY(h.hit, std::string(name) + " hits");
    if (!h.hit) continue;
    RC_ASSERT(h.t > T(0));
    RC_ASSERT(h.u >= T(0) && h.u <= T(1) && h.v >= T(0) && h.v <= T(1));
    const auto r =
        kernels::bezier_detail::evaluate(b, h.u, h.v).q - (ray.origin + h.t * ray.direction);
    const T tolerance = T(1024) * std::numeric_limits<T>::epsilon() / T(2) *
                        (pmax + largest(ray.origin) + h.t * largest(ray.direction));
    RC_ASSERT(largest(r) <= tolerance);
  }
}
RAYROBUST_RC_PROP_FOR_SCALARS(BezierKernelsOfAnyDegree, HitsAreOnThePatch, hits_are_on_the_patch)

}  // namespace
