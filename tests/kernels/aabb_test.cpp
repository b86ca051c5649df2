// Tests for rayrobust/kernels/aabb.hpp and its defects.
//
// Hand-made cases use small dyadic coordinates, so every operation of the kernel is
// exact and the answers are checked bit for bit: the box [-1, 1]^3, for float and
// double. Each deliberately wrong variant is shown misbehaving on a pinned case. The
// Bounds of the kernel (t_min, conservative slabs) are shown on pinned cases and tried
// as properties on the campaign's own generated cases, every class.
#include "rayrobust/kernels/aabb.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include "rayrobust/kernels/aabb_variants.hpp"
#include "rayrobust/verify/families/aabb.hpp"
#include "support/bounds_properties.hpp"
#include "support/kernel_support.hpp"

namespace rayrobust::kernels {

namespace {

using geom::Aabb;
using namespace test::kernel_test_names;  // Ray, Vec3, vec, hits_at, misses

template <class T>
constexpr Aabb<T> unit_box{vec<T>(-1, -1, -1), vec<T>(1, 1, 1)};

template <class T>
AabbHit<T> slab(const Vec3<T>& p, const Vec3<T>& u) {
  return aabb_slab<T>({p, u}, unit_box<T>);
}

template <class T>
using AabbKernelTest = test::ScalarTest<T>;
TYPED_TEST_SUITE(AabbKernelTest, test::Scalars, test::ScalarNames);

TYPED_TEST(AabbKernelTest, EntersThroughAFace) {
  using T = TypeParam;
  EXPECT_TRUE(hits_at(slab<T>(vec<T>(-3, 0.25, 0.5), vec<T>(1, 0, 0)), T(2)));
  EXPECT_TRUE(hits_at(slab<T>(vec<T>(-3, 0.25, 0.5), vec<T>(4, 0, 0)), T(0.5)));
  EXPECT_TRUE(hits_at(slab<T>(vec<T>(0.5, 3, 0), vec<T>(0, -2, 0)), T(1)));
  // Oblique: x = -3 + t and z = 2 - t / 2 reach -1 and 1 together at t = 2: through
  // the edge (-1, y, 1) into the interior.
  EXPECT_TRUE(hits_at(slab<T>(vec<T>(-3, 0, 2), vec<T>(1, 0, -0.5)), T(2)));
}

TYPED_TEST(AabbKernelTest, RayInASlabPlaneHitsTheClosedBox) {
  using T = TypeParam;
  // u_y == 0 and p_y == 1: t0 = 0 * inf = NaN for the y slab, skipped; the face y = 1
  // is met from t = 2.
  EXPECT_TRUE(hits_at(slab<T>(vec<T>(-3, 1, 0), vec<T>(1, 0, 0)), T(2)));
  EXPECT_TRUE(hits_at(slab<T>(vec<T>(-3, -1, 0), vec<T>(1, 0, 0)), T(2)));
  // u_y == -0: t1 = (hi - p) / -0 = -inf must become the near parameter;
  // deciding the swap by t0 > t1 would keep the NaN and miss.
  EXPECT_TRUE(hits_at(slab<T>(vec<T>(-3, 1, 0), Vec3<T>{T(1), -T(0), T(0)}), T(2)));
  EXPECT_TRUE(hits_at(slab<T>(vec<T>(-3, -1, 0), Vec3<T>{T(1), -T(0), T(0)}), T(2)));
  // In two slab planes: along an edge line.
  EXPECT_TRUE(hits_at(slab<T>(vec<T>(-3, 1, -1), Vec3<T>{T(1), -T(0), T(0)}), T(2)));
}

TYPED_TEST(AabbKernelTest, TouchesAnEdgeAndAVertex) {
  using T = TypeParam;
  // The line meets the closed box only at (-1, 0, 1), t = 1 (t_near == t_far exactly).
  EXPECT_TRUE(hits_at(slab<T>(vec<T>(-2, 0, 0), vec<T>(1, 0, 1)), T(1)));
  // ... only at the vertex (-1, 1, 1).
  EXPECT_TRUE(hits_at(slab<T>(vec<T>(-2, 2, 0), vec<T>(1, -1, 1)), T(1)));
}

TYPED_TEST(AabbKernelTest, OriginInsideLeaves) {
  using T = TypeParam;
  EXPECT_TRUE(hits_at(slab<T>(vec<T>(0, 0, 0), vec<T>(0, 0, 1)), T(1)));
  EXPECT_TRUE(hits_at(slab<T>(vec<T>(0, 0, 0.5), vec<T>(0, 0, -0.5)), T(3)));
  EXPECT_TRUE(hits_at(slab<T>(vec<T>(0.5, 0, 0), vec<T>(1, 1, 0)), T(0.5)));
  // From a point on a face, pointing in: the far face; pointing out: a miss.
  EXPECT_TRUE(hits_at(slab<T>(vec<T>(1, 0, 0), vec<T>(-1, 0, 0)), T(2)));
  EXPECT_TRUE(misses(slab<T>(vec<T>(1, 0, 0), vec<T>(1, 0, 0))));
}

TYPED_TEST(AabbKernelTest, MissesBesideBehindAndParallelOutside) {
  using T = TypeParam;
  EXPECT_TRUE(misses(slab<T>(vec<T>(-3, 0, 0), vec<T>(1, 2, 0))));   // beside
  EXPECT_TRUE(misses(slab<T>(vec<T>(3, 0, 0), vec<T>(1, 0, 0))));    // behind
  EXPECT_TRUE(misses(slab<T>(vec<T>(-3, 2, 0), vec<T>(1, 0, 0))));   // parallel outside
  EXPECT_TRUE(misses(slab<T>(vec<T>(-3, 0, -2), vec<T>(0, 0, 1))));  // parallel outside
}

// Found by aabb_fuzz (fuzz/corpus/aabb/subnormal_direction_leaving_a_slab_plane_float): the
// origin on the box's lower y plane, the direction's y the smallest negative subnormal. The
// ray leaves the slab at t = 0, so it misses (the oracle: margin -1). A precomputed
// 1 / u_y overflows to -inf and (lo_y - p_y) * -inf is NaN, which the slab test skips: a
// false hit at margin 1. The quotient (lo_y - p_y) / u_y is -0.
TYPED_TEST(AabbKernelTest, SubnormalDirectionLeavingASlabPlaneMisses) {
  using T = TypeParam;
  const T tiny = -std::numeric_limits<T>::denorm_min();
  EXPECT_TRUE(misses(slab<T>(vec<T>(0, -1, 0), Vec3<T>{T(1), tiny, T(0)})));
  // The fuzzer's case itself, in float.
  const Aabb<float> box{{-0x1.190ce8p+2f, -0x1.272ef4p+1f, 0x1.401d24p+1f},
                        {0x1.e642ep+0f, 0x1.517c06p+2f, 0x1.0e06ecp+3f}};
  const Ray<float> ray{{0x1.1c2e98p-1f, -0x1.272ef4p+1f, -0x1.33dd7ap+1f},
                       {-0x1.369bp+0f, -0x1p-149f, 0x1.a70df8p+1f}};
  EXPECT_TRUE(misses(aabb_slab<float>(ray, box)));
}

TYPED_TEST(AabbKernelTest, DegenerateAndNaNInputIsMissedOrFinite) {
  using T = TypeParam;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  EXPECT_TRUE(misses(slab<T>(vec<T>(-3, 0, 0), vec<T>(0, 0, 0))));
  EXPECT_TRUE(misses(slab<T>(vec<T>(0, 0, 0), vec<T>(0, 0, 0))));  // inside, u == 0
  EXPECT_TRUE(misses(slab<T>(Vec3<T>{nan, T(0), T(0)}, vec<T>(1, 0, 0))));
  const auto h = slab<T>(vec<T>(-3, 0, 0), Vec3<T>{T(1), nan, T(0)});
  EXPECT_TRUE(!h.hit || std::isfinite(h.t));
  // t beyond the largest T: a miss.
  const T tiny = std::numeric_limits<T>::denorm_min();
  EXPECT_TRUE(misses(slab<T>(vec<T>(-3, 0, 0), Vec3<T>{tiny, T(0), T(0)})));
}

TYPED_TEST(AabbKernelTest, WrongVariantsMisbehaveOnPinnedCases) {
  using T = TypeParam;
  // Behind: without the t_far test, the far face behind the origin is hit.
  EXPECT_TRUE(hits_at(
      aabb_slab<T, AabbDefect::no_far_test>({vec<T>(3, 0, 0), vec<T>(1, 0, 0)}, unit_box<T>),
      T(-2)));
  // From inside: the entry behind the origin.
  EXPECT_TRUE(hits_at(
      aabb_slab<T, AabbDefect::near_only>({vec<T>(0, 0, 0), vec<T>(1, 0, 0)}, unit_box<T>), T(-1)));
  // And each is right where its defect does not matter.
  const Ray<T> ahead{vec<T>(-3, 0, 0), vec<T>(1, 0, 0)};
  EXPECT_TRUE(hits_at(aabb_slab<T, AabbDefect::no_far_test>(ahead, unit_box<T>), T(2)));
  EXPECT_TRUE(hits_at(aabb_slab<T, AabbDefect::near_only>(ahead, unit_box<T>), T(2)));
}

TYPED_TEST(AabbKernelTest, TMinStartsTheRayLater) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(-3, 0, 0), vec<T>(1, 0, 0)};
  Bounds<T> b;
  b.t_min = T(2);  // the ray starts on the face: inside, it leaves at t = 4
  EXPECT_TRUE(hits_at(aabb_slab<T>(ray, unit_box<T>, b), T(4)));
  b.t_min = T(4);
  EXPECT_TRUE(misses(aabb_slab<T>(ray, unit_box<T>, b)));
}

