// Tests for rayrobust/kernels/triangle.hpp, triangle_wrong.hpp and registry.hpp.
//
// Hand-made cases use dyadic coordinates (small integers times powers of two), so the
// exact answers are known and, where every operation of a kernel is exact, checked
// bit for bit. Every correct variant in the registry is run on every case, for float and
// double. The watertightness claim is tried on exact shared-edge and shared-vertex cases
// and on generated ones; each deliberately wrong variant is shown breaking its claim.
#include "rayrobust/kernels/triangle.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "rayrobust/kernels/registry.hpp"
#include "rayrobust/kernels/triangle_wrong.hpp"
#include "support/kernel_support.hpp"

namespace rayrobust::kernels {
namespace {

using geom::Ray;
using geom::Triangle;
using geom::Vec3;
using test::describe;
using test::hex;
using test::misses;
using test::vec;

template <class T>
bool finite(const TriangleHit<T>& hit) {
  return std::isfinite(hit.t) && std::isfinite(hit.b0) && std::isfinite(hit.b1) &&
         std::isfinite(hit.b2);
}

template <class T>
Vec3<T> point_at(const Triangle<T>& tri, std::array<double, 3> b) {
  return vec<T>(b[0] * double(tri.v0.x) + b[1] * double(tri.v1.x) + b[2] * double(tri.v2.x),
                b[0] * double(tri.v0.y) + b[1] * double(tri.v1.y) + b[2] * double(tri.v2.y),
                b[0] * double(tri.v0.z) + b[1] * double(tri.v1.z) + b[2] * double(tri.v2.z));
}

// A hit at t with barycentrics b, each within max_ulps (0: t bit for bit, and each b_i
// the same value: on an edge woop_watertight gives -0 for the zero barycentric).
template <class T>
::testing::AssertionResult hits_at(const TriangleHit<T>& hit, T t, std::array<T, 3> b,
                                   std::uint64_t max_ulps) {
  if (!hit.hit) return ::testing::AssertionFailure() << "miss";
  const bool ok =
      test::within_ulps(hit.t, t, max_ulps) && fp::ulp_distance(hit.b0, b[0]) <= max_ulps &&
      fp::ulp_distance(hit.b1, b[1]) <= max_ulps && fp::ulp_distance(hit.b2, b[2]) <= max_ulps;
  if (ok) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << describe(hit) << ", expected t = " << hex(t) << ", b = (" << hex(b[0]) << ", "
         << hex(b[1]) << ", " << hex(b[2]) << ") within " << max_ulps << " ULPs";
}

template <class T>
using TriangleKernelTest = test::ScalarTest<T>;
TYPED_TEST_SUITE(TriangleKernelTest, test::Scalars, test::ScalarNames);

// Runs body(name, kernel) for every correct registered variant, with the name in the trace.
template <class T, class Body>
void for_each_correct_kernel(Body body) {
  for (const TriangleVariant& variant : triangle_variants) {
    SCOPED_TRACE(std::string(variant.name));
    body(variant.name, variant.kernel<T>());
  }
}

// The cases. Axis-aligned: v0 v1 v2 in the plane z = 0; every kernel computes it exactly.
template <class T>
constexpr Triangle<T> axis_triangle{vec<T>(0, 0, 0), vec<T>(4, 0, 0), vec<T>(0, 4, 0)};

// Tilted: the plane x + y/2 + z/4 = 1, no coordinate axis in it. The point with barycentrics
// (1/4, 1/4, 1/2) is (1/4, 1/2, 2); a ray with t = 2 reaches it from (0, 0, 3).
template <class T>
constexpr Triangle<T> tilted_triangle{vec<T>(1, 0, 0), vec<T>(0, 2, 0), vec<T>(0, 0, 4)};
template <class T>
constexpr Vec3<T> tilted_direction = vec<T>(0.125, 0.25, -0.5);

// Where rounding is unavoidable (buss divides by the Gram determinant 84, the others by
// 2D or 3D determinants, and t = 2/3 below is not dyadic) the answers are still within two
// ULPs of the exact ones.
constexpr std::uint64_t two_ulps = 2;

TYPED_TEST(TriangleKernelTest, AxisAlignedInteriorHitIsExact) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(1, 2, 3), vec<T>(0, 0, -1)};
  for_each_correct_kernel<T>([&](std::string_view, TriangleKernel<T> kernel) {
    EXPECT_TRUE(hits_at(kernel(ray, axis_triangle<T>), T(3), {T(0.25), T(0.25), T(0.5)}, 0));
  });
}

TYPED_TEST(TriangleKernelTest, TiltedInteriorHitIsWithinTwoUlps) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(0, 0, 3), tilted_direction<T>};
  for_each_correct_kernel<T>([&](std::string_view, TriangleKernel<T> kernel) {
    EXPECT_TRUE(
        hits_at(kernel(ray, tilted_triangle<T>), T(2), {T(0.25), T(0.25), T(0.5)}, two_ulps))
        << describe(ray, tilted_triangle<T>);
  });
}

TYPED_TEST(TriangleKernelTest, HitPointIsTheBarycentricCombination) {
  using T = TypeParam;
  const Triangle<T>& tri = tilted_triangle<T>;
  for (const auto& b : {std::array<double, 3>{0.5, 0.25, 0.25},
                        {0.125, 0.75, 0.125},
                        {0.0625, 0.0625, 0.875},
                        {1.0 / 3, 1.0 / 3, 1.0 / 3}}) {
    const Vec3<T> q = point_at(tri, b);
    const Ray<T> ray{q - T(2) * tilted_direction<T>, tilted_direction<T>};
    for_each_correct_kernel<T>([&](std::string_view, TriangleKernel<T> kernel) {
      const TriangleHit<T> hit = kernel(ray, tri);
      ASSERT_TRUE(hit.hit) << describe(ray, tri);
      // 1/3 is not dyadic, so allow for the rounding of q itself.
      constexpr T tolerance = 16 * std::numeric_limits<T>::epsilon();
      EXPECT_NEAR(hit.b0, b[0], tolerance);
      EXPECT_NEAR(hit.b1, b[1], tolerance);
      EXPECT_NEAR(hit.b2, b[2], tolerance);
      EXPECT_NEAR(hit.t, T(2), 8 * tolerance);
    });
  }
}

