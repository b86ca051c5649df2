// Tests for rayrobust/kernels/sphere.hpp and sphere_wrong.hpp.
//
// Hand-made cases use dyadic coordinates chosen so that every operation of every kernel
// is exact: the answers are checked bit for bit. Generated well-conditioned cases check
// that the five kernels agree with each other and with a long double reference; a case
// far from the sphere shows what the Hearn-Baker discriminant buys. Each deliberately
// wrong variant is shown misbehaving on a pinned case. Every kernel is run on every case,
// for float and double. The bounded overloads (Bounds, t_min) are checked against the
// plain ones bit for bit, and t_min against the roots the kernel itself computes
// (RapidCheck properties).
#include "rayrobust/kernels/sphere.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <string_view>

#include "rayrobust/fp/fp.hpp"
#include "rayrobust/kernels/sphere_variants.hpp"
#include "rayrobust/kernels/sphere_wrong.hpp"
#include "support/bounds_properties.hpp"
#include "support/kernel_support.hpp"

namespace rayrobust::kernels {
namespace {

using geom::Ray;
using geom::Sphere;
using geom::Vec3;
using test::describe;
using test::hits_at;
using test::misses;
using test::same_bits;
using test::vec;

template <class T>
using SphereKernelFn = SphereHit<T> (*)(const Ray<T>&, const Sphere<T>&);

template <class T>
struct NamedKernel {
  std::string_view name;
  SphereKernelFn<T> kernel;
  bool textbook_discriminant;  // b^2 - 4ac, rather than from the closest point
};

template <class T>
constexpr std::array<NamedKernel<T>, 5> correct_kernels{{
    {"sphere.buss", &Unbounded<&sphere_buss<T>>::call, false},
    {"sphere.naive", &Unbounded<&sphere_naive<T>>::call, true},
    {"sphere.press", &Unbounded<&sphere_press<T>>::call, true},
    {"sphere.hearn_baker", &Unbounded<&sphere_hearn_baker<T>>::call, false},
    {"sphere.hearn_baker_press", &Unbounded<&sphere_hearn_baker_press<T>>::call, false},
}};

// Runs body(kernel) for every correct kernel, with its name in the trace.
template <class T, class Body>
void for_each_correct_kernel(Body body) {
  for (const NamedKernel<T>& k : correct_kernels<T>) {
    SCOPED_TRACE(std::string(k.name));
    body(k.kernel);
  }
}

template <class T>
using SphereKernelTest = test::ScalarTest<T>;
TYPED_TEST_SUITE(SphereKernelTest, test::Scalars, test::ScalarNames);

template <class T>
constexpr Sphere<T> unit_sphere{vec<T>(0, 0, 0), T(1)};

// ---------------------------------------------------------------------------
// Exact cases.

TYPED_TEST(SphereKernelTest, HitFromOutsideIsExact) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(0, 0, -2), vec<T>(0, 0, 1)};
  // Off the axes: |(-2, -4, -4)| = 6, |(1, 2, 2)| = 3, radius 3, the centre on the line.
  const Ray<T> oblique{vec<T>(-2, -4, -4), vec<T>(1, 2, 2)};
  const Sphere<T> radius_three{vec<T>(0, 0, 0), T(3)};
  for_each_correct_kernel<T>([&](SphereKernelFn<T> kernel) {
    EXPECT_TRUE(hits_at(kernel(ray, unit_sphere<T>), T(1), 0));
    EXPECT_TRUE(hits_at(kernel(oblique, radius_three), T(1), 0));
  });
}

