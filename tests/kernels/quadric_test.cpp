// Tests for rayrobust/kernels/quadric.hpp and quadric_wrong.hpp.
//
// Hand-made cases use small integer coefficients and coordinates, so that every
// operation of every kernel is exact and the answers are checked bit for bit, for float
// and double: the shapes (sphere, plane, hyperboloid, a negated f), the degenerate
// branches (a == 0, a == b == 0, the ray in the surface), tangents, origins on the
// surface, NaN and overflow. A nearly degenerate direction shows what the stable roots
// buy. Each deliberately wrong variant is shown misbehaving on a pinned case.
#include "rayrobust/kernels/quadric.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rayrobust/kernels/quadric_variants.hpp"
#include "rayrobust/kernels/quadric_wrong.hpp"
#include "support/test_support.hpp"

namespace rayrobust::kernels {
namespace {

using geom::Quadric;
using geom::Ray;

template <class T>
Ray<T> ray(double px, double py, double pz, double ux, double uy, double uz) {
  return {{T(px), T(py), T(pz)}, {T(ux), T(uy), T(uz)}};
}

// x^2 + y^2 + z^2 - 1, times s.
template <class T>
Quadric<T> unit_sphere(double s = 1) {
  Quadric<T> q;
  q.A = q.B = q.C = T(s);
  q.K = T(-s);
  return q;
}

template <class T>
Quadric<T> plane_z() {  // z = 0
  Quadric<T> q;
  q.J = T(1);
  return q;
}

template <class T>
using QuadricKernels = test::ScalarTest<T>;
TYPED_TEST_SUITE(QuadricKernels, test::Scalars, test::ScalarNames);

// Every correct variant gives `expected` (hit with t, or miss when t is NaN).
template <class T>
void expect_all(const Ray<T>& r, const Quadric<T>& q, double expected) {
  for (const auto& v : quadric_variants) {
    const QuadricHit<T> h = v.template kernel<T>()(r, q);
    if (std::isnan(expected)) {
      EXPECT_FALSE(h.hit) << v.name << " t = " << h.t;
    } else {
      EXPECT_TRUE(h.hit) << v.name;
      EXPECT_EQ(h.t, T(expected)) << v.name;
    }
  }
}

constexpr double miss = std::numeric_limits<double>::quiet_NaN();

TYPED_TEST(QuadricKernels, SphereFromOutsideInsideAndBehind) {
  using T = TypeParam;
  expect_all(ray<T>(0, 0, -2, 0, 0, 1), unit_sphere<T>(), 1);
  expect_all(ray<T>(0, 0, -4, 0, 0, 2), unit_sphere<T>(), 1.5);
  expect_all(ray<T>(0, 0, 0, 0, 0, 1), unit_sphere<T>(), 1);      // inside: far side
  expect_all(ray<T>(0, 0, 2, 0, 0, 1), unit_sphere<T>(), miss);   // behind
  expect_all(ray<T>(0, 2, -2, 0, 0, 1), unit_sphere<T>(), miss);  // off to the side
}

TYPED_TEST(QuadricKernels, NegatedAndScaledCoefficientsAreTheSameSurface) {
  using T = TypeParam;
  for (double s : {-1.0, 4.0, -0.25}) {
    expect_all(ray<T>(0, 0, -2, 0, 0, 1), unit_sphere<T>(s), 1);
    expect_all(ray<T>(0, 0, 0, 0, 0, 1), unit_sphere<T>(s), 1);
  }
}

TYPED_TEST(QuadricKernels, TangentHitsAtTheDoubleRoot) {
  using T = TypeParam;
  expect_all(ray<T>(0, 1, -2, 0, 0, 1), unit_sphere<T>(), 2);
  expect_all(ray<T>(0, 1, 2, 0, 0, 1), unit_sphere<T>(), miss);  // tangent behind
}

TYPED_TEST(QuadricKernels, OriginOnTheSurfaceHitsTheOtherRootOnlyIfAhead) {
  using T = TypeParam;
  expect_all(ray<T>(0, 0, -1, 0, 0, 1), unit_sphere<T>(), 2);
  expect_all(ray<T>(0, 0, -1, 0, 0, -1), unit_sphere<T>(), miss);
}

TYPED_TEST(QuadricKernels, HyperboloidOfTwoSheets) {
  using T = TypeParam;
  Quadric<T> q;  // x^2 - y^2 - z^2 - 1
  q.A = T(1);
  q.B = q.C = q.K = T(-1);
  expect_all(ray<T>(-3, 0, 0, 1, 0, 0), q, 2);    // a t^2 + b t + c = t^2 - 6t + 8
  expect_all(ray<T>(0, 0, 0, 1, 0, 0), q, 1);     // between the sheets
  expect_all(ray<T>(0, 0, 0, 0, 1, 0), q, miss);  // a = -1, c = -1: no real root
}

TYPED_TEST(QuadricKernels, PlaneTakesTheLinearBranch) {
  using T = TypeParam;
  expect_all(ray<T>(0, 0, -2, 0, 0, 1), plane_z<T>(), 2);
  expect_all(ray<T>(0, 0, -2, 0, 0, -1), plane_z<T>(), miss);
  expect_all(ray<T>(0, 0, -2, 1, 0, 0), plane_z<T>(), miss);  // parallel: a == b == 0
  expect_all(ray<T>(0, 0, 0, 1, 0, 0), plane_z<T>(), miss);   // in the plane
}

TYPED_TEST(QuadricKernels, ConeGeneratorAndCylinderAxis) {
  using T = TypeParam;
  Quadric<T> cone;  // x^2 + y^2 - z^2: a == 0 along (3, 4, 5)
  cone.A = cone.B = T(1);
  cone.C = T(-1);
  // From (1, 0, 0): b = 2 (3 * 1) = 6, c = 1: t = -1/6 behind.
  expect_all(ray<T>(1, 0, 0, 3, 4, 5), cone, miss);
  // From (0, 0, 1): b = -10, c = -1: t = -1/10, behind; from (0, 0, -1) it is ahead:
  // b = 10, c = -1, t = 1/10 (not exact in binary: compare with the rounded quotient).
  for (const auto& v : quadric_variants) {
    const auto h = v.template kernel<T>()(ray<T>(0, 0, -1, 3, 4, 5), cone);
    EXPECT_TRUE(h.hit) << v.name;
    EXPECT_EQ(h.t, T(1) / T(10)) << v.name;
  }
  expect_all(ray<T>(3, 4, 5, 3, 4, 5), cone, miss);  // on the generator: in the surface
  Quadric<T> cylinder;                               // x^2 + y^2 - 1 along z: a == b == 0
  cylinder.A = cylinder.B = T(1);
  cylinder.K = T(-1);
  expect_all(ray<T>(0, 0, 0, 0, 0, 1), cylinder, miss);
  expect_all(ray<T>(1, 0, 0, 0, 0, 1), cylinder, miss);
}

TYPED_TEST(QuadricKernels, NearlyDegenerateDirectionNeedsTheStableRoots) {
  using T = TypeParam;
  Quadric<T> q;  // the paraboloid x^2 + y^2 = z
  q.A = q.B = T(1);
  q.J = T(-1);
  // From (0, 0, -1) along (2^-40, 0, 1): a = 2^-80, b = -1, c = 1; roots about 1 and
  // 2^80. In both scalars b^2 - 4ac rounds to 1, so the textbook near root is 0/2a.
  const auto r = ray<T>(0, 0, -1, std::ldexp(1.0, -40), 0, 1);
  const auto stable = quadric_stable(r, q);
  ASSERT_TRUE(stable.hit);
  EXPECT_NEAR(double(stable.t), 1.0, 4 * std::numeric_limits<T>::epsilon());
  const auto naive = quadric_naive(r, q);
  ASSERT_TRUE(naive.hit);
  EXPECT_GT(double(naive.t), 1e20);  // the far root: a known failure mode, not a claim
}

TYPED_TEST(QuadricKernels, NaNAndOverflowAreMisses) {
  using T = TypeParam;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  Ray<T> r = ray<T>(0, 0, -2, 0, 0, 1);
  r.origin.x = nan;
  expect_all(r, unit_sphere<T>(), miss);
  Quadric<T> q = unit_sphere<T>();
  q.C = nan;
  expect_all(ray<T>(0, 0, -2, 0, 0, 1), q, miss);
  // A tiny direction: t = 1 / u overflows.
  const T tiny = std::numeric_limits<T>::denorm_min();
  expect_all(ray<T>(0, 0, -2, 0, 0, double(tiny)), plane_z<T>(), miss);
  // Huge coefficients: b^2 overflows.
  const T big = std::numeric_limits<T>::max() / 4;
  expect_all(ray<T>(0, 0, -2, 0, 0, 1), unit_sphere<T>(double(big)), miss);
}

TYPED_TEST(QuadricKernels, WrongVariantsMisbehave) {
  using T = TypeParam;
  EXPECT_FALSE(wrong::quadric_naive_no_linear(ray<T>(0, 0, -2, 0, 0, 1), plane_z<T>()).hit);
  const auto far = wrong::quadric_stable_far_root(ray<T>(0, 0, -2, 0, 0, 1), unit_sphere<T>());
  ASSERT_TRUE(far.hit);
  EXPECT_EQ(far.t, T(3));
  EXPECT_FALSE(wrong::quadric_naive_b_sign(ray<T>(0, 0, -2, 0, 0, 1), unit_sphere<T>()).hit);
  const auto behind = wrong::quadric_naive_b_sign(ray<T>(0, 0, 2, 0, 0, 1), unit_sphere<T>());
  ASSERT_TRUE(behind.hit);
  EXPECT_EQ(behind.t, T(1));
}

TEST(QuadricVariants, WrongVariantsNameAClaimOfTheVariantTheyImitate) {
  for (const auto& w : quadric_wrong_variants) {
    bool found = false;
    for (const auto& v : quadric_variants) {
      if (v.name != w.imitates) continue;
      for (const auto& c : v.claims) found = found || c.name == w.breaks;
    }
    EXPECT_TRUE(found) << w.name;
  }
}

}  // namespace
}  // namespace rayrobust::kernels