// A point beyond each edge (b_i = -1/4), and beyond each vertex (b_i = 5/4).
TYPED_TEST(TriangleKernelTest, MissesOutsideEveryEdgeAndVertex) {
  using T = TypeParam;
  const Triangle<T>& tri = tilted_triangle<T>;
  for (int i = 0; i < 3; ++i) {
    for (const double bi : {-0.25, 1.25}) {
      std::array<double, 3> b{};
      for (int j = 0; j < 3; ++j) b[j] = j == i ? bi : (1 - bi) / 2;
      const Vec3<T> q = point_at(tri, b);
      const Ray<T> ray{q - T(2) * tilted_direction<T>, tilted_direction<T>};
      for_each_correct_kernel<T>([&](std::string_view, TriangleKernel<T> kernel) {
        EXPECT_TRUE(misses(kernel(ray, tri)))
            << "b" << i << " = " << bi << ": " << describe(ray, tri);
      });
    }
  }
}

TYPED_TEST(TriangleKernelTest, MissesWhenPointingAway) {
  using T = TypeParam;
  // The interior point (1/4, 1/2, 2) lies at t = -2 behind the origin.
  const Ray<T> ray{vec<T>(0.25, 0.5, 2) + T(2) * tilted_direction<T>, tilted_direction<T>};
  const Ray<T> axis_ray{vec<T>(1, 2, 3), vec<T>(0, 0, 1)};
  for_each_correct_kernel<T>([&](std::string_view, TriangleKernel<T> kernel) {
    EXPECT_TRUE(misses(kernel(ray, tilted_triangle<T>)));
    EXPECT_TRUE(misses(kernel(axis_ray, axis_triangle<T>)));
  });
}

// Directions exactly parallel to the plane (an edge vector, so u.n == 0 exactly).
TYPED_TEST(TriangleKernelTest, ParallelRayMissesAndStaysFinite) {
  using T = TypeParam;
  const Triangle<T>& tri = tilted_triangle<T>;
  const Vec3<T> along_edge = tri.v1 - tri.v0;  // (-1, 2, 0)
  const Ray<T> above{vec<T>(1, 1, 1), along_edge};
  const Ray<T> below{vec<T>(0, 0, 0), along_edge};
  const Ray<T> axis_above{vec<T>(-1, 1, 1), vec<T>(1, 0, 0)};
  // In the plane and across the triangle: exactly, the ray meets it (a segment), but no
  // kernel here handles coplanar rays; whatever it answers must be finite.
  const Ray<T> in_plane{vec<T>(-1, 1, 0), vec<T>(1, 0, 0)};
  for_each_correct_kernel<T>([&](std::string_view, TriangleKernel<T> kernel) {
    EXPECT_TRUE(misses(kernel(above, tri)));
    EXPECT_TRUE(misses(kernel(below, tri)));
    EXPECT_TRUE(misses(kernel(axis_above, axis_triangle<T>)));
    const TriangleHit<T> coplanar = kernel(in_plane, axis_triangle<T>);
    EXPECT_TRUE(!coplanar.hit || finite(coplanar)) << describe(coplanar);
  });
}

TYPED_TEST(TriangleKernelTest, DegenerateTrianglesAreMissedWithoutNonFiniteOutput) {
  using T = TypeParam;
  const std::array<Triangle<T>, 4> degenerate{{
      {vec<T>(0, 0, 0), vec<T>(1, 1, 1), vec<T>(2, 2, 2)},  // collinear
      {vec<T>(0, 0, 0), vec<T>(4, 0, 0), vec<T>(1, 0, 0)},  // collinear, in the plane z = 0
      {vec<T>(1, 1, 1), vec<T>(1, 1, 1), vec<T>(0, 4, 0)},  // two vertices coincide
      {vec<T>(1, 1, 1), vec<T>(1, 1, 1), vec<T>(1, 1, 1)},  // a point
  }};
  // Each ray passes exactly through a point of the degenerate triangle.
  const std::array<Ray<T>, 4> rays{{
      {vec<T>(1, 1, 0), vec<T>(0, 0, 1)},
      {vec<T>(2, 0, 1), vec<T>(0, 0, -1)},
      {vec<T>(1, 1, 2), vec<T>(0, 0, -1)},
      {vec<T>(0, 0, 0), vec<T>(1, 1, 1)},
  }};
  for (std::size_t i = 0; i < degenerate.size(); ++i) {
    for_each_correct_kernel<T>([&](std::string_view, TriangleKernel<T> kernel) {
      EXPECT_TRUE(misses(kernel(rays[i], degenerate[i]))) << describe(rays[i], degenerate[i]);
    });
  }
}

// t is measured in units of the direction: scaling u by 2^k scales t by 2^-k exactly (each
// kernel's arithmetic scales exactly), and by 3 within two ULPs; barycentrics stay put.
TYPED_TEST(TriangleKernelTest, TScalesInverselyWithTheDirection) {
  using T = TypeParam;
  const Ray<T> unit_ray{vec<T>(0, 0, 3), tilted_direction<T>};
  for_each_correct_kernel<T>([&](std::string_view, TriangleKernel<T> kernel) {
    const TriangleHit<T> reference = kernel(unit_ray, tilted_triangle<T>);
    ASSERT_TRUE(reference.hit);
    for (int k = -6; k <= 6; ++k) {
      const T scale = std::ldexp(T(1), k);
      const Ray<T> scaled{unit_ray.origin, scale * unit_ray.direction};
      EXPECT_TRUE(hits_at(kernel(scaled, tilted_triangle<T>), std::ldexp(reference.t, -k),
                          {reference.b0, reference.b1, reference.b2}, 0))
          << "scale 2^" << k;
    }
    const Ray<T> times_three{unit_ray.origin, T(3) * unit_ray.direction};
    EXPECT_TRUE(hits_at(kernel(times_three, tilted_triangle<T>), T(2) / T(3),
                        {T(0.25), T(0.25), T(0.5)}, two_ulps));
  });
}

// Triangles are two-sided: from behind, and with the winding reversed, the same hit.
TYPED_TEST(TriangleKernelTest, HitsFromBothSides) {
  using T = TypeParam;
  const Triangle<T>& tri = tilted_triangle<T>;
  const Triangle<T> reversed{tri.v0, tri.v2, tri.v1};
  const Vec3<T> q = vec<T>(0.25, 0.5, 2);
  const Ray<T> front{q - T(2) * tilted_direction<T>, tilted_direction<T>};
  const Ray<T> back{q + T(2) * tilted_direction<T>, -tilted_direction<T>};
  const std::array<T, 3> b{T(0.25), T(0.25), T(0.5)};
  for_each_correct_kernel<T>([&](std::string_view, TriangleKernel<T> kernel) {
    EXPECT_TRUE(hits_at(kernel(front, tri), T(2), b, two_ulps));
    EXPECT_TRUE(hits_at(kernel(back, tri), T(2), b, two_ulps));
    EXPECT_TRUE(hits_at(kernel(front, reversed), T(2), {b[0], b[2], b[1]}, two_ulps));
    EXPECT_TRUE(hits_at(kernel(back, reversed), T(2), {b[0], b[2], b[1]}, two_ulps));
    const Ray<T> axis_back{vec<T>(1, 2, -3), vec<T>(0, 0, 1)};
    EXPECT_TRUE(hits_at(kernel(axis_back, axis_triangle<T>), T(3), {T(0.25), T(0.25), T(0.5)}, 0));
  });
}