// t is measured in units of the direction: scaling u by 2^k scales t by 2^-k exactly
// (each kernel's arithmetic scales exactly), and by 3 within two ULPs.
TYPED_TEST(SphereKernelTest, TScalesInverselyWithTheDirection) {
  using T = TypeParam;
  // A case whose answer is not dyadic, so every kernel rounds somewhere.
  const Ray<T> base{vec<T>(0.3, -0.2, -3), vec<T>(0.1, 0.05, 1)};
  const Sphere<T> sphere{vec<T>(0.1, 0.1, 0.2), T(1.1)};
  for_each_correct_kernel<T>([&](SphereKernelFn<T> kernel) {
    const SphereHit<T> reference = kernel(base, sphere);
    ASSERT_TRUE(reference.hit) << describe(base, sphere);
    for (int k = -6; k <= 6; ++k) {
      const Ray<T> scaled{base.origin, std::ldexp(T(1), k) * base.direction};
      EXPECT_TRUE(hits_at(kernel(scaled, sphere), std::ldexp(reference.t, -k), 0))
          << "scale 2^" << k;
    }
    const Ray<T> axis{vec<T>(0, 0, -2), vec<T>(0, 0, 3)};
    EXPECT_TRUE(hits_at(kernel(axis, unit_sphere<T>), T(1) / T(3), 2));
    const Ray<T> oblique{vec<T>(-2, -4, -4), vec<T>(0.25, 0.5, 0.5)};
    EXPECT_TRUE(hits_at(kernel(oblique, Sphere<T>{vec<T>(0, 0, 0), T(3)}), T(4), 0));
  });
}

TYPED_TEST(SphereKernelTest, OriginInsideHitsTheFarSide) {
  using T = TypeParam;
  const Sphere<T> radius_five{vec<T>(0, 0, 0), T(5)};
  for_each_correct_kernel<T>([&](SphereKernelFn<T> kernel) {
    EXPECT_TRUE(hits_at(kernel({vec<T>(0, 0, 0), vec<T>(0, 0, 1)}, unit_sphere<T>), T(1), 0));
    // Off the centre, towards and away from it: roots -1/2, 3/2 and -3/2, 1/2.
    EXPECT_TRUE(hits_at(kernel({vec<T>(0, 0, 0.5), vec<T>(0, 0, -1)}, unit_sphere<T>), T(1.5), 0));
    EXPECT_TRUE(hits_at(kernel({vec<T>(0, 0, 0.5), vec<T>(0, 0, 1)}, unit_sphere<T>), T(0.5), 0));
    // Perpendicular to the offset (b == 0, press's sign(0) branch): roots -4 and 4.
    EXPECT_TRUE(hits_at(kernel({vec<T>(3, 0, 0), vec<T>(0, 0, 1)}, radius_five), T(4), 0));
    EXPECT_TRUE(hits_at(kernel({vec<T>(3, 0, 0), vec<T>(0, 0, 0.25)}, radius_five), T(16), 0));
  });
}

TYPED_TEST(SphereKernelTest, TangentRayHitsAtTheDoubleRootWhenItIsAhead) {
  using T = TypeParam;
  // The line x = 1, y = 0 touches the unit sphere at (1, 0, 0); every kernel computes a
  // discriminant of exactly zero.
  const Ray<T> ahead{vec<T>(1, 0, -2), vec<T>(0, 0, 1)};
  const Ray<T> ahead_scaled{vec<T>(1, 0, -2), vec<T>(0, 0, 4)};
  const Ray<T> behind{vec<T>(1, 0, 2), vec<T>(0, 0, 1)};
  for_each_correct_kernel<T>([&](SphereKernelFn<T> kernel) {
    EXPECT_TRUE(hits_at(kernel(ahead, unit_sphere<T>), T(2), 0));
    EXPECT_TRUE(hits_at(kernel(ahead_scaled, unit_sphere<T>), T(0.5), 0));
    EXPECT_TRUE(misses(kernel(behind, unit_sphere<T>)));
  });
}

TYPED_TEST(SphereKernelTest, MissesBesideAndBehind) {
  using T = TypeParam;
  const Ray<T> beside{vec<T>(2, 0, -2), vec<T>(0, 0, 1)};
  const Ray<T> just_beside{vec<T>(1.0625, 0, -2), vec<T>(0, 0, 1)};
  const Ray<T> behind{vec<T>(0, 0, -2), vec<T>(0, 0, -1)};
  const Ray<T> behind_oblique{vec<T>(-2, -4, -4), vec<T>(-1, -2, -2)};
  for_each_correct_kernel<T>([&](SphereKernelFn<T> kernel) {
    EXPECT_TRUE(misses(kernel(beside, unit_sphere<T>)));
    EXPECT_TRUE(misses(kernel(just_beside, unit_sphere<T>)));
    EXPECT_TRUE(misses(kernel(behind, unit_sphere<T>)));
    EXPECT_TRUE(misses(kernel(behind_oblique, Sphere<T>{vec<T>(0, 0, 0), T(3)})));
  });
}

