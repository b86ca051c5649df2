// The Boost.Multiprecision sphere oracle on the hand cases of the contract's table
// (every expected decision, t, other root, bucket and string worked out by hand), on
// crafted rounding cases (ties in float and double, the double-rounding trap,
// subnormal and overflowing roots), and in properties: the root rounding is the nearest
// value by definition on random X, Z (checked against both neighbours with exact
// cpp_rational comparisons), and judge_sphere agrees with a plain cpp_rational reading
// of the contract.
#include "oracle/sphere_oracle_mp.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <bit>
#include <boost/multiprecision/cpp_int.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <tuple>

#include "oracle/mp_exact.hpp"
#include "tests/oracle/mp_test_support.hpp"
#include "tests/oracle/sphere_oracle_cases.hpp"

namespace {

using namespace rayrobust::oracle::mp_test;  // tests/oracle/mp_test_support.hpp
using rayrobust::geom::Sphere;
using rayrobust::oracle::SphereVerdict;

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr float inff = std::numeric_limits<float>::infinity();

SphereVerdict judge(V p, V u, V c = {0, 0, 0}, double r = 1, const Request& request = all) {
  return rayrobust::oracle::mp::judge_sphere(Ray<double>{p, u}, Sphere<double>{c, r}, request);
}

// Uniform over [lo, hi) at every RapidCheck size (gen::inRange narrows its range at
// small sizes, which would starve the far ends: large exponents, large offsets).
template <class T>
T uniform(T lo, T hi) {
  return *rc::gen::resize(rc::kNominalSize, rc::gen::inRange<T>(lo, hi));
}

// ---- the definition of correct rounding of X + s sqrt(Z) ---------------------------

// The sign of B + s sqrt(Z), Z >= 0, by squares.
int sign_sum(const Q& B, int s, const Q& Z) {
  const int bs = B.sign(), rs = Z == 0 ? 0 : s;
  if (rs == 0) return bs;
  if (bs == 0 || bs == rs) return rs;
  const Q B2 = B * B;
  return B2 > Z ? bs : (B2 < Z ? rs : 0);
}

// The sign of X + s sqrt(Z) - c.
int compare_root(const Q& X, int s, const Q& Z, const Q& c) { return sign_sum(X - c, s, Z); }

// Is r the value of T nearest v = X + s sqrt(Z), ties to the even encoding, IEEE
// overflow, the sign of v kept on zero? Checked against both neighbours of r: v must
// lie between the midpoints to them, and on a midpoint r must be even.
template <class T>
::testing::AssertionResult is_nearest(const Q& X, int s, const Q& Z, T r) {
  using L = std::numeric_limits<T>;
  const int sign = compare_root(X, s, Z, 0);
  if (sign == 0) {
    if (r == 0 && !std::signbit(r)) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "exact zero rounded to " << r;
  }
  if (sign < 0) return is_nearest<T>(-X, -s, Z, -r);
  if (std::isnan(r) || std::signbit(r)) return ::testing::AssertionFailure() << "sign: " << r;
  const Q top = pow2q(L::max_exponent);  // 2^(emax+1)
  const Q overflow = (Q(static_cast<double>(L::max())) + top) / 2;
  if (std::isinf(r)) {
    return compare_root(X, s, Z, overflow) >= 0
               ? ::testing::AssertionSuccess()
               : ::testing::AssertionFailure() << "overflowed below the threshold";
  }
  if (compare_root(X, s, Z, overflow) >= 0)
    return ::testing::AssertionFailure() << "should overflow, got " << r;
  const T down = std::nextafter(r, -L::infinity()), up = std::nextafter(r, L::infinity());
  const Q qr(static_cast<double>(r));
  const Q lo = (Q(static_cast<double>(down)) + qr) / 2;
  const Q hi = (qr + (std::isinf(up) ? top : Q(static_cast<double>(up)))) / 2;
  const int cl = compare_root(X, s, Z, lo), ch = compare_root(X, s, Z, hi);
  if (cl < 0 || ch > 0) return ::testing::AssertionFailure() << r << " is not the nearest";
  if ((cl == 0 || ch == 0) && (bits(r) & 1u) != 0)
    return ::testing::AssertionFailure() << r << " is a tie with an odd mantissa";
  return ::testing::AssertionSuccess();
}

// ---- the contract's table, by hand -----------------------------------------------------

// The table of tests/oracle/sphere_oracle_cases.hpp, shared with the primary's tests.
TEST(SphereOracleMp, HandCasesThroughBothRequests) {
  rayrobust::oracle::test::expect_sphere_cases(rayrobust::oracle::mp::judge_sphere);
}

TEST(SphereOracleMp, NoFilterEverDecides) {
  EXPECT_FALSE(judge({0, 0, -2}, {0, 0, 1}).filter_decided);
}

TEST(SphereOracleMp, OriginJustInsideHitsTheFarRoot) {
  // O = (1 - 2^-40)^2 - 1 = -(2^-39 - 2^-80) -> bucket -40; t = 2^-40.
  const auto v = judge({0, 0, 1 - p2(-40)}, {0, 0, 1});
  EXPECT_EQ(v.root, 2);
  EXPECT_EQ(v.t_double, p2(-40));
  EXPECT_EQ(v.t_float, 0x1p-40f);
  EXPECT_EQ(v.other_double, -2 + p2(-40));
  EXPECT_EQ(v.margin_bucket, -40);
}

TEST(SphereOracleMp, DiscriminantIsScaleFree) {
  // D = 1 - (d / r)^2 is scale-free: r = 5, d = 10, |u| = 3: D = -3, as in the table's
  // negative_discriminant case.
  const auto w = judge({0, 10, -8}, {0, 0, 3}, {0, 0, 0}, 5);
  EXPECT_EQ(w.decision, Decision::miss);
  EXPECT_EQ(w.margin_bucket, 1);
  EXPECT_EQ(w.margin, -3.0);
}

TEST(SphereOracleMp, OriginOnTheSurface) {
  // Leaving the unit sphere from (0, 0, -1): the other root is behind, -2.
  auto v = judge({0, 0, -1}, {0, 0, -1});
  EXPECT_EQ(v.boundary, BoundaryKind::origin);
  EXPECT_EQ(v.other_double, -2.0);
  EXPECT_EQ(v.x_exact, "-1");
  // A lattice point of the sphere of radius 5, aimed through the centre: a = 25,
  // h = -25, X = 1, Z = 1; roots 0 and 2.
  v = judge({3, 4, 0}, {-3, -4, 0}, {0, 0, 0}, 5);
  EXPECT_EQ(v.boundary, BoundaryKind::origin);
  EXPECT_EQ(v.other_double, 2.0);
  EXPECT_EQ(v.x_exact, "1");
  EXPECT_EQ(v.z_exact, "1");
  // ... and along the tangent plane: h = 0, both roots 0.
  v = judge({3, 4, 0}, {-4, 3, 7}, {0, 0, 0}, 5);
  EXPECT_EQ(v.boundary, BoundaryKind::origin);
  EXPECT_EQ(bits(v.other_double), bits(0.0));
  EXPECT_EQ(v.x_exact, "0");
  EXPECT_EQ(v.z_exact, "0");
}

TEST(SphereOracleMp, NegativeRadiusActsAsItsMagnitude) {
  // The contract reads r only through r^2 (and r == 0).
  const auto a = judge({0, 0.5, -2}, {0, 0, 1}, {0, 0, 0}, -1);
  const auto b = judge({0, 0.5, -2}, {0, 0, 1}, {0, 0, 0}, 1);
  EXPECT_EQ(a.decision, b.decision);
  EXPECT_EQ(a.margin_bucket, b.margin_bucket);
  EXPECT_EQ(bits(a.t_double), bits(b.t_double));
  EXPECT_EQ(a.z_exact, b.z_exact);
}

TEST(SphereOracleMp, IrrationalRootIsNearerThanBothNeighbours) {
  // (0, 1/2, -2) along +z: X = 2, Z = 3/4, t = 2 - sqrt(3)/2, other 2 + sqrt(3)/2.
  const auto v = judge({0, 0.5, -2}, {0, 0, 1});
  EXPECT_EQ(v.decision, Decision::hit);
  EXPECT_EQ(v.root, 1);
  EXPECT_EQ(v.x_exact, "2");
  EXPECT_EQ(v.z_exact, "3/4");
  // D = 3/4 -> -1; O = 13/4 -> 1; the bucket of min(D, O) is -1.
  EXPECT_EQ(v.margin_bucket, -1);
  EXPECT_EQ(v.margin, 0.75);
  const Q X = 2, Z = Q(3) / 4;
  EXPECT_TRUE(is_nearest<double>(X, -1, Z, v.t_double));
  EXPECT_TRUE(is_nearest<float>(X, -1, Z, v.t_float));
  EXPECT_TRUE(is_nearest<double>(X, +1, Z, v.other_double));
  EXPECT_TRUE(is_nearest<float>(X, +1, Z, v.other_float));
  // Strictly nearer than both neighbours (no tie is possible for an irrational root):
  // t - down > up - t etc. by the exact comparisons with the two midpoints.
  {
    const double t = v.t_double;
    const Q lo = (Q(std::nextafter(t, 0.0)) + Q(t)) / 2;
    const Q hi = (Q(t) + Q(std::nextafter(t, 4.0))) / 2;
    EXPECT_GT(compare_root(X, -1, Z, lo), 0);
    EXPECT_LT(compare_root(X, -1, Z, hi), 0);
  }
  // The values themselves: 2 - 0.8660254037844386... = 1.1339745962155614
  EXPECT_NEAR(v.t_double, 1.1339745962155614, 4e-16);
  EXPECT_EQ(v.t_float, 1.1339746f);
  // Scaling u by 2 halves every root exactly; the buckets are scale-free.
  const auto w = judge({0, 0.5, -2}, {0, 0, 2});
  EXPECT_EQ(w.t_double, v.t_double / 2);
  EXPECT_EQ(w.t_float, v.t_float / 2);
  EXPECT_EQ(w.margin_bucket, v.margin_bucket);
  EXPECT_EQ(w.x_exact, "1");
  EXPECT_EQ(w.z_exact, "3/16");
}

// ---- rounding: ties, traps, subnormals, overflow -------------------------------------

TEST(SphereOracleMp, FloatTieGoesToEven) {
  // Unit sphere from (0, 0, -(2 + 2^-24)): t = 1 + 2^-24 exactly, the midpoint of 1 and
  // 1 + 2^-23 -> 1 (even). Other root 3 + 2^-24: a quarter ulp of float -> 3.
  auto v = judge({0, 0, -(2 + p2(-24))}, {0, 0, 1});
  EXPECT_EQ(v.root, 1);
  EXPECT_EQ(v.t_double, 1 + p2(-24));
  EXPECT_EQ(v.t_float, 1.0f);
  EXPECT_EQ(v.other_double, 3 + p2(-24));
  EXPECT_EQ(v.other_float, 3.0f);
  // Through a nontrivial square root: r = 5, offset 3, sqrt(Z) = 4; t = 1 + 3 2^-24 is
  // the midpoint of 1 + 2^-23 (odd) and 1 + 2^-22 -> 1 + 2^-22.
  v = judge({0, 3, -(5 + 3 * p2(-24))}, {0, 0, 1}, {0, 0, 0}, 5);
  EXPECT_EQ(v.z_exact, "16");
  EXPECT_EQ(v.t_double, 1 + 3 * p2(-24));
  EXPECT_EQ(v.t_float, 1.0f + 0x1p-22f);
  // Far root 9 + 3 2^-24: ulp 2^-20, so 3 2^-24 is below half -> 9.
  EXPECT_EQ(v.other_float, 9.0f);
}

TEST(SphereOracleMp, DoubleTieGoesToEven) {
  // Centre 0, r = 2^-53, origin (0, 0, -(1 + 2^-52)): t = 1 + 2^-53 -> 1, and the far
  // root 1 + 3 2^-53 -> 1 + 2^-51.
  const auto v = judge({0, 0, -(1 + p2(-52))}, {0, 0, 1}, {0, 0, 0}, p2(-53));
  EXPECT_EQ(v.root, 1);
  EXPECT_EQ(v.t_double, 1.0);
  EXPECT_EQ(v.other_double, 1 + p2(-51));
  EXPECT_EQ(v.t_float, 1.0f);
}

TEST(SphereOracleMp, RoundsFloatDirectlyNotThroughDouble) {
  // Offset 2^-40 from the axis: sqrt(Z) = sqrt(1 - 2^-80) = 1 - 2^-81 - ..., so
  // t = 1 + 2^-24 + 2^-81 + ...: in double the float midpoint 1 + 2^-24 (which would go
  // to 1.0f), directly above it -> 1 + 2^-23.
  const auto v = judge({0, p2(-40), -(2 + p2(-24))}, {0, 0, 1});
  EXPECT_EQ(v.t_double, 1 + p2(-24));
  EXPECT_EQ(v.t_float, 1.0f + 0x1p-23f);
  EXPECT_TRUE(is_nearest<float>(2 + pow2q(-24), -1, 1 - pow2q(-80), v.t_float));
}

TEST(SphereOracleMp, SubnormalRoots) {
  const double q = std::numeric_limits<double>::denorm_min();
  // r = 1 - 2^-53, origin at -(1 + 2^-52): z0 - r = 3 2^-53; u = 2^1022 z: t = 1.5 q, a
  // tie -> 2q. Far root (2 + 2^-53) 2^-1022 = 2^-1021 + a quarter ulp -> 2^-1021.
  auto v = judge({0, 0, -(1 + p2(-52))}, {0, 0, p2(1022)}, {0, 0, 0}, 1 - p2(-53));
  EXPECT_EQ(v.root, 1);
  EXPECT_EQ(v.t_double, 2 * q);
  EXPECT_EQ(bits(v.t_float), bits(0.0f));
  EXPECT_EQ(v.other_double, p2(-1021));
  EXPECT_EQ(bits(v.other_float), bits(0.0f));
  // u = 2^97 z: t = 3 2^-150, 1.5 float quanta -> 2^-148; exact in double.
  v = judge({0, 0, -(1 + p2(-52))}, {0, 0, p2(97)}, {0, 0, 0}, 1 - p2(-53));
  EXPECT_EQ(v.t_float, 0x1p-148f);
  EXPECT_EQ(v.t_double, 3 * p2(-150));
  // An irrational subnormal root: (2 - sqrt(3)/2) 2^-1060 (lengths 2^-1000, u = 2^60 z).
  v = judge({0, p2(-1001), -p2(-999)}, {0, 0, p2(60)}, {0, 0, 0}, p2(-1000));
  EXPECT_EQ(v.root, 1);
  EXPECT_TRUE(is_nearest<double>(2 * pow2q(-1060), -1, Q(3) / 4 * pow2q(-2120), v.t_double));
  EXPECT_GT(v.t_double, 0.0);
  EXPECT_LT(v.t_double, std::numeric_limits<double>::min());
  EXPECT_EQ(bits(v.t_float), bits(0.0f));
  // A negative root underflowing keeps its sign: from the centre of a sphere of radius
  // q, the roots are -q and q; in float -0 and +0.
  v = judge({0, 0, 0}, {0, 0, 1}, {0, 0, 0}, q);
  EXPECT_EQ(v.root, 2);
  EXPECT_EQ(v.t_double, q);
  EXPECT_EQ(v.other_double, -q);
  EXPECT_EQ(bits(v.other_float), bits(-0.0f));
  EXPECT_EQ(bits(v.t_float), bits(0.0f));
}

TEST(SphereOracleMp, OverflowingRoots) {
  const double dmax = std::numeric_limits<double>::max();  // (2^53 - 1) 2^971
  // z0 = 2^924, u = 2^-100 z: t = (z0 - r) 2^100.
  // r = 2^870: t = (2^54 - 1) 2^970 = dmax + half an ulp, a tie; dmax is odd -> inf.
  auto v = judge({0, 0, -p2(924)}, {0, 0, p2(-100)}, {0, 0, 0}, p2(870));
  EXPECT_EQ(v.root, 1);
  EXPECT_EQ(v.t_double, inf);
  EXPECT_EQ(v.t_float, inff);
  EXPECT_EQ(v.other_double, inf);
  // r = 2^870 + 2^818: just below the tie -> dmax.
  v = judge({0, 0, -p2(924)}, {0, 0, p2(-100)}, {0, 0, 0}, p2(870) + p2(818));
  EXPECT_EQ(v.t_double, dmax);
  // r = 2^871: t = dmax exactly.
  v = judge({0, 0, -p2(924)}, {0, 0, p2(-100)}, {0, 0, 0}, p2(871));
  EXPECT_EQ(v.t_double, dmax);
  // The smallest direction: t = 2^1074.
  v = judge({0, 0, -2}, {0, 0, std::numeric_limits<double>::denorm_min()});
  EXPECT_EQ(v.t_double, inf);
  EXPECT_EQ(v.decision, Decision::hit);
  // Float: t = 2^128 - 2^103 = fmax + half an ulp (tie, odd) -> inf in float, exact in
  // double; t = 2^128 - 2^104 = fmax.
  v = judge({0, 0, -p2(128)}, {0, 0, 1}, {0, 0, 0}, p2(103));
  EXPECT_EQ(v.t_float, inff);
  EXPECT_EQ(v.t_double, p2(128) - p2(103));
  v = judge({0, 0, -p2(128)}, {0, 0, 1}, {0, 0, 0}, p2(104));
  EXPECT_EQ(v.t_float, std::numeric_limits<float>::max());
  // Inside, far root overflowing and the near one -inf.
  v = judge({0, 0, 0}, {0, 0, p2(-200)}, {0, 0, 0}, p2(900));
  EXPECT_EQ(v.root, 2);
  EXPECT_EQ(v.t_double, inf);
  EXPECT_EQ(v.other_double, -inf);
  EXPECT_EQ(v.other_float, -inff);
}

// ---- buckets by hand -----------------------------------------------------------------

TEST(SphereOracleMp, MarginBucketsByHand) {
  // Near tangency: d = 1 - 2^-30, D = 2^-29 - 2^-60 -> -30; O about 4 -> 1; min -30.
  auto v = judge({0, 1 - p2(-30), -2}, {0, 0, 1});
  EXPECT_EQ(v.decision, Decision::hit);
  EXPECT_EQ(v.margin_bucket, -30);
  EXPECT_EQ(v.margin, p2(-29) - p2(-60));
  // Just outside tangency: d = 1 + 2^-30, D = -(2^-29 + 2^-60) -> -29.
  v = judge({0, 1 + p2(-30), -2}, {0, 0, 1});
  EXPECT_EQ(v.decision, Decision::miss);
  EXPECT_EQ(v.margin_bucket, -29);
  EXPECT_EQ(v.margin, -(p2(-29) + p2(-60)));
  // r = 5, d = 3: D = 16/25 -> -1; O = (9 + 64 - 25) / 25 = 48/25 -> 0; min -1.
  v = judge({0, 3, -8}, {0, 0, 7}, {0, 0, 0}, 5);
  EXPECT_EQ(v.margin_bucket, -1);
  EXPECT_EQ(v.margin, 16.0 / 25.0);
  EXPECT_EQ(v.t_double, 4.0 / 7.0);  // (8 - 4) / 7
  // O the smaller: origin near the surface, (0, 0, -(1 + 2^-20)): O = 2^-19 + 2^-40 ->
  // -19; D = 1 -> 0.
  v = judge({0, 0, -(1 + p2(-20))}, {0, 0, 1});
  EXPECT_EQ(v.margin_bucket, -19);
  EXPECT_EQ(v.t_double, p2(-20));
  // O exactly a power of two: (0, 0, -sqrt(2)) is not a double; (0, 1, -1) with u = +z:
  // k = 1, O = 1 -> 0; h = -1, Q = 1 - 1 = 0: tangent (O is then not the margin).
  v = judge({0, 1, -1}, {0, 0, 1});
  EXPECT_EQ(v.boundary, BoundaryKind::tangent);
  EXPECT_EQ(v.margin_bucket, zero_margin_bucket);
  // Scale-free: everything times 2^-600 and u times 3 change no bucket.
  const double s = p2(-600);
  v = judge({0, 3 * s, -8 * s}, {0, 0, 21 * s}, {0, 0, 0}, 5 * s);
  EXPECT_EQ(v.margin_bucket, -1);
  EXPECT_EQ(v.margin, 16.0 / 25.0);
}

TEST(SphereOracleMp, FarSphere) {
  // Centre 1e15 along z, r = 1, from the origin: t = 1e15 - 1, other 1e15 + 1 (exact).
  const auto v = judge({0, 0, 0}, {0, 0, 1}, {0, 0, 1e15}, 1);
  EXPECT_EQ(v.root, 1);
  EXPECT_EQ(v.t_double, 1e15 - 1);
  EXPECT_EQ(v.other_double, 1e15 + 1);
  EXPECT_EQ(v.t_float, static_cast<float>(1e15));
  EXPECT_EQ(v.x_exact, "1000000000000000");
  EXPECT_EQ(v.z_exact, "1");
  // D = 1 -> 0; O = 1e30 - 1 -> 99.
  EXPECT_EQ(v.margin_bucket, 0);
}

TEST(SphereOracleMp, ExactStringsOnlyWhenAsked) {
  auto v = judge({0, 0.5, -2}, {0, 0, 1}, {0, 0, 0}, 1, Request{});
  EXPECT_EQ(v.x_exact, "");
  EXPECT_EQ(v.z_exact, "");
  EXPECT_FALSE(std::isnan(v.t_double));
  // Without t_double there is neither t_double nor other_double (NaN): the request's
  // scalars gate t and the other root alike.
  v = judge({0, 0.5, -2}, {0, 0, 1}, {0, 0, 0}, 1,
            Request{.t_double = false, .t_float = true, .exact_strings = false});
  EXPECT_TRUE(std::isnan(v.t_double));
  EXPECT_TRUE(std::isnan(v.other_double));
  EXPECT_FALSE(std::isnan(v.t_float));
  EXPECT_TRUE(is_nearest<float>(2, 1, Q(3) / 4, v.other_float));
  v = judge({0, 0.5, -2}, {0, 0, 1}, {0, 0, 0}, 1,
            Request{.t_double = false, .t_float = false, .exact_strings = false});
  EXPECT_TRUE(std::isnan(v.t_double));
  EXPECT_TRUE(std::isnan(v.t_float));
  EXPECT_TRUE(std::isnan(v.other_float));
  EXPECT_EQ(v.decision, Decision::hit);
  EXPECT_EQ(v.margin_bucket, -1);
}

TEST(SphereOracleMp, NonFiniteInputIsRejected) {
  const double bad[] = {inf, -inf, std::numeric_limits<double>::quiet_NaN()};
  for (double x : bad) {
    for (int field = 0; field < 10; ++field) {
      std::array<double, 10> c = {0, 0, -2, 0, 0, 1, 0, 0, 0, 1};
      c[field] = x;
      EXPECT_THROW(judge({c[0], c[1], c[2]}, {c[3], c[4], c[5]}, {c[6], c[7], c[8]}, c[9]),
                   std::invalid_argument);
    }
  }
}

// ---- properties: rounding by definition ---------------------------------------------

using rayrobust::oracle::mp::detail::BigInt;
using rayrobust::oracle::mp::detail::FixedInt;

// X = xn / xd and Z = zn / zd as (A + s sqrt W) / a:
// X + s sqrt(Z) = (xn zd + s sqrt(zn zd xd^2)) / (xd zd).
template <class T, class Int = BigInt>
T round_via_detail(const Q& X, int s, const Q& Z) {
  const I xn = numerator(X), xd = denominator(X), zn = numerator(Z), zd = denominator(Z);
  return rayrobust::oracle::mp::detail::round_root<T>(Int(xn * zd), s, Int(zn * zd * xd * xd),
                                                      Int(xd * zd));
}

// A random rational m / d 2^j.
Q random_rational(int jlo, int jhi) {
  const auto m = uniform<std::int64_t>(-(std::int64_t{1} << 62), std::int64_t{1} << 62);
  const auto d =
      *rc::gen::element(0, 1) ? std::int64_t{1} : uniform<std::int64_t>(1, std::int64_t{1} << 40);
  return Q(m) / Q(d) * pow2q(uniform(jlo, jhi));
}

// A midpoint between two consecutive values of T (normal or subnormal), positive.
template <class T>
Q random_midpoint() {
  using L = std::numeric_limits<T>;
  const auto k = uniform<std::int64_t>(0, std::int64_t{1} << L::digits);
  const int q = uniform(L::min_exponent - L::digits, L::max_exponent - L::digits + 1);
  return (Q(2 * k + 1)) * pow2q(q - 1);
}

RC_GTEST_PROP(SphereOracleMpProperty, RootRoundingIsTheNearestByDefinition, ()) {
  const int s = *rc::gen::element(-1, 1);
  Q X, Z;
  switch (uniform(0, 5)) {
    case 0:  // general, over the whole range (and past it)
      X = random_rational(-1150, 1030);
      Z = abs(random_rational(-2300, 2060));
      break;
    case 1:  // comparable magnitudes: cancellation in X - sqrt(Z) or X + sqrt(Z)
    {
      X = random_rational(-200, 200);
      const Q rel = random_rational(-230, -70);  // |rel| < 2^-8
      Z = X * X * (1 + rel);
      if (Z < 0) Z = -Z;
      break;
    }
    case 2:  // exact midpoints of float or double, through a rational square root
    case 3: {
      const Q m =
          *rc::gen::element(0, 1) == 0 ? random_midpoint<float>() : random_midpoint<double>();
      const Q root = abs(random_rational(-1100, 1000));
      Z = root * root;
      X = m - s * root;
      if (*rc::gen::element(0, 1) == 1) X = -X - 2 * s * root;  // v = -m
      if (uniform(0, 3) == 0) {                                 // nudge off the midpoint
        const Q tiny = random_rational(-1400, -1000);
        if (*rc::gen::element(0, 1) == 0)
          X += tiny;
        else
          Z += abs(tiny);
      }
      break;
    }
    default:  // small integers and halves: exact roots, zero, ties
      X = Q(uniform(-8, 9)) / 2;
      Z = Q(uniform(0, 65)) / 4;
      break;
  }
  const double d = round_via_detail<double>(X, s, Z);
  const float f = round_via_detail<float>(X, s, Z);
  RC_ASSERT(is_nearest<double>(X, s, Z, d));
  RC_ASSERT(is_nearest<float>(X, s, Z, f));
  // The fixed-width integers give the same bits when the operands are small enough.
  const I xn = numerator(X), xd = denominator(X), zn = numerator(Z), zd = denominator(Z);
  const auto width = std::max({msb(abs(xn) + 1), msb(xd), msb(zn + 1), msb(zd)});
  if (width < 30) {
    RC_ASSERT(bits(round_via_detail<double, FixedInt>(X, s, Z)) == bits(d));
    RC_ASSERT(bits(round_via_detail<float, FixedInt>(X, s, Z)) == bits(f));
  }
}

// ---- properties: a plain cpp_rational reading of the contract -----------------------

struct Reference {
  Decision decision = Decision::miss;
  BoundaryKind boundary = BoundaryKind::none;
  int root = 0;
  std::optional<Q> margin;             // signed, when not zero
  std::optional<std::pair<Q, int>> t;  // X + s sqrt(Z) as (0, s) offsets below
  std::optional<std::pair<Q, int>> other;
  std::optional<Q> X, Z;
};

// Root values are X + s sqrt(Z) with s in {-1, +1}, or plain rationals (s = 0).
Reference reference_judge(const V& p, const V& u, const V& c, double r) {
  Reference ref;
  const Q3 f{Q(p.x) - Q(c.x), Q(p.y) - Q(c.y), Q(p.z) - Q(c.z)}, uq = q3(u);
  const Q r2 = Q(r) * Q(r);
  const Q a = dot(uq, uq);
  if (r == 0 || a == 0) {
    ref.decision = Decision::boundary;
    ref.boundary = BoundaryKind::degenerate;
    return ref;
  }
  const Q h = dot(uq, f), k = dot(f, f) - r2;
  const Q X = -h / a, Z = (h * h - a * k) / (a * a);
  const Q D = (h * h - a * k) / (a * r2), O = k / r2;
  if (D < 0) {
    ref.margin = -abs(D);
    return ref;
  }
  ref.X = X;
  ref.Z = Z;
  if (O == 0) {
    ref.decision = Decision::boundary;
    ref.boundary = BoundaryKind::origin;
    ref.t = {Q(0), 0};
    ref.other = {2 * X, 0};
  } else if (D == 0 && h < 0) {
    ref.decision = Decision::boundary;
    ref.boundary = BoundaryKind::tangent;
    ref.t = ref.other = {X, 0};
  } else if (D == 0) {
    ref.margin = -abs(O);
    ref.other = {X, 0};
  } else if (O < 0) {
    ref.decision = Decision::hit;
    ref.root = 2;
    ref.margin = abs(O);
    ref.t = {X, +1};
    ref.other = {X, -1};
  } else if (h < 0) {
    ref.decision = Decision::hit;
    ref.root = 1;
    ref.margin = std::min(D, O);
    ref.t = {X, -1};
    ref.other = {X, +1};
  } else {
    ref.margin = -O;
    ref.other = {X, +1};
  }
  return ref;
}

// Coordinates: small grids (exact tangency, origins on the surface), random doubles
// over a modest spread.
rc::Gen<double> coordinate_sized(int style) {
  switch (style) {
    case 0: return rc::gen::map(rc::gen::inRange(-5, 6), [](int k) { return double(k); });
    case 1: return rc::gen::map(rc::gen::inRange(-40, 41), [](int k) { return k / 8.0; });
    default:
      return rc::gen::map(rc::gen::tuple(rc::gen::inRange<std::int64_t>(
                                             -(std::int64_t{1} << 53) + 1, std::int64_t{1} << 53),
                                         rc::gen::inRange(-60, 4)),
                          [](const std::tuple<std::int64_t, int>& t) {
                            return std::ldexp(static_cast<double>(std::get<0>(t)), std::get<1>(t));
                          });
  }
}

rc::Gen<double> coordinate(int style) {
  return rc::gen::resize(rc::kNominalSize, coordinate_sized(style));
}

V scaled(const V& x, int k) { return {std::ldexp(x.x, k), std::ldexp(x.y, k), std::ldexp(x.z, k)}; }

RC_GTEST_PROP(SphereOracleMpProperty, AgreesWithAPlainRationalReading, ()) {
  const auto gen = coordinate(uniform(0, 3));
  auto vec = [&] { return V{*gen, *gen, *gen}; };
  V p = vec(), u = vec(), c = vec();
  double r = *gen;
  const auto small =
      rc::gen::map(rc::gen::element(-4, -3, -2, -1, 0, 1, 2, 3, 4), [](int k) { return k / 4.0; });
  auto offset = [&] { return r * V{*small, *small, *small}; };  // within about r
  const int kind = *rc::gen::weightedElement<int>({{2, 0}, {1, 1}, {3, 2}, {2, 3}, {2, 4}});
  switch (kind) {
    case 0:  // tangent to an axis-aligned ray: offset exactly r from the centre
      u = {0, 0, *gen};
      p = {c.x + *rc::gen::element(r, -r), c.y, *gen};
      break;
    case 1:  // the origin on the surface at a lattice point (3, 4, 0) r = 5 (scaled)
    {
      const double m = *rc::gen::element(1.0, 0.5, 3.0, 1.0 / 1024);
      p = V{c.x + 3 * m, c.y + *rc::gen::element(4.0, -4.0) * m, c.z};
      r = 5 * m;
      break;
    }
    case 2:  // aimed near the centre (hits, some tangents and misses), or away from it
      u = *rc::gen::element(1.0, 1.0, -1.0) * ((c + offset()) - p);
      break;
    case 3:  // the origin inside (or on) the sphere
      p = c + offset();
      break;
    default:  // raw (mostly misses)
      break;
  }
  // Scaling u apart widens the integers past the fixed-width path.
  u = scaled(u, *rc::gen::element(0, 0, 0, 300, -300));
  const auto v = rayrobust::oracle::mp::judge_sphere(Ray<double>{p, u}, Sphere<double>{c, r}, all);
  const Reference ref = reference_judge(p, u, c, r);
  RC_TAG(kind, static_cast<int>(ref.decision), static_cast<int>(ref.boundary), ref.root);
  RC_ASSERT(v.decision == ref.decision);
  RC_ASSERT(v.boundary == ref.boundary);
  RC_ASSERT(v.root == ref.root);
  RC_ASSERT(!v.filter_decided);
  if (ref.margin) {
    const long B = v.margin_bucket;
    RC_ASSERT(v.margin_bucket != zero_margin_bucket);
    RC_ASSERT(pow2q(B) <= abs(*ref.margin));
    RC_ASSERT(abs(*ref.margin) < pow2q(B + 1));
    RC_ASSERT((v.margin > 0) == (*ref.margin > 0));
  } else {
    RC_ASSERT(v.margin_bucket == zero_margin_bucket);
    RC_ASSERT(v.margin == 0.0);
  }
  auto check = [](const std::optional<std::pair<Q, int>>& x, const std::optional<Q>& Z, double d,
                  float f) {
    if (!x) {
      RC_ASSERT(std::isnan(d));
      RC_ASSERT(std::isnan(f));
      return;
    }
    const Q z = x->second == 0 ? Q(0) : *Z;
    const int s = x->second == 0 ? 1 : x->second;
    RC_ASSERT(is_nearest<double>(x->first, s, z, d));
    RC_ASSERT(is_nearest<float>(x->first, s, z, f));
  };
  check(ref.t, ref.Z, v.t_double, v.t_float);
  check(ref.other, ref.Z, v.other_double, v.other_float);
  RC_ASSERT(v.x_exact == (ref.X ? qstr(*ref.X) : std::string()));
  RC_ASSERT(v.z_exact == (ref.Z ? qstr(*ref.Z) : std::string()));
}

}  // namespace