// Triangles are closed sets: a ray exactly through an edge or a vertex hits. On the
// axis-aligned triangle every kernel computes the barycentrics exactly, zeros included.
TYPED_TEST(TriangleKernelTest, HitsExactlyOnEdgesAndVertices) {
  using T = TypeParam;
  const std::array<std::array<T, 3>, 6> boundary{{
      {T(1), T(0), T(0)},
      {T(0), T(1), T(0)},
      {T(0), T(0), T(1)},  // vertices
      {T(0), T(0.5), T(0.5)},
      {T(0.5), T(0), T(0.5)},
      {T(0.5), T(0.5), T(0)},  // edge midpoints
  }};
  for (const auto& b : boundary) {
    const Ray<T> ray{vec<T>(4 * double(b[1]), 4 * double(b[2]), 3), vec<T>(0, 0, -1)};
    for_each_correct_kernel<T>([&](std::string_view, TriangleKernel<T> kernel) {
      EXPECT_TRUE(hits_at(kernel(ray, axis_triangle<T>), T(3), b, 0));
    });
  }
}

// ---------------------------------------------------------------------------
// The ray's contract (t_positive) where only the sum of the edge functions overflows:
// with a = 2^(h - 1), h half of T's overflow exponent, woop's edge functions for the
// triangle (-a, -a), (a, -a), (0, 2a), in the plane z = a / 2, are a^2 2^1 = 2^(max - 1),
// each finite, but det = 3 2^(max - 1) overflows, 1 / det = 0 and t_scaled * 0 = 0: before
// the t test ran without a t_min, woop_watertight reported a hit at t = 0 with
// barycentrics (0, 0, 0) here (found by extreme_scale's near-overflow stratum). The exact
// t is 2^-22. Every correct kernel must miss or hit at t > 0 (none hits here: each
// overflows a determinant; a miss is the honest answer, extreme_scale claims no decision).
TYPED_TEST(TriangleKernelTest, NoHitAtTZeroWhereTheDeterminantOverflows) {
  using T = TypeParam;
  constexpr int h = std::numeric_limits<T>::max_exponent / 2;
  const T a = std::ldexp(T(1), h - 1), z = a / 2;
  const Triangle<T> tri{{-a, -a, z}, {a, -a, z}, {T(0), 2 * a, z}};
  const Ray<T> ray{vec<T>(0, 0, 0), {T(0), T(0), std::ldexp(z, 22)}};
  for_each_correct_kernel<T>([&](std::string_view name, TriangleKernel<T> kernel) {
    const TriangleHit<T> hit = kernel(ray, tri);
    EXPECT_TRUE(!hit.hit || hit.t > T(0)) << name << ": " << describe(hit);
  });
}

// Watertightness (woop_watertight's claim), exact cases.

// A = (a, b, c) and B = (b, a, d): the shared edge is v0 v1 in both, the edge whose edge
// function is e2. The ray runs down the z axis through the point (1/4, 1/4) of the edge
// y = x, so every transformed coordinate is an exact difference and e2 is exactly 0.
template <class T>
struct SharedEdge {
  Vec3<T> a = vec<T>(-1, -1, 0), b = vec<T>(1, 1, 0);
  Vec3<T> c = vec<T>(1, -1, 0.5), d = vec<T>(-1, 1, -0.5);
  Triangle<T> first{a, b, c}, second{b, a, d};
  Ray<T> ray{vec<T>(0.25, 0.25, 5), vec<T>(0, 0, -1)};
};

TYPED_TEST(TriangleKernelTest, WoopHitsARayExactlyThroughASharedEdge) {
  using T = TypeParam;
  const SharedEdge<T> mesh;
  const TriangleHit<T> first = woop_watertight(mesh.ray, mesh.first);
  const TriangleHit<T> second = woop_watertight(mesh.ray, mesh.second);
  EXPECT_TRUE(first.hit || second.hit) << "leak: " << describe(mesh.ray, mesh.first);
  // On the edge itself both accept, with the same t and b2 = 0.
  EXPECT_TRUE(hits_at(first, T(5), {T(0.375), T(0.625), T(0)}, 0));
  EXPECT_TRUE(hits_at(second, T(5), {T(0.625), T(0.375), T(0)}, 0));
}

// With m = 2^p - 1, a = m 2^-p and c = (m - 1) 2^-p, the edge v0 = (a, c), v1 = (-1, -a)
// has the edge function c - a^2 = -2^-2p exactly, but fl(a^2) == c, so the fast path
// computes 0. The ray down the z axis passes about 2^-2p from the edge, outside A and inside
// B: woop must recover the sign exactly and hit B only (the fast path alone hits both).
TYPED_TEST(TriangleKernelTest, WoopRecoversAnEdgeSignLostToRounding) {
  using T = TypeParam;
  constexpr int p = std::numeric_limits<T>::digits;
  const T m = std::ldexp(T(1), p) - T(1);
  const T a = std::ldexp(m, -p), c = std::ldexp(m - T(1), -p);
  const Vec3<T> v0{a, c, T(0)}, v1{T(-1), -a, T(0)};
  ASSERT_EQ(v0.x * v1.y - v0.y * v1.x, T(0)) << "the fast edge function should cancel";
  const Triangle<T> first{v0, v1, vec<T>(1, -1, 0)}, second{v1, v0, vec<T>(-1, 1, 0)};
  const Ray<T> ray{vec<T>(0, 0, 1), vec<T>(0, 0, -1)};
  EXPECT_TRUE(misses(woop_watertight(ray, first)));
  const TriangleHit<T> hit = woop_watertight(ray, second);
  ASSERT_TRUE(hit.hit);
  EXPECT_GT(hit.b2, T(0));
  EXPECT_EQ(hit.t, T(1));
}

// A closed fan of six triangles around the vertex c; rays exactly through c, along an
// axis and (for woop, with rounded shear) obliquely.
template <class T>
std::array<Triangle<T>, 6> fan_around(const Vec3<T>& c) {
  const std::array<Vec3<T>, 6> ring{vec<T>(2, 0, 0.5), vec<T>(1, 2, 0),   vec<T>(-1, 2, -0.5),
                                    vec<T>(-2, 0, 0),  vec<T>(-1, -2, 1), vec<T>(1, -2, 0.25)};
  std::array<Triangle<T>, 6> fan{};
  for (std::size_t i = 0; i < ring.size(); ++i) {
    fan[i] = {c, c + ring[i], c + ring[(i + 1) % ring.size()]};
  }
  return fan;
}