// The surface is a closed set but t = 0 is not ahead: from a point on it, pointing in, the
// hit is the far side; pointing out, or along the surface, a miss.
TYPED_TEST(SphereKernelTest, OriginOnTheSurfaceHitsOnlyTheFarSide) {
  using T = TypeParam;
  const Vec3<T> south = vec<T>(0, 0, -1);
  for_each_correct_kernel<T>([&](SphereKernelFn<T> kernel) {
    EXPECT_TRUE(hits_at(kernel({south, vec<T>(0, 0, 1)}, unit_sphere<T>), T(2), 0));
    EXPECT_TRUE(hits_at(kernel({south, vec<T>(0, 0, 0.5)}, unit_sphere<T>), T(4), 0));
    EXPECT_TRUE(misses(kernel({south, vec<T>(0, 0, -1)}, unit_sphere<T>)));
    EXPECT_TRUE(misses(kernel({south, vec<T>(1, 0, 0)}, unit_sphere<T>)));  // tangent at t = 0
    EXPECT_TRUE(misses(kernel({south, vec<T>(0, 0, 0)}, unit_sphere<T>)));  // no direction
  });
}

TYPED_TEST(SphereKernelTest, DegenerateInputIsMissedOrFinite) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(0, 0, -2), vec<T>(0, 0, 1)};
  const Ray<T> no_direction{vec<T>(0, 0, -2), vec<T>(0, 0, 0)};
  const Sphere<T> point{vec<T>(0, 0, 0), T(0)};
  for_each_correct_kernel<T>([&](SphereKernelFn<T> kernel) {
    EXPECT_TRUE(misses(kernel(no_direction, unit_sphere<T>)));
    // A sphere of radius 0 on the ray: the oracle calls it degenerate; any answer is
    // allowed but a non-finite one.
    const SphereHit<T> at_point = kernel(ray, point);
    EXPECT_TRUE(!at_point.hit || std::isfinite(at_point.t)) << describe(at_point);
  });
}

TYPED_TEST(SphereKernelTest, NaNInputIsAMiss) {
  using T = TypeParam;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const Ray<T> ray{vec<T>(0, 0, -2), vec<T>(0, 0, 1)};
  for_each_correct_kernel<T>([&](SphereKernelFn<T> kernel) {
    EXPECT_TRUE(misses(kernel({Vec3<T>{T(0), nan, T(-2)}, ray.direction}, unit_sphere<T>)));
    EXPECT_TRUE(misses(kernel({ray.origin, Vec3<T>{nan, T(0), T(1)}}, unit_sphere<T>)));
    EXPECT_TRUE(misses(kernel(ray, Sphere<T>{vec<T>(0, 0, 0), nan})));
    EXPECT_TRUE(misses(kernel(ray, Sphere<T>{Vec3<T>{T(0), T(0), nan}, T(1)})));
  });
}

// Finite input whose t overflows: radius R = 2^k, origin at distance 2R, |u| = 2^-m with
// t = R / |u| beyond the largest T, and u.u = 2^-2m still (subnormal but) nonzero. Every
// operation of the textbook quadratic is exact except the final division, which gives
// +inf; the guard turns it into a miss.
template <class T>
struct OverflowingT {
  static constexpr int k = std::is_same_v<T, float> ? 60 : 500;
  static constexpr int m = std::is_same_v<T, float> ? 70 : 530;
  Ray<T> ray{{T(0), T(0), -std::ldexp(T(2), k)}, {T(0), T(0), std::ldexp(T(1), -m)}};
  Sphere<T> sphere{vec<T>(0, 0, 0), std::ldexp(T(1), k)};
};

