// The sampling module's contracts (src/rayrobust/verify/sample/sample.hpp, and the class
// recipes of classes.hpp): what each function returns, and the draws it makes, since the
// campaign's cases are defined by them: a function that drew once more would renumber
// every case after it.
#include "rayrobust/verify/sample/sample.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "rayrobust/verify/sample/classes.hpp"

namespace rv = rayrobust::verify;
namespace rs = rayrobust::verify::sample;
using rs::V;

namespace {

rv::CounterRng any_rng() { return {*rc::gen::arbitrary<std::uint64_t>(), "test", "sample", 0}; }

double length(const V& v) { return std::sqrt(dot(v, v)); }

// The draws a function made: how far `used` has gone past `fresh`, which started equal.
int draws_between(rv::CounterRng fresh, rv::CounterRng used) {
  const auto target = used.next();
  for (int k = 0; k < 100000; ++k)
    if (fresh.next() == target) return k;
  return -1;
}

// Unit within a few rounding errors of the normalisation.
constexpr double unit_tolerance = 8 * 0x1p-53;

}  // namespace

RC_GTEST_PROP(Sample, InCubeIsThreeUniformDraws, ()) {
  auto rng = any_rng();
  auto ref = rng;
  const V v = rs::in_cube(rng);
  RC_ASSERT(v.x == ref.uniform(-1, 1));
  RC_ASSERT(v.y == ref.uniform(-1, 1));
  RC_ASSERT(v.z == ref.uniform(-1, 1));
  RC_ASSERT(draws_between(ref, rng) == 0);
}

RC_GTEST_PROP(Sample, UnitVectorHasUnitLengthAndDrawsWholeCubePoints, ()) {
  auto rng = any_rng();
  const auto before = rng;
  const V v = rs::unit_vector(rng);
  RC_ASSERT(std::abs(length(v) - 1) <= unit_tolerance);
  RC_ASSERT(draws_between(before, rng) % 3 == 0);
}

RC_GTEST_PROP(Sample, HemisphereStaysWithinItsCone, ()) {
  auto rng = any_rng();
  const V n = rs::unit_vector(rng);
  const double min_cos = *rc::gen::element(0.0, 0.3, 0.9);
  const V w = rs::hemisphere(rng, n, min_cos, 256);
  RC_ASSERT(dot(w, n) >= min_cos);
  RC_ASSERT(std::abs(length(w) - 1) <= unit_tolerance);
}

// The tries are the caller's (the triangle's secondary rays draw 256, the sphere's 1024):
// an empty cone makes every try fail, and each try is one unit_vector.
TEST(Sample, HemisphereTriesExactlyAsOftenAsAsked) {
  const V n{0, 0, 1};
  for (const int tries : {1, 256, 1024}) {
    rv::CounterRng rng(1, "test", "hemisphere", 0), ref = rng;
    EXPECT_EQ(rs::hemisphere(rng, n, 1.5, tries), n);
    for (int k = 0; k < tries; ++k) rs::unit_vector(ref);
    EXPECT_EQ(rng.next(), ref.next()) << tries;
  }
}

RC_GTEST_PROP(Sample, PerpendicularIsAUnitNormalOfU, ()) {
  auto rng = any_rng();
  const V u = rs::unit_vector(rng);
  const V w = rs::perpendicular(rng, u);
  RC_ASSERT(std::abs(dot(w, u)) <= 1e-15);
  RC_ASSERT(std::abs(length(w) - 1) <= unit_tolerance);
}

RC_GTEST_PROP(Sample, RandomFrameIsOrthonormalAndRightHanded, ()) {
  auto rng = any_rng();
  const auto before = rng;
  const auto f = rs::random_frame(rng);
  for (int i = 0; i < 3; ++i) {
    RC_ASSERT(std::abs(length(f[i]) - 1) <= unit_tolerance);
    RC_ASSERT(std::abs(dot(f[i], f[(i + 1) % 3])) <= 1e-15);
  }
  RC_ASSERT(length(cross(f[0], f[1]) - f[2]) <= 1e-15);
  // Two unit_vectors, each a whole number of cube points.
  RC_ASSERT(draws_between(before, rng) % 3 == 0);
  // in_frame is the linear combination of the frame's axes.
  const V p = rs::in_frame(f, 2, -3, 0.5);
  RC_ASSERT(std::abs(dot(p, f[0]) - 2) <= 1e-14);
  RC_ASSERT(std::abs(dot(p, f[1]) + 3) <= 1e-14);
  RC_ASSERT(std::abs(dot(p, f[2]) - 0.5) <= 1e-14);
}