TYPED_TEST(TriangleKernelTest, WoopHitsARayExactlyThroughASharedVertex) {
  using T = TypeParam;
  const Vec3<T> c = vec<T>(0.5, -0.25, 1);
  const auto fan = fan_around(c);
  for (const Vec3<T>& direction : {vec<T>(0, 0, -1), vec<T>(0.125, -0.25, -1),
                                   vec<T>(-0.75, 0.375, -1), vec<T>(0.5, 0.5, 1)}) {
    const Ray<T> ray{c - T(4) * direction, direction};  // exact: the ray passes through c
    int hits = 0;
    for (const Triangle<T>& tri : fan) {
      const TriangleHit<T> hit = woop_watertight(ray, tri);
      hits += hit.hit;
      EXPECT_TRUE(!hit.hit || finite(hit)) << describe(hit);
    }
    EXPECT_GE(hits, 1) << "leak through the shared vertex: " << describe(ray, fan[0]);
  }
}

// ---------------------------------------------------------------------------
// Watertightness, generated cases (as pbrt-v4's Triangle.Watertight): a ray aimed, after
// rounding, at a shared edge or vertex of a planar patch passes within rounding distance of
// it, so exactly it crosses the patch; a watertight kernel must hit some triangle.

class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : engine_(seed) {}
  double operator()(double lo, double hi) {
    return lo + (hi - lo) * std::ldexp(static_cast<double>(engine_() >> 11), -53);
  }

 private:
  std::mt19937_64 engine_;  // fully specified by the standard: the same stream everywhere
};

struct Frame {  // an orthonormal basis (u, v) of a random plane, and a transversal direction
  std::array<double, 3> u, v, direction;
};

Frame random_frame(Uniform& uniform) {
  const double theta = uniform(0, 2 * std::numbers::pi), phi = uniform(0.3, 2.8),
               psi = uniform(0, 2 * std::numbers::pi);
  const std::array<double, 3> n{std::sin(phi) * std::cos(theta), std::sin(phi) * std::sin(theta),
                                std::cos(phi)};
  // u: any unit vector orthogonal to n; v = n x u.
  std::array<double, 3> u{-n[1], n[0], 0};
  const double u_length = std::hypot(u[0], u[1]);
  u = {u[0] / u_length, u[1] / u_length, 0};
  const std::array<double, 3> v{n[1] * u[2] - n[2] * u[1], n[2] * u[0] - n[0] * u[2],
                                n[0] * u[1] - n[1] * u[0]};
  // A direction at least ~20 degrees away from the plane, of random length and sense.
  const double tilt = uniform(0.35, 1.0), length = uniform(0.25, 4);
  const double scale = uniform(0, 1) < 0.5 ? -length : length;
  const double in_plane = std::sqrt(1 - tilt * tilt);
  std::array<double, 3> direction{};
  for (int i = 0; i < 3; ++i) {
    direction[i] = scale * (tilt * n[i] + in_plane * (std::cos(psi) * u[i] + std::sin(psi) * v[i]));
  }
  return {u, v, direction};
}

template <class T>
Vec3<T> on_plane(const std::array<double, 3>& origin, const Frame& f, double x, double y) {
  return vec<T>(origin[0] + x * f.u[0] + y * f.v[0], origin[1] + x * f.u[1] + y * f.v[1],
                origin[2] + x * f.u[2] + y * f.v[2]);
}

template <class T>
Ray<T> ray_towards(const Vec3<T>& target, const Frame& f, double t) {
  const Vec3<T> direction = vec<T>(f.direction[0], f.direction[1], f.direction[2]);
  return {target - static_cast<T>(t) * direction, direction};
}

// A generated patch: triangles that share an edge or a vertex, and a ray aimed at it.
template <class T>
struct Patch {
  std::array<Triangle<T>, 8> triangles{};
  std::size_t count = 0;
  Ray<T> ray;
};

// Each triangle of a patch rotated by 0, 1 or 2 places (orientation kept), one draw per
// triangle: no vertex position holds the shared edge or vertex more than another.
template <class T>
void rotate_vertex_order(Uniform& uniform, Patch<T>& patch) {
  for (std::size_t k = 0; k < patch.count; ++k) {
    auto& t = patch.triangles[k];
    for (int turns = static_cast<int>(uniform(0, 3)); turns > 0; --turns) t = {t.v1, t.v2, t.v0};
  }
}

// A planar convex quad a c b d split along a b into A = (a, b, c) and B = (b, a, d), each
// then rotated; the ray is aimed at a point of a b, rounded: on the edge or within ULPs of
// it.
template <class T>
Patch<T> shared_edge_patch(Uniform& uniform) {
  const Frame f = random_frame(uniform);
  const std::array<double, 3> center{uniform(-4, 4), uniform(-4, 4), uniform(-4, 4)};
  // One draw per declaration: the order of draws is then fixed on every compiler.
  const double half = uniform(0.5, 2);
  const double a_y = uniform(-0.2, 0.2), b_y = uniform(-0.2, 0.2);
  const double c_x = uniform(-0.5, 0.5), c_y = uniform(0.8, 2);
  const double d_x = uniform(-0.5, 0.5), d_y = -uniform(0.8, 2);
  const Vec3<T> a = on_plane<T>(center, f, -half, a_y), b = on_plane<T>(center, f, half, b_y);
  const Vec3<T> c = on_plane<T>(center, f, c_x, c_y), d = on_plane<T>(center, f, d_x, d_y);
  const T s = static_cast<T>(uniform(0.1, 0.9));
  Patch<T> patch{{{{a, b, c}, {b, a, d}}}, 2, ray_towards(a + s * (b - a), f, uniform(0.5, 8))};
  rotate_vertex_order(uniform, patch);
  return patch;
}

// A closed planar fan of 3 to 8 triangles around c (gaps below 180 degrees, so c is
// interior), each then rotated; the ray is aimed at c, rounded.
template <class T>
Patch<T> shared_vertex_patch(Uniform& uniform) {
  const Frame f = random_frame(uniform);
  const std::array<double, 3> center{uniform(-4, 4), uniform(-4, 4), uniform(-4, 4)};
  const auto n = static_cast<std::size_t>(uniform(3, 9));
  const double start = uniform(0, 2 * std::numbers::pi);
  std::array<Vec3<T>, 8> ring{};
  for (std::size_t k = 0; k < n; ++k) {
    const double angle =
        start + 2 * std::numbers::pi * (double(k) + uniform(-0.2, 0.2)) / double(n);
    const double radius = uniform(0.5, 2);
    ring[k] = on_plane<T>(center, f, radius * std::cos(angle), radius * std::sin(angle));
  }
  const Vec3<T> c = on_plane<T>(center, f, 0, 0);
  Patch<T> patch{{}, n, ray_towards(c, f, uniform(0.5, 8))};
  for (std::size_t k = 0; k < n; ++k) patch.triangles[k] = {c, ring[k], ring[(k + 1) % n]};
  rotate_vertex_order(uniform, patch);
  return patch;
}