TYPED_TEST(AabbKernelTest, ConservativeAcceptsAFarParameterWithinIzesFactor) {
  using T = TypeParam;
  // t_near = 2 from x, t_far one ULP below 2 from the y face: an exact miss, which the
  // plain test keeps and Ize's factor 1 + 2 gamma(3) turns into a hit (its cost).
  const T below = std::nextafter(T(2), T(0));
  const Aabb<T> box{vec<T>(-1, -1, -1), Vec3<T>{T(1), below, T(1)}};
  const Ray<T> ray{vec<T>(-3, 0, 0), vec<T>(1, 1, 0)};  // x: [2, 4], y: [-1, below]
  EXPECT_TRUE(misses(aabb_slab<T>(ray, box)));
  Bounds<T> b;
  b.conservative = true;
  EXPECT_TRUE(hits_at(aabb_slab<T>(ray, box, b), T(2)));
}

// ---------------------------------------------------------------------------
// The published forms (issue 14), each on the cases that tell them apart.

// Every form agrees with the exact answer on the box's ordinary rays (exact arithmetic).
TYPED_TEST(AabbKernelTest, PublishedFormsAgreeOnOrdinaryRays) {
  using T = TypeParam;
  for (const auto& v : aabb_variants) {
    const auto k = v.template kernel<T>();
    SCOPED_TRACE(std::string(v.name));
    EXPECT_TRUE(hits_at(k({vec<T>(-3, 0.25, 0.5), vec<T>(1, 0, 0)}, unit_box<T>), T(2)));
    // From inside, the exit; pbrt reports it as compared, scaled by 1 + 2 gamma(3).
    const bool pbrt = v.name.starts_with("aabb.pbrt");
    const T exit = pbrt ? T(1) + T(2) * fp::gamma<T>(3) : T(1);
    EXPECT_TRUE(hits_at(k({vec<T>(0, 0, 0), vec<T>(0, 0, 1)}, unit_box<T>), exit));
    EXPECT_TRUE(misses(k({vec<T>(-3, 0, 0), vec<T>(1, 2, 0)}, unit_box<T>)));  // beside
    EXPECT_TRUE(misses(k({vec<T>(3, 0, 0), vec<T>(1, 0, 0)}, unit_box<T>)));   // behind
  }
}