RC_GTEST_PROP(Sample, SpeedIsAPowerOfTwoWithinTheWidestExponent, ()) {
  auto rng = any_rng();
  const double s = rs::speed(rng);
  int e = 0;
  RC_ASSERT(std::frexp(s, &e) == 0.5);
  RC_ASSERT(s >= std::ldexp(1.0, -rs::widest_speed_exponent) &&
            s <= std::ldexp(1.0, rs::widest_speed_exponent));
}

// Three speeds in four are 2^-3 .. 2^3; one in four is 2^-40 .. 2^40, of which 74 of 81
// exponents lie outside [-3, 3]: a share of 0.25 * 74 / 81 = 0.228 beyond, within 5
// standard deviations (0.033 over 4000 draws).
TEST(Sample, OneSpeedInFourIsDrawnFromTheWideRange) {
  constexpr int draws = 4000;
  int beyond = 0, smallest = 0, largest = 0;
  for (int i = 0; i < draws; ++i) {
    rv::CounterRng rng(1, "sample_test/speed", "", static_cast<std::uint64_t>(i));
    int e = 0;
    std::frexp(rs::speed(rng), &e);
    beyond += (e - 1 < -3 || e - 1 > 3);
    smallest = std::min(smallest, e - 1);
    largest = std::max(largest, e - 1);
  }
  EXPECT_NEAR(double(beyond) / draws, 0.25 * 74 / 81, 0.033);
  EXPECT_LE(smallest, -35);
  EXPECT_GE(largest, 35);
}

// An axis symmetry permutes the axes and flips signs, exactly: lengths, and dot products
// of dyadic vectors, are kept bit for bit. It draws one integer and three signs.
RC_GTEST_PROP(Sample, AxisSymmetryIsExact, ()) {
  auto rng = any_rng();
  auto ref = rng;
  const auto sym = rs::axis_symmetry(rng);
  ref.integer(0, 5);
  const V signs{ref.sign(), ref.sign(), ref.sign()};
  RC_ASSERT(signs == sym.sign);
  RC_ASSERT(draws_between(ref, rng) == 0);
  auto perm = sym.perm;
  std::sort(perm.begin(), perm.end());
  RC_ASSERT(perm == (std::array<std::size_t, 3>{0, 1, 2}));
  const V a{std::ldexp(3, *rc::gen::inRange(-20, 20)), -5, 0.75};
  const V b{7, std::ldexp(-1, *rc::gen::inRange(-20, 20)), 0.125};
  RC_ASSERT(dot(sym(a), sym(b)) == dot(a, b));
  for (int i = 0; i < 3; ++i) RC_ASSERT(sym(a)[i] == sym.sign[i] * a[sym.perm[i]]);
}

// The knife-edge offsets: 2^m (odd / 16), exactly representable in float.
RC_GTEST_PROP(Sample, KnifeEdgeOffsetIsAShortDyadic, ()) {
  auto rng = any_rng();
  const double x = rs::knife_edge_offset(rng);
  RC_ASSERT(static_cast<double>(static_cast<float>(x)) == x);
  RC_ASSERT(x >= std::ldexp(1, -64) && x <= 15.0 / 16);
  int e = 0;
  const double mantissa = std::frexp(x, &e) * 16;  // odd / 16 has at most 4 bits
  RC_ASSERT(mantissa == std::floor(mantissa));
  RC_CLASSIFY(x < 0x1p-24, "below float's epsilon");
}