bool claims_watertight(const TriangleVariant& v) {
  for (const Claim& claim : v.claims) {
    if (claim.name == claims::watertight.name) return true;
  }
  return false;
}

constexpr int generated_patches = 20'000;

// Runs every registered variant, correct and wrong, on the same generated patches and
// counts the leaks (the ray hits no triangle). Variants claiming watertightness must
// never leak; the others must leak at least once, or the patches are not on the
// knife-edge and the test proves nothing.
template <class T>
std::map<std::string_view, int> expect_watertight_claims_hold(Patch<T> (*generate)(Uniform&),
                                                              std::uint64_t seed) {
  std::vector<const TriangleVariant*> variants;
  for (const TriangleVariant& v : triangle_variants) variants.push_back(&v);
  for (const TriangleVariant& v : triangle_wrong_variants) variants.push_back(&v);
  std::vector<int> leaks(variants.size(), 0);
  Uniform uniform(seed);
  for (int i = 0; i < generated_patches; ++i) {
    const Patch<T> patch = generate(uniform);
    for (std::size_t k = 0; k < variants.size(); ++k) {
      bool hit = false;
      for (std::size_t j = 0; j < patch.count && !hit; ++j) {
        hit = variants[k]->kernel<T>()(patch.ray, patch.triangles[j]).hit;
      }
      const bool claimed = claims_watertight(*variants[k]) && !variants[k]->deliberately_wrong();
      if (!hit && claimed && leaks[k] < 5) {
        ADD_FAILURE() << variants[k]->name << " leaks: " << describe(patch.ray, patch.triangles[0])
                      << ", then " << describe(patch.ray, patch.triangles[1]);
      }
      leaks[k] += !hit;
    }
  }
  std::map<std::string_view, int> leaks_by_name;
  int unclaimed_leaks = 0;
  for (std::size_t k = 0; k < variants.size(); ++k) {
    const bool claimed = claims_watertight(*variants[k]) && !variants[k]->deliberately_wrong();
    if (claimed) {
      EXPECT_EQ(leaks[k], 0) << variants[k]->name;
    }
    if (!claimed && !variants[k]->deliberately_wrong()) unclaimed_leaks += leaks[k];
    ::testing::Test::RecordProperty(std::string(variants[k]->name) + ".leaks", leaks[k]);
    leaks_by_name[variants[k]->name] = leaks[k];
  }
  EXPECT_GT(unclaimed_leaks, 0) << "no kernel leaked: the generated rays miss the knife-edge";
  return leaks_by_name;
}

TYPED_TEST(TriangleKernelTest, WatertightKernelsNeverLeakThroughGeneratedSharedEdges) {
  expect_watertight_claims_hold<TypeParam>(&shared_edge_patch<TypeParam>, 0x5EED0001);
}

TYPED_TEST(TriangleKernelTest, WatertightKernelsNeverLeakThroughGeneratedSharedVertices) {
  const auto leaks =
      expect_watertight_claims_hold<TypeParam>(&shared_vertex_patch<TypeParam>, 0x5EED0002);
  // At a shared vertex two edge functions of each triangle are near zero, and often exactly
  // zero: a wrong variant that breaks watertightness is caught here.
  for (const TriangleVariant& v : triangle_wrong_variants) {
    if (v.breaks == claims::watertight.name) {
      EXPECT_GT(leaks.at(v.name), 0) << v.name;
    }
  }
}

// ---------------------------------------------------------------------------
// The deliberately wrong variants, each caught on a case built for its defect.

TYPED_TEST(TriangleKernelTest, WoopStrictEdgeLeaksThroughTheSharedEdge) {
  using T = TypeParam;
  const SharedEdge<T> mesh;
  EXPECT_TRUE(misses(wrong::woop_strict_edge(mesh.ray, mesh.first)));
  EXPECT_TRUE(misses(wrong::woop_strict_edge(mesh.ray, mesh.second)));
  // Away from that edge it is the correct kernel.
  EXPECT_TRUE(
      hits_at(wrong::woop_strict_edge(Ray<T>{vec<T>(1, 2, 3), vec<T>(0, 0, -1)}, axis_triangle<T>),
              T(3), {T(0.25), T(0.25), T(0.5)}, 0));
}

TYPED_TEST(TriangleKernelTest, BussNoParallelCheckReturnsANonFiniteHit) {
  using T = TypeParam;
  const Triangle<T>& tri = axis_triangle<T>;                 // normal (0, 0, 16)
  const Ray<T> in_plane{vec<T>(-1, 1, 0), vec<T>(1, 0, 0)};  // t = 0 / 0 = NaN
  const Ray<T> below{vec<T>(1, 1, -1), vec<T>(1, 0, 0)};     // t = 16 / 0 = +inf
  for (const Ray<T>& ray : {in_plane, below}) {
    const TriangleHit<T> wrong_hit = wrong::buss_no_parallel_check(ray, tri);
    EXPECT_TRUE(wrong_hit.hit && !finite(wrong_hit)) << describe(wrong_hit);
    EXPECT_TRUE(misses(buss(ray, tri)));
  }
}

TYPED_TEST(TriangleKernelTest, MollerTrumboreNoTCheckHitsATriangleBehindTheOrigin) {
  using T = TypeParam;
  const Triangle<T> behind{vec<T>(0, 0, -1), vec<T>(4, 0, -1), vec<T>(0, 4, -1)};
  const Ray<T> ray{vec<T>(1, 2, 0), vec<T>(0, 0, 1)};
  const TriangleHit<T> wrong_hit = wrong::moller_trumbore_no_t_check(ray, behind);
  EXPECT_TRUE(hits_at(wrong_hit, T(-1), {T(0.25), T(0.25), T(0.5)}, 0));
  EXPECT_TRUE(misses(moller_trumbore(ray, behind)));
  // In front, it agrees with the correct kernel.
  const Ray<T> toward{vec<T>(1, 2, 0), vec<T>(0, 0, -1)};
  EXPECT_TRUE(hits_at(wrong::moller_trumbore_no_t_check(toward, behind), T(1),
                      {T(0.25), T(0.25), T(0.5)}, 0));
}