// A ray in the face plane y = 1 with u_y = -0 meets the closed box from t = 2.
TYPED_TEST(AabbKernelTest, FacePlaneWithNegativeZero) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(-3, 1, 0), Vec3<T>{T(1), -T(0), T(0)}};
  // A swap by t0 > t1 keeps t0 = 0 / -0 (or 0 * -inf) = NaN and takes -inf as t_far:
  // lost, by the textbook form and by pbrt-v4's hitt0/hitt1 IntersectP alike.
  EXPECT_TRUE(misses(aabb_textbook<T>(ray, unit_box<T>)));
  EXPECT_TRUE(misses(aabb_pbrt<T>(ray, unit_box<T>)));
  // Deciding by the sign (aabb.slab, aabb.robust), or reading the bounds by the sign of
  // 1 / u (Williams, pbrt's invDir form), keeps it.
  EXPECT_TRUE(hits_at(aabb_slab<T>(ray, unit_box<T>), T(2)));
  EXPECT_TRUE(hits_at(aabb_robust<T>(ray, unit_box<T>), T(2)));
  EXPECT_TRUE(hits_at(aabb_williams<T>(ray, unit_box<T>), T(2)));
  EXPECT_TRUE(hits_at(aabb_pbrt_invdir<T>(ray, unit_box<T>), T(2)));
  // With +0 the textbook form keeps it too: the NaN is skipped, +inf is t_far.
  EXPECT_TRUE(hits_at(aabb_textbook<T>({vec<T>(-3, 1, 0), vec<T>(1, 0, 0)}, unit_box<T>), T(2)));
}