// Pinned values: the first draws of seed 1. The campaign's cases depend on every one of
// them, so a change here renumbers cases (and must be deliberate).
TEST(Sample, FirstDrawsOfSeedOneArePinned) {
  rv::CounterRng rng(1, "test", "pinned", 0);
  const V u = rs::unit_vector(rng);
  const V h = rs::hemisphere(rng, u, 0.3, 256);
  const V p = rs::perpendicular(rng, u);
  const double k = rs::knife_edge_offset(rng);
  const auto sym = rs::axis_symmetry(rng);
  const double s = rs::speed(rng);
  const std::uint64_t after = rng.next();
  EXPECT_EQ(u, (V{-0x1.aac36c6c466b5p-3, 0x1.4145534b39b52p-1, -0x1.801e0a657eb26p-1}));
  EXPECT_EQ(h, (V{0x1.5df707db5a37dp-1, 0x1.a22df81c45ca1p-4, -0x1.720c7e4466573p-1}));
  EXPECT_EQ(p, (V{-0x1.951dab9ab41c1p-2, -0x1.82dcb9492dce4p-1, -0x1.0b4e0e6666ba6p-1}));
  EXPECT_EQ(k, 0x1.4p-9);
  EXPECT_EQ(sym(V{1, 2, 3}), (V{-2, 1, 3}));
  EXPECT_EQ(s, 2.0);  // one chance, then one integer (issue 11: speeds up to 2^+-40)
  EXPECT_EQ(after, 13906419101399725261ull);
}

// towards: the direction aim - origin times one speed; towards_or_away then reverses it
// on one chance(0.1), and draws nothing else.
RC_GTEST_PROP(Sample, TowardsDrawsASpeedAndTowardsOrAwayOneChanceMore, ()) {
  auto rng = any_rng();
  const V origin = rs::in_cube(rng), aim = rs::in_cube(rng);
  auto ref = rng;
  const auto ray = rs::towards(rng, origin, aim);
  RC_ASSERT(ray.origin == origin);
  RC_ASSERT(ray.direction == rs::speed(ref) * (aim - origin));
  RC_ASSERT(draws_between(ref, rng) == 0);
  const auto either = rs::towards_or_away(rng, origin, aim);
  const V forward = rs::speed(ref) * (aim - origin);
  RC_ASSERT(either.direction == (ref.chance(0.1) ? -forward : forward));
  RC_ASSERT(draws_between(ref, rng) == 0);
}

// ldexp scales by a power of two exactly (and back), a ray's origin and direction alike;
// an axis symmetry maps a ray's origin and direction.
RC_GTEST_PROP(Sample, LdexpAndSymmetryOfARayActOnBothItsVectors, ()) {
  auto rng = any_rng();
  const rayrobust::geom::Ray<double> ray{rs::in_cube(rng), rs::in_cube(rng)};
  const int e = *rc::gen::inRange(-100, 101);
  const auto scaled = rs::ldexp(ray, e);
  for (std::size_t i = 0; i < 3; ++i) {
    RC_ASSERT(scaled.origin[i] == std::ldexp(ray.origin[i], e));
    RC_ASSERT(scaled.direction[i] == std::ldexp(ray.direction[i], e));
  }
  RC_ASSERT(rs::ldexp(scaled, -e) == ray);
  const auto sym = rs::axis_symmetry(rng);
  RC_ASSERT(sym(ray) == (rayrobust::geom::Ray<double>{sym(ray.origin), sym(ray.direction)}));
}

namespace {

std::uint64_t first_draw(rv::CounterRng& rng) { return rng.next(); }
std::uint64_t index_then_draw(rv::CounterRng& rng, std::uint64_t index) {
  return index * 1000 + rng.next() % 1000;
}
constexpr std::array<rs::ClassGenerator<std::uint64_t>, 2> test_classes{{
    {"first", rs::any_index<first_draw>},
    {"indexed", index_then_draw},
}};

}  // namespace