TYPED_TEST(TriangleKernelTest, BussSignErrorMisclassifiesObviousPoints) {
  using T = TypeParam;
  const Triangle<T>& tri = axis_triangle<T>;
  // Interior, b = (1/4, 1/4, 1/2): the flipped gamma is -1/2, a false miss.
  const Ray<T> interior{vec<T>(1, 2, 3), vec<T>(0, 0, -1)};
  EXPECT_TRUE(misses(wrong::buss_sign_error(interior, tri)));
  EXPECT_TRUE(buss(interior, tri).hit);
  // Exterior, b = (3/4, 1/2, -1/4): the flipped gamma is 1/4 and alpha 1/4, a false hit.
  const Ray<T> exterior{vec<T>(2, -1, 3), vec<T>(0, 0, -1)};
  EXPECT_TRUE(wrong::buss_sign_error(exterior, tri).hit);
  EXPECT_TRUE(misses(buss(exterior, tri)));
}

// ---------------------------------------------------------------------------
// The registry.

const TriangleVariant* find_variant(std::string_view name) {
  for (const TriangleVariant& v : triangle_variants) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

bool is_family_dot_variant(std::string_view name) {
  const auto dot = name.find('.');
  if (dot == std::string_view::npos || dot == 0 || name.back() == '.') return false;
  if (name.find("..") != std::string_view::npos) return false;
  for (char ch : name) {
    if (!((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '.'))
      return false;
  }
  return true;
}

std::string_view family_of(std::string_view name) { return name.substr(0, name.find('.')); }

TEST(TriangleRegistry, NamesAreUniqueFamilyDotVariant) {
  std::set<std::string_view> names;
  for (const auto& list : {std::span<const TriangleVariant>(triangle_variants),
                           std::span<const TriangleVariant>(triangle_wrong_variants)}) {
    for (const TriangleVariant& v : list) {
      EXPECT_TRUE(is_family_dot_variant(v.name)) << v.name;
      EXPECT_EQ(family_of(v.name), "triangle") << v.name;
      EXPECT_TRUE(names.insert(v.name).second) << "duplicate " << v.name;
    }
  }
}

TEST(TriangleRegistry, EveryVariantHasBothKernelsAndClaims) {
  for (const auto& list : {std::span<const TriangleVariant>(triangle_variants),
                           std::span<const TriangleVariant>(triangle_wrong_variants)}) {
    for (const TriangleVariant& v : list) {
      SCOPED_TRACE(std::string(v.name));
      EXPECT_NE(v.kernel_float, nullptr);
      EXPECT_NE(v.kernel_double, nullptr);
      EXPECT_EQ(v.kernel<float>(), v.kernel_float);
      EXPECT_EQ(v.kernel<double>(), v.kernel_double);
      EXPECT_FALSE(v.claims.empty());
      std::set<std::string_view> claim_names;
      for (const Claim& claim : v.claims) {
        EXPECT_TRUE(claim_names.insert(claim.name).second) << "duplicate claim " << claim.name;
        EXPECT_FALSE(claim.statement.empty());
        EXPECT_FALSE(claim.classes.empty());
        EXPECT_TRUE(claim.forbidden != 0 || !claim.counter.empty())
            << claim.name << " forbids nothing and names no counter";
      }
      EXPECT_TRUE(claim_names.count(claims::finite_output.name))
          << "every kernel promises finite output";
    }
  }
}

TEST(TriangleRegistry, CorrectVariantsAreNotMarkedWrong) {
  for (const TriangleVariant& v : triangle_variants) {
    EXPECT_FALSE(v.deliberately_wrong()) << v.name;
    EXPECT_TRUE(v.defect.empty() && v.breaks.empty()) << v.name;
  }
}

TEST(TriangleRegistry, EveryWrongVariantImitatesACorrectOneAndBreaksOneOfItsClaims) {
  for (const TriangleVariant& v : triangle_wrong_variants) {
    SCOPED_TRACE(std::string(v.name));
    EXPECT_TRUE(v.deliberately_wrong());
    EXPECT_FALSE(v.defect.empty());
    const TriangleVariant* imitated = find_variant(v.imitates);
    ASSERT_NE(imitated, nullptr) << "imitates unknown variant " << v.imitates;
    EXPECT_EQ(family_of(v.name), family_of(imitated->name));
    bool breaks_a_claim = false;
    for (const Claim& claim : imitated->claims)
      breaks_a_claim = breaks_a_claim || claim.name == v.breaks;
    EXPECT_TRUE(breaks_a_claim) << v.breaks << " is not a claim of " << imitated->name;
  }
}

// Each wrong variant has a pinned witness, a case on which it answers differently from the
// variant it imitates; a new wrong variant without one fails here.
template <class T>
struct Witness {
  std::string_view variant;
  Ray<T> ray;
  Triangle<T> tri;
};

// The shared edge of SharedEdge listed opposite v0 in both triangles.
template <class T>
struct SharedEdgeOppositeV0 : SharedEdge<T> {
  Triangle<T> first_rotated{this->c, this->a, this->b}, second_rotated{this->d, this->b, this->a};
};

// A small triangle, 2^-10 wide: its determinant with a unit direction is 2^-20, below the
// published EPSILON 1e-6, and the ray hits its interior at t = 1.
template <class T>
struct SmallTriangle {
  static constexpr T s = T(1) / 1024;
  Triangle<T> tri{vec<T>(0, 0, 0), vec<T>(s, 0, 0), vec<T>(0, s, 0)};
  Ray<T> ray{vec<T>(s / 4, s / 4, 1), vec<T>(0, 0, -1)};
};

// A triangle of legs a with a^2 subnormal and 1/a^2 beyond T's range (float a = 2^-65,
// double 2^-515): for the axis ray through b = (1/2, 1/4, 1/4) Cramer's rule gives
// det = a^2, b1 = b2 = (a^2 / 4) / a^2 = 1/4 and t = a^2 (1 / a^2) = inf.
template <class T>
struct SubnormalDeterminant {
  static constexpr int exponent = std::is_same_v<T, float> ? -65 : -515;
  T a = std::ldexp(T(1), exponent);
  Triangle<T> tri{vec<T>(0, 0, 0), Vec3<T>{a, 0, 0}, Vec3<T>{0, a, 0}};
  Ray<T> ray{Vec3<T>{a / 4, a / 4, 1}, vec<T>(0, 0, -1)};
};

TYPED_TEST(TriangleKernelTest, WoopStrictEdgeV0LeaksOnlyWhereTheSharedEdgeIsOppositeV0) {
  using T = TypeParam;
  const SharedEdgeOppositeV0<T> mesh;
  EXPECT_TRUE(misses(wrong::woop_strict_edge_v0(mesh.ray, mesh.first_rotated)));
  EXPECT_TRUE(misses(wrong::woop_strict_edge_v0(mesh.ray, mesh.second_rotated)));
  EXPECT_TRUE(woop_watertight(mesh.ray, mesh.first_rotated).hit);
  // Listed as the old generators listed it, the same mesh does not leak.
  EXPECT_TRUE(wrong::woop_strict_edge_v0(mesh.ray, mesh.first).hit);
  EXPECT_TRUE(wrong::woop_strict_edge_v0(mesh.ray, mesh.second).hit);
}

TYPED_TEST(TriangleKernelTest, MollerTrumboreDetEpsilonMissesASmallTriangle) {
  using T = TypeParam;
  const SmallTriangle<T> small;
  EXPECT_TRUE(misses(moller_trumbore<T, MollerTrumboreDefect::det_epsilon>(small.ray, small.tri)));
  EXPECT_TRUE(hits_at(moller_trumbore(small.ray, small.tri), T(1), {T(0.5), T(0.25), T(0.25)}, 0));
}

TYPED_TEST(TriangleKernelTest, MollerTrumboreBakedTminMissesANearHit) {
  using T = TypeParam;
  // The interior point of axis_triangle at t = 2^-16 (a direction 2^16 times the distance).
  const Ray<T> ray{vec<T>(1, 2, 3), vec<T>(0, 0, -196608)};
  const T t = std::ldexp(T(1), -16);
  EXPECT_TRUE(misses(moller_trumbore<T, MollerTrumboreDefect::baked_tmin>(ray, axis_triangle<T>)));
  EXPECT_TRUE(hits_at(moller_trumbore(ray, axis_triangle<T>), t, {T(0.25), T(0.25), T(0.5)}, 0));
}

// The derived t error bound (t_accuracy): finite and a few tens of ULPs on a
// well-conditioned case, covering the kernel's error there; none for a ray in the plane
// (D = 0) or a degenerate triangle.
TYPED_TEST(TriangleKernelTest, MollerTrumboreTErrorBoundCoversItsError) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(0, 0, 3), tilted_direction<T>};
  const TriangleHit<T> hit = moller_trumbore(ray, tilted_triangle<T>);
  ASSERT_TRUE(hit.hit);
  const std::uint64_t bound = moller_trumbore_t_error_ulps(ray, tilted_triangle<T>, 2.0);
  EXPECT_GE(bound, 35u);  // 2 (8 + 7 + 2) + 1 at condition 1: never below
  EXPECT_LE(bound, 200u);
  EXPECT_LE(fp::ulp_distance(hit.t, T(2)), bound);
  const Ray<T> in_plane{vec<T>(-1, 1, 0), vec<T>(1, 0, 0)};
  EXPECT_EQ(moller_trumbore_t_error_ulps(in_plane, axis_triangle<T>, 1.0), UINT64_MAX);
  const Triangle<T> flat{vec<T>(0, 0, 0), vec<T>(1, 1, 1), vec<T>(2, 2, 2)};
  EXPECT_EQ(moller_trumbore_t_error_ulps(ray, flat, 1.0), UINT64_MAX);
}

