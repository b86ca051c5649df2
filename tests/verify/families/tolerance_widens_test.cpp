// The policy claim tolerance_widens (policy/policy.hpp) on hand cases, for each family that
// states what its edge tolerance must accept (the spec's tolerance_requires_hit): a ray a
// quarter of the tolerance outside the primitive is required to hit, and is hit by the
// correct kernel under that tolerance and missed without it (so the claim can break); a ray
// twice the tolerance outside is not required; a badly conditioned ray is not judged.
#include <gtest/gtest.h>

#include "rayrobust/kernels/convex.hpp"
#include "rayrobust/kernels/cylinder.hpp"
#include "rayrobust/kernels/triangle.hpp"
#include "rayrobust/verify/claim_check.hpp"
#include "rayrobust/verify/families/convex.hpp"
#include "rayrobust/verify/families/cylinder.hpp"
#include "rayrobust/verify/families/triangle.hpp"

namespace rv = rayrobust::verify;
namespace rk = rayrobust::kernels;
namespace rg = rayrobust::geom;

namespace {

constexpr double eps = 1e-4;  // on double's sweep grid, above 2^14 unit roundoffs

// A ray straight down onto the triangle (0,0,0), (1,0,0), (0,1,0) through (x, y, 0); or
// tilted along x by `run` per unit of height.
rv::TriangleCase<double> triangle_case(double x, double y, double run = 0) {
  rv::TriangleCase<double> c;
  c.ray = {{x - run, y, 1}, {run, 0, -1}};
  c.triangles[0] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  return c;
}
bool triangle_required(const rv::TriangleCase<double>& c) {
  return rv::TriangleSpec::tolerance_requires_hit(c, rv::TriangleSpec::judge(c, false), eps);
}

TEST(ToleranceWidens, TriangleRequiresHitsWithinHalfTheTolerance) {
  EXPECT_TRUE(rv::tolerance_claimed<double>(eps));
  EXPECT_FALSE(rv::tolerance_claimed<float>(1e-4));              // float's grid: 1e-2 and 1e-3 only
  EXPECT_TRUE(triangle_required(triangle_case(0.3, 0.3)));       // inside
  EXPECT_TRUE(triangle_required(triangle_case(0.3, 0)));         // on the edge
  EXPECT_TRUE(triangle_required(triangle_case(0.3, -eps / 4)));  // just outside
  EXPECT_FALSE(triangle_required(triangle_case(0.3, -2 * eps)));      // beyond the tolerance
  EXPECT_FALSE(triangle_required(triangle_case(0.3, -eps / 4, 64)));  // grazing: sine 2^-6

  const auto outside = triangle_case(0.3, -eps / 4);
  const rk::Bounds<double> tolerant{0, eps, false};
  EXPECT_TRUE(rk::moller_trumbore(outside.ray, outside.triangles[0], tolerant).hit);
  EXPECT_TRUE(rk::woop_watertight(outside.ray, outside.triangles[0], tolerant).hit);
  EXPECT_TRUE(rk::buss(outside.ray, outside.triangles[0], tolerant).hit);
  EXPECT_FALSE(rk::moller_trumbore(outside.ray, outside.triangles[0]).hit);
}

// The cylinder base 0, axis (0, 0, 2), radius 1, and a ray in the plane y = 1 + offset,
// rising along x: its line passes the axis at distance 1 + offset.
rv::CylinderCase<double> cylinder_case(double offset, double rise = 0.5) {
  return {{{-3, 1 + offset, 1 - 3 * rise}, {1, 0, rise}}, {{0, 0, 0}, {0, 0, 2}, 1}};
}
bool cylinder_required(const rv::CylinderCase<double>& c) {
  return rv::CylinderSpec::tolerance_requires_hit(c, rv::CylinderSpec::judge(c, false), eps);
}

TEST(ToleranceWidens, CylinderRequiresHitsWithinHalfTheTolerance) {
  EXPECT_TRUE(cylinder_required(cylinder_case(-0.5)));              // through the solid
  EXPECT_TRUE(cylinder_required(cylinder_case(eps / 4)));           // just outside the side
  EXPECT_FALSE(cylinder_required(cylinder_case(2 * eps)));          // beyond the tolerance
  EXPECT_FALSE(cylinder_required(cylinder_case(eps / 4, 0x1p-6)));  // nearly parallel to a cap

  const auto outside = cylinder_case(eps / 4);
  EXPECT_TRUE(rk::cylinder_slab(outside.ray, outside.cylinder, {0, eps, false}).hit);
  EXPECT_FALSE(rk::cylinder_slab(outside.ray, outside.cylinder).hit);
}

// The unit cube as six faces, and a ray along x at height 1 + offset (parallel to the top
// face exactly, which the check admits).
rv::ConvexCase<double> cube_case(double offset) {
  rv::ConvexCase<double> c;
  c.ray = {{-1, 0.5, 1 + offset}, {1, 0, 0}};
  const rg::Vec3<double> normals[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                       {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  const double offsets[6] = {1, 0, 1, 0, 1, 0};
  for (std::size_t i = 0; i < 6; ++i) {
    c.poly.normal[i] = normals[i];
    c.poly.offset[i] = offsets[i];
  }
  c.poly.count = 6;
  return c;
}
bool convex_required(const rv::ConvexCase<double>& c) {
  return rv::ConvexSpec::tolerance_requires_hit(c, rv::ConvexSpec::judge(c, false), eps);
}

TEST(ToleranceWidens, ConvexRequiresHitsWithinHalfTheTolerance) {
  EXPECT_TRUE(convex_required(cube_case(-0.5)));      // through the cube
  EXPECT_TRUE(convex_required(cube_case(0)));         // in the top face's plane
  EXPECT_TRUE(convex_required(cube_case(eps / 4)));   // just above it
  EXPECT_FALSE(convex_required(cube_case(4 * eps)));  // beyond the tolerance
  auto leaving = cube_case(-0.5);                     // from inside: not claimed
  leaving.ray.origin.x = 0.5;
  EXPECT_FALSE(convex_required(leaving));

  const auto outside = cube_case(eps / 4);
  EXPECT_TRUE(rk::convex_kay_kajiya(outside.ray, outside.poly, {0, eps, false}).hit);
  EXPECT_FALSE(rk::convex_kay_kajiya(outside.ray, outside.poly).hit);
}

// tolerance_contained: the top face moved out by 2 eps (|d| + sum |p_k n_k|) = 2 eps (1 +
// 1 + offset) is about 4 eps above the cube; a ray 8 eps above misses it and must not be
// hit (the kernel's band is eps (|d| + |p . n|), about 2 eps), one eps / 4 above is within
// the band, and one through the cube is a hit.
bool convex_forbidden(const rv::ConvexCase<double>& c) {
  return rv::ConvexSpec::tolerance_forbids_hit(c, rv::ConvexSpec::judge(c, false), eps);
}
TEST(ToleranceContained, ConvexForbidsHitsBeyondTwiceTheTolerance) {
  EXPECT_FALSE(convex_forbidden(cube_case(-0.5)));
  EXPECT_FALSE(convex_forbidden(cube_case(eps / 4)));
  EXPECT_FALSE(convex_forbidden(cube_case(3 * eps)));
  EXPECT_TRUE(convex_forbidden(cube_case(8 * eps)));
  const auto beyond = cube_case(8 * eps);
  EXPECT_FALSE(rk::convex_kay_kajiya(beyond.ray, beyond.poly, {0, eps, false}).hit);
}

}  // namespace