// generate_class runs the named class's generator on the rng of (seed, family, class,
// index), and the index reaches the generators that read it.
RC_GTEST_PROP(Sample, GenerateClassKeysTheRngBySeedFamilyClassAndIndex, ()) {
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const auto index = *rc::gen::inRange<std::uint64_t>(0, 1000000);
  RC_ASSERT(rs::generate_class(test_classes, "kind", seed, "family", "first", index) ==
            rv::CounterRng(seed, "family", "first", index).next());
  RC_ASSERT(rs::generate_class(test_classes, "kind", seed, "family", "indexed", index) ==
            index * 1000 + rv::CounterRng(seed, "family", "indexed", index).next() % 1000);
}

TEST(Sample, GenerateClassRejectsAnUnknownClassByItsKind) {
  try {
    rs::generate_class(test_classes, "plane", 1, "line_plane", "nosuch", 0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "unknown plane class: nosuch");
  }
}

// far_origin: one unit_vector times 10^(1 + index mod 8) sizes.
RC_GTEST_PROP(Sample, FarOriginOffsetIsAUnitVectorAtTheCasesDecade, ()) {
  auto rng = any_rng();
  auto ref = rng;
  const double size = std::exp2(*rc::gen::inRange(-3, 4));
  const auto index = *rc::gen::inRange<std::uint64_t>(0, 100);
  const V offset = rs::far_origin_offset(rng, size, index);
  RC_ASSERT(offset == (std::pow(10.0, 1 + double(index % 8)) * size) * rs::unit_vector(ref));
  RC_ASSERT(draws_between(ref, rng) == 0);
  const V centre = rs::in_cube(rng);
  ref = rng;
  RC_ASSERT(rs::far_origin_point(rng, centre, size, index) ==
            centre + rs::far_origin_offset(ref, size, index));
}

// extreme_scale's exponent: one chance (subnormal), then one integer; in the subnormal
// range of T (from 4 binades above its lowest subnormal to its smallest normal) or in
// -60 .. 60.
template <class T>
void check_extreme_exponent(rv::CounterRng rng) {
  auto ref = rng;
  const auto [subnormal, e] = rs::extreme_exponent<T>(rng);
  RC_ASSERT(subnormal == ref.chance(0.1));
  ref.next();
  RC_ASSERT(draws_between(ref, rng) == 0);
  constexpr int min_exponent = std::numeric_limits<T>::min_exponent;
  if (subnormal) {
    RC_ASSERT(e >= min_exponent - std::numeric_limits<T>::digits + 4 && e <= min_exponent);
  } else {
    RC_ASSERT(e >= -60 && e <= 60);
  }
  RC_CLASSIFY(subnormal, "subnormal");
}
RC_GTEST_PROP(Sample, ExtremeExponentIsOneChanceThenOneInteger, ()) {
  check_extreme_exponent<float>(any_rng());
  check_extreme_exponent<double>(any_rng());
}

// near_overflow's exponent: two integers, the degree k in 1 .. 3 and j (1 .. 16 for k = 1,
// -4 .. 16 otherwise); a degree-k product of coordinates of the case's magnitude then
// lands at 2^(max - j) within k binades: k (e + magnitude) in max - j - (k - 1) .. max - j.
template <class T>
void check_near_overflow_exponent(rv::CounterRng rng) {
  auto ref = rng;
  const int magnitude = *rc::gen::inRange(-8, 9);
  const int e = rs::near_overflow_exponent<T>(rng, magnitude);
  const int k = static_cast<int>(ref.integer(1, 3));
  const int j = static_cast<int>(ref.integer(k == 1 ? 1 : -4, 16));
  RC_ASSERT(draws_between(ref, rng) == 0);
  RC_ASSERT(k >= 1 && k <= 3 && j >= (k == 1 ? 1 : -4) && j <= 16);
  constexpr int max_exponent = std::numeric_limits<T>::max_exponent;
  const int product = k * (e + magnitude);
  RC_ASSERT(product <= max_exponent - j && product >= max_exponent - j - (k - 1));
  RC_CLASSIFY(k == 1, "coordinates");
  RC_CLASSIFY(k == 3, "cubes");
}
RC_GTEST_PROP(Sample, NearOverflowExponentIsTwoIntegers, ()) {
  check_near_overflow_exponent<float>(any_rng());
  check_near_overflow_exponent<double>(any_rng());
}