// t off by a relative 1e-12 in double: about 4500 ULPs, past the bound of a
// well-conditioned case; in float 1e-6 is 8.4 ULPs, within every bound (at least 35).
TYPED_TEST(TriangleKernelTest, MollerTrumboreTScaledIsPastTheBoundInDoubleOnly) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(1, 2, 3), vec<T>(0, 0, -1)};
  const auto wrong_hit = moller_trumbore<T, MollerTrumboreDefect::t_scaled>(ray, axis_triangle<T>);
  ASSERT_TRUE(wrong_hit.hit);
  const std::uint64_t bound = moller_trumbore_t_error_ulps(ray, axis_triangle<T>, 3.0);
  if constexpr (std::is_same_v<T, double>) {
    EXPECT_GT(fp::ulp_distance(wrong_hit.t, T(3)), bound);
  } else {
    EXPECT_LE(fp::ulp_distance(wrong_hit.t, T(3)), bound);
  }
  EXPECT_TRUE(hits_at(moller_trumbore(ray, axis_triangle<T>), T(3), {T(0.25), T(0.25), T(0.5)}, 0));
}

TYPED_TEST(TriangleKernelTest, MollerTrumboreReciprocalTHitsAtInfinity) {
  using T = TypeParam;
  const SubnormalDeterminant<T> c;
  const TriangleHit<T> wrong_hit =
      moller_trumbore<T, MollerTrumboreDefect::reciprocal_t>(c.ray, c.tri);
  EXPECT_TRUE(wrong_hit.hit && std::isinf(wrong_hit.t)) << describe(wrong_hit);
  EXPECT_TRUE(misses(moller_trumbore(c.ray, c.tri)));  // 1/det overflows b1: no hit at all
}

// Triangles of size s with s^4 below T's subnormals and s^3 normal (float 2^-40, double
// 2^-300): the kernels whose products stay cubic hit them (woop_watertight's degenerate
// test once squared the area's length, a fourth power, and missed them).
TYPED_TEST(TriangleKernelTest, CubicKernelsHitTrianglesWhoseAreaSquaredUnderflows) {
  using T = TypeParam;
  const T s = std::ldexp(T(1), std::is_same_v<T, float> ? -40 : -300);
  const Triangle<T> tri{vec<T>(0, 0, 0), Vec3<T>{4 * s, 0, 0}, Vec3<T>{0, 4 * s, 0}};
  const Ray<T> ray{Vec3<T>{s, 2 * s, 3 * s}, Vec3<T>{0, 0, -s}};
  EXPECT_TRUE(hits_at(woop_watertight(ray, tri), T(3), {T(0.25), T(0.25), T(0.5)}, two_ulps));
  EXPECT_TRUE(hits_at(moller_trumbore(ray, tri), T(3), {T(0.25), T(0.25), T(0.5)}, two_ulps));
}