TYPED_TEST(SphereKernelTest, OverflowingTIsAMiss) {
  using T = TypeParam;
  const OverflowingT<T> input;
  const SphereQuadratic<T> quad = textbook_quadratic(input.ray, input.sphere);
  ASSERT_GT(quad.a, T(0));
  ASSERT_GT(quad.discriminant, T(0));
  EXPECT_TRUE(std::isinf((-quad.b - std::sqrt(quad.discriminant)) / (T(2) * quad.a)))
      << "the unguarded near root should overflow";
  for_each_correct_kernel<T>(
      [&](SphereKernelFn<T> kernel) { EXPECT_TRUE(misses(kernel(input.ray, input.sphere))); });
}

// ---------------------------------------------------------------------------
// Generated well-conditioned cases: the origin at 2 to max_origin_distance radii from the
// centre (or inside, at most half a radius from it), lines through the inner half of the
// sphere, so that the normalised discriminant D is at least min_discriminant, and |u|
// from 1/4 to 4.
constexpr double max_origin_distance = 4;  // in radii
constexpr double min_discriminant = 0.75;  // 1 - (1/2)^2

// Worst-case estimates, in ULPs of t (an ULP is at least u |t|). The textbook
// discriminant adds up roundings of b^2, f.f and 4ac, each about u 4a|f|^2: its relative
// error is about 5u (|f| / r)^2 / D. The closest-point forms round |l|^2 with an absolute
// error of about 3u |f| |l|, a relative error of about 3u (|f| / r) / D in r^2 - |l|^2.
// The square root halves either; the near root from outside is at least its sqrt term,
// and the far root from inside (|f| <= r/2, a smaller error) at most 2.4 times smaller.
// Eight more ULPs cover each kernel's own roundings.
constexpr std::uint64_t textbook_agreement_ulps = static_cast<std::uint64_t>(
    5 * max_origin_distance * max_origin_distance / min_discriminant / 2 + 8);
constexpr std::uint64_t closest_point_agreement_ulps =
    static_cast<std::uint64_t>(3 * max_origin_distance / min_discriminant / 2 + 8);

// The nearest root ahead, in long double, by the Hearn-Baker discriminant and the Press
// roots (64-bit significands: on these cases about 2^-11 ULP of double).
template <class T>
long double reference_t(const Ray<T>& ray, const Sphere<T>& sphere) {
  using L = long double;
  const Vec3<L> u = geom::convert<L>(ray.direction);
  const Vec3<L> f = geom::convert<L>(ray.origin) - geom::convert<L>(sphere.centre);
  const L r = sphere.radius;
  const L a = dot(u, u), h = dot(u, f), c = dot(f, f) - r * r;
  const Vec3<L> l = f - (h / a) * u;
  const L s = std::sqrt(a * (r * r - dot(l, l)));
  const L q = h < 0 ? s - h : -(h + s);  // -(b + sign(b) sqrt(disc)) / 2
  const L x1 = q / a, x2 = c / q;
  const L near = std::min(x1, x2), far = std::max(x1, x2);
  return near > 0 ? near : far;
}

template <class T>
struct GeneratedCase {
  Ray<T> ray;
  Sphere<T> sphere;
};

class CaseGenerator {
 public:
  explicit CaseGenerator(std::uint64_t seed) : rng_(seed) {}

  template <class T>
  GeneratedCase<T> next(bool inside) {
    const Vec3<double> c = uniform(-1, 1) * unit_vector();
    const double r = std::exp2(uniform(-1, 1));
    const Vec3<double> w = unit_vector();
    const Vec3<double> p =
        c + (r * (inside ? uniform(0, 0.5) : uniform(2, max_origin_distance))) * w;
    // From outside, aim at a point of the inner ball of radius r sqrt(1 - D); from inside,
    // anywhere (the origin is in that ball).
    const Vec3<double> aim =
        inside ? p + unit_vector()
               : c + (r * uniform(0, std::sqrt(1 - min_discriminant))) * unit_vector();
    const double scale = std::exp2(uniform(-2, 2));
    return {{geom::convert<T>(p), geom::convert<T>(scale * (aim - p))},
            {geom::convert<T>(c), static_cast<T>(r)}};
  }