// In the plane x = 1 with u_x = +0, the x slab's far parameter is 0 * inf = NaN. Williams'
// form and pbrt's invDir form read x first, into t_max, and no later comparison replaces
// a NaN: t_max > 0 is false, lost. The division form keeps it.
TYPED_TEST(AabbKernelTest, FacePlaneOfTheFirstAxis) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(1, -3, 0), vec<T>(0, 1, 0)};  // meets the face x = 1 from t = 2
  EXPECT_TRUE(misses(aabb_williams<T>(ray, unit_box<T>)));
  EXPECT_TRUE(misses(aabb_pbrt_invdir<T>(ray, unit_box<T>)));
  EXPECT_TRUE(hits_at(aabb_slab<T>(ray, unit_box<T>), T(2)));
  EXPECT_TRUE(hits_at(aabb_robust<T>(ray, unit_box<T>), T(2)));
}

// The branchless form's NaN behaviour: in the plane y = -1 with u_y = +0, the y slab's
// parameters are 0 * inf = NaN (the lower plane) and +inf. fmin/fmax drop the NaN, so both
// become +inf and t_near = +inf: lost. std::min(NaN, inf) returns its first argument, the
// NaN, which std::max(t_near, NaN) then drops (its second argument): kept.
TYPED_TEST(AabbKernelTest, MinMaxNaNBehaviours) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(-3, -1, 0), vec<T>(1, 0, 0)};
  EXPECT_TRUE(misses(aabb_minmax_fmin<T>(ray, unit_box<T>)));
  EXPECT_TRUE(hits_at(aabb_minmax_std<T>(ray, unit_box<T>), T(2)));
}

// Ize's factor at work: a ray through an edge of a box whose slab parameters round apart
// (the campaign's counterexample, grazing index 176, double): the robust form hits, the
// same without 1 + 2 gamma(3) (aabb.slab, and the wrong variant) misses; the exact answer
// is a hit.
TEST(AabbPublished, FarCorrectionKeepsAnEdgeRay) {
  const Aabb<double> box{{-0x1.fe39796891439p-1, -0x1.8c8f69f00736ap-3, -0x1.853a90de547aep-2},
                         {-0x1.4b88501c445f9p-1, 0x1.7d061b3f57184p-4, 0x1.65c1f04f09fb6p-4}};
  const Ray<double> ray{{-0x1.0a9ce48a2ec0bp+0, 0x1.cf238775dc27cp-2, 0x1.7308a76bf28d5p+0},
                        {0x1.c4f3f85bdc344p-1, -0x1.5d1c328bd8738p+0, -0x1.878481acb3f3cp+1}};
  EXPECT_TRUE(aabb_robust<double>(ray, box).hit);
  EXPECT_FALSE(aabb_robust_uncorrected<double>(ray, box).hit);
  EXPECT_FALSE(aabb_slab<double>(ray, box).hit);
}

// ---------------------------------------------------------------------------
// Bounds as properties on generated cases: the campaign's generators (every class),
// so the cases graze edges, run in slab planes and start on the surface.

RAYROBUST_BOUNDS_PROPERTIES(AabbBounds, aabb_variants, verify::aabb_classes,
                            verify::AabbSpec::generate)

}  // namespace
}  // namespace rayrobust::kernels