// The derived barycentric bounds (b_accuracy) of moller_trumbore and woop_watertight: finite
// and small on a well-conditioned case (exact barycentrics 1/4, 1/4, 1/2), covering each
// kernel's error there; none for a ray in the plane. The wrong order {b1, b0, b2} is past
// them (|b0 - b1| = 0 here, so the witness has unequal b0 and b1).
TYPED_TEST(TriangleKernelTest, BarycentricBoundsCoverTheKernelsErrors) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(0, 0, 3), tilted_direction<T>};
  const std::array<double, 3> exact = {0.25, 0.25, 0.5};
  const double u = std::is_same_v<T, float> ? 0x1p-24 : 0x1p-53;
  for (const auto& [hit, bound] :
       {std::pair{moller_trumbore(ray, tilted_triangle<T>),
                  moller_trumbore_b_error_bounds(ray, tilted_triangle<T>, exact)},
        std::pair{woop_watertight(ray, tilted_triangle<T>),
                  woop_watertight_b_error_bounds(ray, tilted_triangle<T>, exact)}}) {
    ASSERT_TRUE(hit.hit);
    const T got[3] = {hit.b0, hit.b1, hit.b2};
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(double(got[i]) - exact[i]), bound[i]) << i;
      EXPECT_GT(bound[i], 2 * u) << i;     // at least the two final roundings
      EXPECT_LT(bound[i], 2000 * u) << i;  // and not vacuous at condition 1
    }
  }
  const Ray<T> in_plane{vec<T>(-1, 1, 0), vec<T>(1, 0, 0)};
  for (const double b : moller_trumbore_b_error_bounds(in_plane, axis_triangle<T>, exact))
    EXPECT_TRUE(std::isinf(b));
  for (const double b : woop_watertight_b_error_bounds(in_plane, axis_triangle<T>, exact))
    EXPECT_TRUE(std::isinf(b));
  // b_order: b0 = 7/8 and b1 = 1/32 exchanged, t and the decision unchanged.
  const Ray<T> off_centre{vec<T>(0.125, 0.375, 1), vec<T>(0, 0, -1)};
  const auto right = moller_trumbore(off_centre, axis_triangle<T>);
  const auto wrong =
      moller_trumbore<T, MollerTrumboreDefect::b_order>(off_centre, axis_triangle<T>);
  ASSERT_TRUE(right.hit && wrong.hit);
  EXPECT_EQ(right.t, wrong.t);
  const auto bound = moller_trumbore_b_error_bounds(
      off_centre, axis_triangle<T>, {double(right.b0), double(right.b1), double(right.b2)});
  EXPECT_GT(std::abs(double(wrong.b0) - double(right.b0)), bound[0]);
}

// A shared_edge case of each scalar (seed 1; float index 1586, double 3357) that
// woop_edge_from_vertex leaks: on this triangle of the pair woop_watertight hits and the
// wrong variant, its shared edge rounded from the other vertex, misses.
template <class T>
Witness<T> edge_from_vertex_witness() {
  const auto v = [](double x, double y, double z) { return vec<T>(T(x), T(y), T(z)); };
  if constexpr (std::is_same_v<T, float>) {
    return {"triangle.wrong.woop_edge_from_vertex",
            {v(0x1.9d4c46p+2, 0x1.aebe7cp+3, 0x1.f99dd4p+2),
             v(-0x1.1ffb14p+0, -0x1.96f814p+0, 0x1.270998p-2)},
            {v(0x1.08651ep+3, 0x1.8e4a04p+2, 0x1.0aa32cp+2),
             v(-0x1.08eec2p-2, 0x1.da4aa2p+2, 0x1.58ac48p+3),
             v(0x1.a2d62ep+1, 0x1.941a12p+3, 0x1.c56d9ap+2)}};
  } else {
    return {"triangle.wrong.woop_edge_from_vertex",
            {v(-0x1.8e5ad64f8fab5p+3, -0x1.6d115a34f570cp+2, -0x1.ce1c59b65923bp+1),
             v(0x1.0ea488d705268p+1, 0x1.e828a4387c57ap-1, 0x1.345eefa2877ep-1)},
            {v(0x1.f7cb7915f614cp+2, 0x1.7539b9582bbdap+1, -0x1.1e7b725f4db1dp+0),
             v(0x1.ac6cd29fef9f2p+2, -0x1.1507c6ae73398p-2, 0x1.4202962ebb28p-3),
             v(0x1.2504a382cec8p-2, 0x1.82966fec772d1p+2, 0x1.970e18a607d12p+1)}};
  }
}

template <class T>
std::array<Witness<T>, 11> witnesses() {
  const SharedEdge<T> mesh;
  const SharedEdgeOppositeV0<T> rotated;
  const SmallTriangle<T> small;
  const SubnormalDeterminant<T> subnormal;
  return {{
      {"triangle.wrong.buss_sign_error", {vec<T>(1, 2, 3), vec<T>(0, 0, -1)}, axis_triangle<T>},
      {"triangle.wrong.buss_no_parallel_check",
       {vec<T>(1, 1, -1), vec<T>(1, 0, 0)},
       axis_triangle<T>},
      {"triangle.wrong.moller_trumbore_no_t_check",
       {vec<T>(1, 2, 3), vec<T>(0, 0, 1)},
       axis_triangle<T>},
      {"triangle.wrong.woop_strict_edge", mesh.ray, mesh.first},
      {"triangle.wrong.woop_strict_edge_v0", rotated.ray, rotated.first_rotated},
      {"triangle.wrong.moller_trumbore_det_epsilon", small.ray, small.tri},
      {"triangle.wrong.moller_trumbore_reciprocal_t", subnormal.ray, subnormal.tri},
      {"triangle.wrong.moller_trumbore_t_scaled",
       {vec<T>(1, 2, 3), vec<T>(0, 0, -1)},
       axis_triangle<T>},
      {"triangle.wrong.moller_trumbore_baked_tmin",
       {vec<T>(1, 2, 3), vec<T>(0, 0, -196608)},
       axis_triangle<T>},
      {"triangle.wrong.moller_trumbore_b_order",
       {vec<T>(0.125, 0.375, 1), vec<T>(0, 0, -1)},
       axis_triangle<T>},
      edge_from_vertex_witness<T>(),
  }};
}

TYPED_TEST(TriangleKernelTest, EveryWrongVariantDisagreesWithItsImitationOnAWitness) {
  using T = TypeParam;
  const auto pinned = witnesses<T>();
  for (const TriangleVariant& v : triangle_wrong_variants) {
    SCOPED_TRACE(std::string(v.name));
    const Witness<T>* witness = nullptr;
    for (const Witness<T>& w : pinned) {
      if (w.variant == v.name) witness = &w;
    }
    ASSERT_NE(witness, nullptr) << "no witness pinned for this variant";
    const TriangleVariant* imitated = find_variant(v.imitates);
    ASSERT_NE(imitated, nullptr);
    const TriangleHit<T> wrong_answer = v.kernel<T>()(witness->ray, witness->tri);
    const TriangleHit<T> right_answer = imitated->kernel<T>()(witness->ray, witness->tri);
    // A different decision, or (for an accuracy defect) the same hit at another t or with
    // other barycentrics.
    EXPECT_TRUE(wrong_answer.hit != right_answer.hit ||
                (wrong_answer.hit &&
                 (wrong_answer.t != right_answer.t || wrong_answer.b0 != right_answer.b0 ||
                  wrong_answer.b1 != right_answer.b1 || wrong_answer.b2 != right_answer.b2)))
        << describe(witness->ray, witness->tri) << ": " << describe(wrong_answer) << " vs "
        << describe(right_answer);
  }
}

}  // namespace
}  // namespace rayrobust::kernels