 private:
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  Vec3<double> unit_vector() {
    for (;;) {
      const Vec3<double> v{uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
      const double n2 = dot(v, v);
      if (n2 > 0.01 && n2 <= 1) return (1 / std::sqrt(n2)) * v;
    }
  }
  std::mt19937_64 rng_;
};

TYPED_TEST(SphereKernelTest, KernelsAgreeOnWellConditionedCases) {
  using T = TypeParam;
  CaseGenerator generator(0x5EED5EED);
  std::array<std::uint64_t, 5> worst_vs_reference{};
  std::uint64_t worst_spread = 0;
  for (int i = 0; i < 20000; ++i) {
    const bool inside = i % 4 == 0;
    const GeneratedCase<T> gen = generator.next<T>(inside);
    const T reference = static_cast<T>(reference_t(gen.ray, gen.sphere));
    T lowest = std::numeric_limits<T>::infinity(), highest = -lowest;
    for (std::size_t k = 0; k < correct_kernels<T>.size(); ++k) {
      const NamedKernel<T>& kernel = correct_kernels<T>[k];
      const SphereHit<T> hit = kernel.kernel(gen.ray, gen.sphere);
      ASSERT_TRUE(hits_at(
          hit, reference,
          kernel.textbook_discriminant ? textbook_agreement_ulps : closest_point_agreement_ulps))
          << kernel.name << (inside ? ", inside: " : ": ") << describe(gen.ray, gen.sphere);
      worst_vs_reference[k] = std::max(worst_vs_reference[k], fp::ulp_distance(hit.t, reference));
      lowest = std::min(lowest, hit.t);
      highest = std::max(highest, hit.t);
    }
    worst_spread = std::max(worst_spread, fp::ulp_distance(lowest, highest));
  }
  EXPECT_LE(worst_spread, textbook_agreement_ulps);
  for (std::size_t k = 0; k < correct_kernels<T>.size(); ++k) {
    ::testing::Test::RecordProperty(std::string(correct_kernels<T>[k].name) + ".worst_ulps",
                                    static_cast<int>(worst_vs_reference[k]));
  }
  ::testing::Test::RecordProperty("worst_spread_ulps", static_cast<int>(worst_spread));
}

// ---------------------------------------------------------------------------
// Far from the sphere. A unit sphere at the origin, the ray parallel to z at height
// y0 = fl(0.6) from z = -d: exactly, t = d - sqrt(1 - y0^2), which long double computes
// to within an ULP of its own (2^-11 ULP of double). f.f = d^2 + y0^2 is rounded at
// about u d^2 (10^-4 in double at d = 10^6, 0.06 in float at d = 10^3), against a
// discriminant of 4 (1 - y0^2), about 2.6: the textbook forms lose about (u d^2 / 2.6)
// / u ULPs of their sqrt term, while |l| = y0 is computed exactly.
template <class T>
constexpr double far_distance = std::is_same_v<T, float> ? 1e3 : 1e6;

TYPED_TEST(SphereKernelTest, FarFromTheSphereHearnBakerKeepsTheAccuracyNaiveLoses) {
  using T = TypeParam;
  const T y0 = static_cast<T>(0.6);
  const T d = static_cast<T>(far_distance<T>);
  const Ray<T> ray{{T(0), y0, -d}, vec<T>(0, 0, 1)};
  const long double y = y0;
  const T exact = static_cast<T>(static_cast<long double>(d) - std::sqrt(1.0L - y * y));
  const SphereHit<T> naive = sphere_naive(ray, unit_sphere<T>);
  const SphereHit<T> press = sphere_press(ray, unit_sphere<T>);
  ASSERT_TRUE(naive.hit && press.hit) << describe(ray, unit_sphere<T>);
  EXPECT_GT(fp::ulp_distance(naive.t, exact), 100u) << describe(naive);
  EXPECT_GT(fp::ulp_distance(press.t, exact), 100u) << describe(press);
  EXPECT_TRUE(hits_at(sphere_hearn_baker_press(ray, unit_sphere<T>), exact, 2));
  EXPECT_TRUE(hits_at(sphere_hearn_baker(ray, unit_sphere<T>), exact, 2));
  EXPECT_TRUE(hits_at(sphere_buss(ray, unit_sphere<T>), exact, 2));
  ::testing::Test::RecordProperty("naive_ulps", static_cast<int>(fp::ulp_distance(naive.t, exact)));
}

// ---------------------------------------------------------------------------
// The deliberately wrong variants, each caught on a case built for its defect, and right
// where its defect does not matter.

TYPED_TEST(SphereKernelTest, NaiveNoInsideMissesFromInside) {
  using T = TypeParam;
  const Ray<T> inside{vec<T>(0, 0, 0), vec<T>(0, 0, 1)};
  EXPECT_TRUE(misses(wrong::sphere_naive_no_inside(inside, unit_sphere<T>)));
  EXPECT_TRUE(hits_at(sphere_naive(inside, unit_sphere<T>), T(1), 0));
  const Ray<T> outside{vec<T>(0, 0, -2), vec<T>(0, 0, 1)};
  EXPECT_TRUE(hits_at(wrong::sphere_naive_no_inside(outside, unit_sphere<T>), T(1), 0));
}

TYPED_TEST(SphereKernelTest, PressFarRootReturnsTheFarSideFromOutside) {
  using T = TypeParam;
  const Ray<T> outside{vec<T>(0, 0, -2), vec<T>(0, 0, 1)};
  EXPECT_TRUE(hits_at(wrong::sphere_press_far_root(outside, unit_sphere<T>), T(3), 0));
  EXPECT_TRUE(hits_at(sphere_press(outside, unit_sphere<T>), T(1), 0));
  const Ray<T> inside{vec<T>(0, 0, 0.5), vec<T>(0, 0, -1)};
  EXPECT_TRUE(hits_at(wrong::sphere_press_far_root(inside, unit_sphere<T>), T(1.5), 0));
  EXPECT_TRUE(misses(
      wrong::sphere_press_far_root<T>({vec<T>(0, 0, -2), vec<T>(0, 0, -1)}, unit_sphere<T>)));
}

TYPED_TEST(SphereKernelTest, BussSignErrorMissesEverySphereAhead) {
  using T = TypeParam;
  CaseGenerator generator(0x5EED0003);
  for (int i = 0; i < 1000; ++i) {
    const GeneratedCase<T> gen = generator.next<T>(/*inside=*/false);
    ASSERT_TRUE(sphere_buss(gen.ray, gen.sphere).hit) << describe(gen.ray, gen.sphere);
    ASSERT_TRUE(misses(wrong::sphere_buss_sign_error(gen.ray, gen.sphere)))
        << describe(gen.ray, gen.sphere);
  }
  const Ray<T> outside{vec<T>(0, 0, -2), vec<T>(0, 0, 1)};
  EXPECT_TRUE(misses(wrong::sphere_buss_sign_error(outside, unit_sphere<T>)));
}

// ---------------------------------------------------------------------------
// Bounds.

// The seed's Buss test as it was before Bounds (alpha > a), to show that the bounded
// form's alpha - a > t_min is the same decision at t_min = 0.
template <class T>
SphereHit<T> seed_buss(const Ray<T>& ray, const Sphere<T>& sphere) {
  const Vec3<T>& u = ray.direction;
  const Vec3<T> f = ray.origin - sphere.centre;
  const T uu = dot(u, u);
  const T alpha = -dot(f, u) / uu;
  const Vec3<T> l = f + alpha * u;
  const T b_sq = dot(l, l);
  const T r_sq = sphere.radius * sphere.radius;
  if (!(b_sq <= r_sq)) return {};
  const T a = std::sqrt((r_sq - b_sq) / uu);
  if (alpha > a) return finite_or_miss(SphereHit<T>{true, alpha - a});
  if (alpha + a > T(0)) return finite_or_miss(SphereHit<T>{true, alpha + a});
  return {};
}

// A ray and a sphere from RapidCheck: the origin within a few radii of a sphere at any
// of the scales 2^-20 .. 2^20, sometimes inside, sometimes exactly on its surface along
// an axis, the direction of any length; plus raw coordinates now and then.
template <class T>
rc::Gen<std::pair<Ray<T>, Sphere<T>>> ray_and_sphere() {
  return rc::gen::exec([] {
    const int e = *rc::gen::inRange(-20, 21);
    const T s = std::ldexp(T(1), e);
    const auto coord = [&](double lo, double hi) {
      return static_cast<T>(s * (lo + (hi - lo) * *rc::gen::inRange(0, 1 << 20) / double(1 << 20)));
    };
    const Sphere<T> sphere{{coord(-8, 8), coord(-8, 8), coord(-8, 8)}, coord(0.25, 2)};
    Vec3<T> o{coord(-4, 4), coord(-4, 4), coord(-4, 4)};
    if (*rc::gen::inRange(0, 4) == 0)
      o = sphere.centre + Vec3<T>{sphere.radius, T(0), T(0)};
    else
      o = sphere.centre + o;
    Vec3<T> u{coord(-1, 1), coord(-1, 1), coord(-1, 1)};
    if (*rc::gen::inRange(0, 8) == 0) u = (T(1) / s) * u;
    return std::pair{Ray<T>{o, u}, sphere};
  });
}

template <class T>
void bounded_default_is_plain() {
  const auto [ray, sphere] = *ray_and_sphere<T>();
  test::default_bounds_is_plain(sphere_variants, ray, sphere);
  RC_ASSERT(same_bits(sphere_buss(ray, sphere), seed_buss(ray, sphere)));
}

RAYROBUST_RC_PROP_FOR_SCALARS(SphereBounds, DefaultBoundsAreThePlainKernelBitForBit,
                              bounded_default_is_plain)

// t_min skips exactly the roots <= t_min: with t_min just below the kernel's root t1
// the kernel returns t1 itself; with t_min = t1 it returns a later root t2 > t1 (the far
// one) or nothing; with t_min = t2 nothing.
template <class T>
void t_min_skips_exactly_the_roots_at_or_below_it() {
  const auto [ray, sphere] = *ray_and_sphere<T>();
  RC_CLASSIFY(sphere_press(ray, sphere).hit, "press hits");
  for (const auto& v : sphere_variants) {
    const auto k = v.template bounded<T>();
    const auto h1 = k(ray, sphere, Bounds<T>{});
    if (!h1.hit) continue;
    const T below = std::nextafter(h1.t, T(0));
    RC_ASSERT(same_bits(k(ray, sphere, Bounds<T>{below, T(0)}), h1));
    const auto h2 = k(ray, sphere, Bounds<T>{h1.t, T(0)});
    if (!h2.hit) continue;
    RC_ASSERT(h2.t > h1.t);
    RC_ASSERT(!k(ray, sphere, Bounds<T>{h2.t, T(0)}).hit);
  }
}

RAYROBUST_RC_PROP_FOR_SCALARS(SphereBounds, TMinSkipsExactlyTheRootsAtOrBelowIt,
                              t_min_skips_exactly_the_roots_at_or_below_it)

// Exact: the roots of (0, 0, -2) + t (0, 0, 1) on the unit sphere are 1 and 3 in every
// kernel's arithmetic. A t_min past the entering root takes the leaving one (a ray
// spawned inside the sphere skips its spawn root), not a miss.
TYPED_TEST(SphereKernelTest, TMinPastTheNearRootTakesTheFarOne) {
  using T = TypeParam;
  const Ray<T> ray{vec<T>(0, 0, -2), vec<T>(0, 0, 1)};
  for (const auto& v : sphere_variants) {
    SCOPED_TRACE(std::string(v.name));
    const auto k = v.template bounded<T>();
    EXPECT_TRUE(hits_at(k(ray, unit_sphere<T>, Bounds<T>{T(0.5), T(0)}), T(1), 0));
    EXPECT_TRUE(hits_at(k(ray, unit_sphere<T>, Bounds<T>{T(1), T(0)}), T(3), 0));
    EXPECT_TRUE(hits_at(k(ray, unit_sphere<T>, Bounds<T>{T(2.5), T(0)}), T(3), 0));
    EXPECT_TRUE(misses(k(ray, unit_sphere<T>, Bounds<T>{T(3), T(0)})));
  }
}

}  // namespace
}  // namespace rayrobust::kernels
