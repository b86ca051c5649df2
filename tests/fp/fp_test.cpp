// Tests for rayrobust/fp/fp.hpp.
//
// - next_up, next_down, ordered and ulp_distance(x, next_up(x)) == 1: on every one of the
//   2^32 float bit patterns, against the neighbours and order read off the IEEE-754
//   encoding (itself checked against std::nextafter and the hardware's comparison);
//   step_ulps and ulp_distance in general on the subnormals, both ends of every binade and
//   random patterns; the same properties on double neighbours, specials and random bits.
// - two_sum, split, two_prod, exact_sum and difference_of_products_exact: the error-free
//   property checked with exact integer arithmetic on the significands (__int128), not by
//   another floating-point computation that could share the error.
// - gamma(n): equal to n u / (1 - n u) with u = epsilon / 2, and re-derived as the correctly
//   rounded value of the rational n / (2^p - n).
#include "rayrobust/fp/fp.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>

#include "support/test_support.hpp"

namespace rayrobust::fp {
namespace {

__extension__ typedef __int128 Int128;
__extension__ typedef unsigned __int128 UInt128;

template <class T>
using Limits = std::numeric_limits<T>;

template <Scalar T>
constexpr int digits = Limits<T>::digits;  // p: significand bits, hidden bit included

using test::hex;

// SplitMix64 (Steele, Lea, Flood, "Fast splittable pseudorandom number generators",
// OOPSLA 2014): a fixed seed per test, so every failure replays.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t operator()() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  int uniform_int(int lo, int hi) {
    return lo + static_cast<int>((*this)() % static_cast<std::uint64_t>(hi - lo + 1));
  }

 private:
  std::uint64_t state_;
};

// A random T with |x| in [2^e, 2^(e+1)), e uniform in [lo, hi], and a random sign. Half of
// the significands are structured (short, all ones, a single low bit) so that ties, exact
// results and carries into the next binade occur often.
template <Scalar T>
T random_scalar(SplitMix64& rng, int lo, int hi) {
  constexpr int p = digits<T>;
  constexpr std::uint64_t top = std::uint64_t(1) << (p - 1);
  std::uint64_t m = (rng() >> (64 - p)) | top;
  switch (rng() % 8) {
    case 0:  // short significand: only the leading few bits may be set
      m &= ~((std::uint64_t(1) << rng.uniform_int(1, p - 1)) - 1);
      break;
    case 1:  // all ones
      m = (top << 1) - 1;
      break;
    case 2:  // 1 + one low bit
      m = top | (std::uint64_t(1) << rng.uniform_int(0, p - 2));
      break;
    default: break;
  }
  const T x = std::ldexp(static_cast<T>(m), rng.uniform_int(lo, hi) - (p - 1));
  return (rng() & 1) ? -x : x;
}

template <Scalar T>
T random_bits(SplitMix64& rng) {
  return std::bit_cast<T>(static_cast<Bits<T>>(rng()));
}

// ---------------------------------------------------------------------------
// Exact arithmetic on significands: x = odd * 2^exponent with odd an odd integer (or 0).

struct Dyadic {
  Int128 odd;
  int exponent;
};

constexpr int zero_exponent = INT_MAX / 4;  // zero has no lowest bit: it never sets the base

template <Scalar T>
Dyadic to_dyadic(T x) {
  if (x == T(0)) return {0, zero_exponent};
  int e = 0;
  const T fraction = std::frexp(x, &e);
  Int128 m = static_cast<Int128>(std::ldexp(fraction, digits<T>));
  e -= digits<T>;
  while (m % 2 == 0) {
    m /= 2;
    ++e;
  }
  return {m, e};
}

Dyadic times(Dyadic a, Dyadic b) {
  if (a.odd == 0 || b.odd == 0) return {0, zero_exponent};
  return {a.odd * b.odd, a.exponent + b.exponent};
}

int bit_length(Int128 v) {
  UInt128 magnitude = v < 0 ? -static_cast<UInt128>(v) : static_cast<UInt128>(v);
  int n = 0;
  for (; magnitude != 0; magnitude >>= 1) ++n;
  return n;
}

int lowest_exponent(std::initializer_list<Dyadic> terms) {
  int base = zero_exponent;
  for (const Dyadic& d : terms) base = std::min(base, d.exponent);
  return base;
}

// d / 2^base as an integer. The generators keep every case within 125 bits; a case that
// is not is a defect of the test and fails loudly.
Int128 scaled(Dyadic d, int base) {
  if (d.odd == 0) return 0;
  const int shift = d.exponent - base;
  if (shift < 0 || bit_length(d.odd) + shift > 125) {
    ADD_FAILURE() << "case outside the exact __int128 range (shift " << shift << ")";
    return 0;
  }
  return d.odd * (Int128(1) << shift);
}

Int128 scaled_sum(std::initializer_list<Dyadic> terms, int base) {
  Int128 sum = 0;
  for (const Dyadic& d : terms) sum += scaled(d, base);
  return sum;
}

bool exactly_equal(std::initializer_list<Dyadic> lhs, std::initializer_list<Dyadic> rhs) {
  const int base = std::min(lowest_exponent(lhs), lowest_exponent(rhs));
  return scaled_sum(lhs, base) == scaled_sum(rhs, base);
}

int sign_of(Int128 v) { return (v > 0) - (v < 0); }

template <Scalar T>
int sign_of(T x) {
  return (x > T(0)) - (x < T(0));
}

// The exact sign of a*b - c*d for any finite inputs: compare the two exact products by the
// position of their leading bit, then by their aligned significands.
template <Scalar T>
int exact_sign_of_difference_of_products(T a, T b, T c, T d) {
  const Dyadic ab = times(to_dyadic(a), to_dyadic(b));
  const Dyadic cd = times(to_dyadic(c), to_dyadic(d));
  const int s_ab = sign_of(ab.odd), s_cd = sign_of(cd.odd);
  if (s_ab != s_cd) return s_ab > s_cd ? 1 : -1;  // includes the cases with a zero product
  if (s_ab == 0) return 0;
  Int128 m_ab = ab.odd < 0 ? -ab.odd : ab.odd, m_cd = cd.odd < 0 ? -cd.odd : cd.odd;
  const int len_ab = bit_length(m_ab), len_cd = bit_length(m_cd);
  const int top_ab = len_ab + ab.exponent, top_cd = len_cd + cd.exponent;
  int magnitude_order = 0;
  if (top_ab != top_cd) {
    magnitude_order = top_ab > top_cd ? 1 : -1;
  } else {
    if (len_ab < len_cd) m_ab <<= (len_cd - len_ab);
    if (len_cd < len_ab) m_cd <<= (len_ab - len_cd);
    magnitude_order = sign_of(m_ab - m_cd);
  }
  return s_ab > 0 ? magnitude_order : -magnitude_order;
}

// num * 2^exponent rounded to the nearest T, ties to even; `sticky` says the true value is
// slightly larger in magnitude than num * 2^exponent (a nonzero remainder was dropped).
// The result must be a normal number (ldexp is then exact).
template <Scalar T>
T round_to_nearest(Int128 num, int exponent, bool sticky = false) {
  if (num == 0) return T(0);
  const bool negative = num < 0;
  Int128 magnitude = negative ? -num : num;
  const int excess = bit_length(magnitude) - digits<T>;
  if (excess > 0) {
    const Int128 half = Int128(1) << (excess - 1);
    const Int128 dropped = magnitude & ((Int128(1) << excess) - 1);
    magnitude >>= excess;
    exponent += excess;
    const bool above_half = dropped > half || (dropped == half && sticky);
    const bool tie = dropped == half && !sticky;
    if (above_half || (tie && (magnitude & 1))) ++magnitude;  // a carry to 2^p is still exact
  }
  const T r = std::ldexp(static_cast<T>(magnitude), exponent);
  return negative ? -r : r;
}

// num / den (both positive) rounded to the nearest T.
template <Scalar T>
T round_quotient(Int128 num, Int128 den) {
  int exponent = 0;
  while (bit_length(num / den) < digits<T> + 2) {
    num *= 2;
    --exponent;
  }
  return round_to_nearest<T>(num / den, exponent, num % den != 0);
}

// The exact a*b - c*d rounded to the nearest T (products within 2^-60 of each other's
// scale, which the generators below guarantee).
template <Scalar T>
T rounded_difference_of_products(T a, T b, T c, T d) {
  const Dyadic ab = times(to_dyadic(a), to_dyadic(b));
  Dyadic cd = times(to_dyadic(c), to_dyadic(d));
  cd.odd = -cd.odd;
  const int base = lowest_exponent({ab, cd});
  return round_to_nearest<T>(scaled_sum({ab, cd}, base), base);
}

template <class T>
using FpTest = test::ScalarTest<T>;
TYPED_TEST_SUITE(FpTest, test::Scalars, test::ScalarNames);

// ---------------------------------------------------------------------------
// Float neighbours, exhaustively.

constexpr std::uint32_t float_sign = 0x80000000u;
constexpr std::uint32_t float_infinity = 0x7F800000u;

// The neighbours and order index of a non-NaN float pattern, read off the encoding alone:
// within one sign, consecutive patterns are consecutive floats; -0 and +0 share index 0.
struct FloatNeighbours {
  std::uint32_t up, down;
  std::int64_t order;
};

constexpr FloatNeighbours encoding_neighbours(std::uint32_t bits) {
  const std::uint32_t magnitude = bits & ~float_sign;
  if (bits & float_sign) {
    return {magnitude == 0 ? 1u : bits - 1, magnitude == float_infinity ? bits : bits + 1,
            -static_cast<std::int64_t>(magnitude)};
  }
  return {magnitude == float_infinity ? bits : bits + 1,
          magnitude == 0 ? (float_sign | 1u) : bits - 1, static_cast<std::int64_t>(magnitude)};
}

// Calls f(bits), for both signs, on zero and the subnormals (the 2^16 smallest and largest,
// and every 61st between), on the first and last 64 patterns of every binade and on
// infinity; then on 2^21 random non-NaN patterns.
template <class F>
void for_each_float_sample(F f) {
  for (std::uint32_t sign : {0u, float_sign}) {
    for (std::uint32_t m = 0; m < 0x00800000u; ++m) {
      if (m < 0x10000u || m >= 0x00800000u - 0x10000u || m % 61 == 0) f(sign | m);
    }
    for (std::uint32_t exponent = 1; exponent <= 255; ++exponent) {
      const std::uint32_t first = exponent << 23;
      const std::uint32_t last = exponent == 255 ? first : first + 0x007FFFFFu;
      for (std::uint32_t k = 0; k < 64 && first + k <= last; ++k) {
        f(sign | (first + k));
        f(sign | (last - k));
      }
    }
  }
  SplitMix64 rng(0xF10A7);
  for (int i = 0; i < (1 << 21); ++i) {
    const auto bits = static_cast<std::uint32_t>(rng());
    if (!std::isnan(std::bit_cast<float>(bits))) f(bits);
  }
}

// The reference of the exhaustive sweep: it is the IEEE successor and predecessor, by the
// hardware's comparison and by the C library.
TEST(FloatNeighbours, EncodingNeighboursAreTheIeeeNeighbours) {
  std::uint64_t failures = 0;
  for_each_float_sample([&](std::uint32_t bits) {
    const float x = std::bit_cast<float>(bits);
    const FloatNeighbours want = encoding_neighbours(bits);
    const float up = std::bit_cast<float>(want.up), down = std::bit_cast<float>(want.down);
    const bool ok = want.up == test::bits(std::nextafter(x, Limits<float>::infinity())) &&
                    want.down == test::bits(std::nextafter(x, -Limits<float>::infinity())) &&
                    (up > x || x == Limits<float>::infinity()) &&
                    (down < x || x == -Limits<float>::infinity());
    if (!ok && failures++ < 5) ADD_FAILURE() << "encoding neighbours wrong at " << hex(x);
  });
  EXPECT_EQ(failures, 0u);
}

// next_up, next_down, ordered and ulp_distance on the 2^31 - 2^23 - 1 floats of one sign
// strictly between zero and infinity, where the neighbours are the adjacent patterns
// (about 3 s at -O2). Returns the number of failures and the first failing pattern.
template <bool negative>
std::uint64_t sweep_finite_nonzero_floats(std::uint32_t& first_failure) {
  std::uint64_t failures = 0;
  for (std::uint32_t magnitude = 1; magnitude < float_infinity; ++magnitude) {
    const std::uint32_t bits = (negative ? float_sign : 0u) | magnitude;
    const float x = std::bit_cast<float>(bits);
    const std::uint32_t up = negative ? bits - 1 : bits + 1, down = negative ? bits + 1 : bits - 1;
    const std::int64_t order = negative ? -std::int64_t(magnitude) : std::int64_t(magnitude);
    const bool ok = test::bits(next_up(x)) == up && test::bits(next_down(x)) == down &&
                    ordered(x) == order && ulp_distance(x, std::bit_cast<float>(up)) == 1;
    if (!ok && failures++ == 0) first_failure = bits;
  }
  return failures;
}

template <bool negative>
void expect_sweep_passes() {
  std::uint32_t first = 0;
  const std::uint64_t failures = sweep_finite_nonzero_floats<negative>(first);
  const float x = std::bit_cast<float>(first);
  EXPECT_EQ(failures, 0u) << "first failure at " << hex(x) << ": next_up " << hex(next_up(x))
                          << ", next_down " << hex(next_down(x)) << ", ordered " << ordered(x);
}

TEST(FloatExhaustive, EveryPositiveFloat) { expect_sweep_passes<false>(); }

TEST(FloatExhaustive, EveryNegativeFloat) { expect_sweep_passes<true>(); }

TEST(FloatExhaustive, ZerosAndInfinities) {
  for (std::uint32_t bits : {0u, float_sign, float_infinity, float_sign | float_infinity}) {
    const float x = std::bit_cast<float>(bits);
    const FloatNeighbours want = encoding_neighbours(bits);
    EXPECT_EQ(test::bits(next_up(x)), want.up) << hex(x);
    EXPECT_EQ(test::bits(next_down(x)), want.down) << hex(x);
    EXPECT_EQ(ordered(x), want.order) << hex(x);
    EXPECT_EQ(ulp_distance(x, std::bit_cast<float>(want.up)), bits == float_infinity ? 0u : 1u);
  }
}

TEST(FloatExhaustive, EveryNanPropagatesAndIsInfinitelyFar) {
  std::uint64_t failures = 0;
  for (std::uint32_t sign : {0u, float_sign}) {
    for (std::uint32_t payload = 1; payload < 0x00800000u; ++payload) {
      const float nan = std::bit_cast<float>(sign | float_infinity | payload);
      const bool ok = std::isnan(next_up(nan)) && std::isnan(next_down(nan)) &&
                      std::isnan(step_ulps(nan, 3)) &&
                      ulp_distance(nan, 1.0f) == Limits<std::uint64_t>::max() &&
                      ulp_distance(0.0f, nan) == Limits<std::uint64_t>::max() &&
                      ulp_distance(nan, nan) == Limits<std::uint64_t>::max();
      failures += !ok;
    }
  }
  EXPECT_EQ(failures, 0u);
}

// step_ulps(x, k) and step_ulps(x, -k) are k steps of std::nextafter up and down, for k
// from 1 to max_steps: the infinities saturate, and zeros and subnormals are crossed.
template <Scalar T>
bool steps_like_nextafter(T x, std::int64_t max_steps) {
  constexpr T inf = Limits<T>::infinity();
  T stepped_up = x, stepped_down = x;
  bool ok = true;
  for (std::int64_t k = 1; k <= max_steps; ++k) {
    stepped_up = std::nextafter(stepped_up, inf);
    stepped_down = std::nextafter(stepped_down, -inf);
    ok = ok && test::bits(step_ulps(x, k)) == test::bits(stepped_up) &&
         test::bits(step_ulps(x, -k)) == test::bits(stepped_down);
  }
  return ok;
}

TEST(FloatNeighbours, UlpDistanceAndStepUlpsAgreeWithNextafter) {
  constexpr float inf = Limits<float>::infinity();
  std::uint64_t failures = 0;
  for_each_float_sample([&](std::uint32_t bits) {
    const float x = std::bit_cast<float>(bits);
    const float up = std::nextafter(x, inf), down = std::nextafter(x, -inf);
    // The order index of the encoding, monotone with -0 and +0 at 0; one step per neighbour.
    bool ok = ordered(x) == encoding_neighbours(bits).order &&
              (x == inf || ordered(up) == ordered(x) + 1) && ulp_distance(x, x) == 0 &&
              ulp_distance(x, up) == (x == inf ? 0u : 1u) &&
              ulp_distance(down, x) == (x == -inf ? 0u : 1u) &&
              ulp_distance(up, x) == ulp_distance(x, up);
    ok = ok && steps_like_nextafter(x, 3);
    if (!ok && failures++ < 5) ADD_FAILURE() << "at " << hex(x);
  });
  EXPECT_EQ(failures, 0u);
}

// ---------------------------------------------------------------------------
// Both scalars: specials, ordering on random pairs, double neighbours.

TYPED_TEST(FpTest, SpecialValuesStepAsIeeeSays) {
  using T = TypeParam;
  constexpr T inf = Limits<T>::infinity(), max = Limits<T>::max(), tiny = Limits<T>::denorm_min();
  EXPECT_EQ(test::bits(next_up(T(-0.0))), test::bits(tiny));
  EXPECT_EQ(test::bits(next_up(T(0))), test::bits(tiny));
  EXPECT_EQ(test::bits(next_down(T(0))), test::bits(-tiny));
  EXPECT_EQ(test::bits(next_down(T(-0.0))), test::bits(-tiny));
  EXPECT_EQ(test::bits(next_up(-tiny)), test::bits(T(-0.0)));  // as std::nextafter
  EXPECT_EQ(test::bits(next_down(tiny)), test::bits(T(0)));
  EXPECT_EQ(next_up(inf), inf);
  EXPECT_EQ(next_down(-inf), -inf);
  EXPECT_EQ(next_up(max), inf);
  EXPECT_EQ(next_down(-max), -inf);
  EXPECT_EQ(next_up(-inf), -max);
  EXPECT_EQ(next_down(inf), max);
  EXPECT_EQ(next_up(T(1)), T(1) + Limits<T>::epsilon());
  EXPECT_EQ(next_down(T(1)), T(1) - Limits<T>::epsilon() / 2);
  EXPECT_EQ(next_up(Limits<T>::min()), Limits<T>::min() + tiny);
  EXPECT_EQ(next_down(Limits<T>::min()), Limits<T>::min() - tiny);
  EXPECT_TRUE(std::isnan(next_up(Limits<T>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(next_down(-Limits<T>::quiet_NaN())));

  EXPECT_EQ(ordered(T(0)), 0);
  EXPECT_EQ(ordered(T(-0.0)), 0);
  EXPECT_EQ(ordered(tiny), 1);
  EXPECT_EQ(ordered(-tiny), -1);
  EXPECT_EQ(ordered(inf), -ordered(-inf));

  EXPECT_EQ(ulp_distance(T(0), T(-0.0)), 0u);
  EXPECT_EQ(ulp_distance(-tiny, tiny), 2u);
  EXPECT_EQ(ulp_distance(max, inf), 1u);
  EXPECT_EQ(ulp_distance(T(1), T(2)), std::uint64_t(1) << (digits<TypeParam> - 1));
  // The largest distances, across zero: they need all 64 bits for double.
  const auto inf_index = static_cast<std::uint64_t>(ordered(inf));
  EXPECT_EQ(ulp_distance(-inf, inf), 2 * inf_index);
  EXPECT_EQ(ulp_distance(inf, -inf), 2 * inf_index);
  EXPECT_EQ(ulp_distance(-max, max), 2 * inf_index - 2);
  EXPECT_EQ(ulp_distance(T(-2), T(2)), 2 * static_cast<std::uint64_t>(ordered(T(2))));
  EXPECT_EQ(ulp_distance(Limits<T>::quiet_NaN(), Limits<T>::quiet_NaN()),
            Limits<std::uint64_t>::max());

  EXPECT_EQ(step_ulps(T(1), 0), T(1));
  EXPECT_EQ(step_ulps(max, 5), inf);
  EXPECT_EQ(step_ulps(-max, -5), -inf);
  EXPECT_EQ(step_ulps(tiny, -2), -tiny);
  EXPECT_EQ(step_ulps(T(1), -2), T(1) - Limits<T>::epsilon());
}

TYPED_TEST(FpTest, OrderedIsMonotoneOnRandomPairs) {
  using T = TypeParam;
  SplitMix64 rng(0x0DE1ED);
  int failures = 0;
  for (int i = 0; i < 1'000'000; ++i) {
    const T x = random_bits<T>(rng);
    // Half the partners are near x (a few ULPs, or the same magnitude with the other sign).
    T y = random_bits<T>(rng);
    if (i % 4 == 1) y = step_ulps(x, rng.uniform_int(-3, 3));
    if (i % 4 == 2) y = -x;
    if (std::isnan(x) || std::isnan(y)) continue;
    const bool ok = (x < y) == (ordered(x) < ordered(y)) && (x == y) == (ordered(x) == ordered(y));
    // The distance is the difference of indices, computed here without overflow.
    const Int128 gap = Int128(ordered(x)) - Int128(ordered(y));
    const bool distance_ok = Int128(ulp_distance(x, y)) == (gap < 0 ? -gap : gap);
    if ((!ok || !distance_ok) && failures++ < 5)
      ADD_FAILURE() << hex(x) << " vs " << hex(y) << ": ordered " << ordered(x) << ", "
                    << ordered(y) << ", distance " << ulp_distance(x, y);
  }
  EXPECT_EQ(failures, 0);
}

// Calls f(x) on double specials, on every pattern near zero, near min normal and at both
// ends of every binade, and on 2^20 random bit patterns (NaN included).
template <class F>
void for_each_double_sample(F f) {
  constexpr std::uint64_t sign = std::uint64_t(1) << 63;
  for (std::uint64_t s : {std::uint64_t(0), sign}) {
    for (std::uint64_t m = 0; m < 4096; ++m) f(std::bit_cast<double>(s | m));
    for (std::uint64_t exponent = 1; exponent <= 2047; ++exponent) {
      const std::uint64_t first = exponent << 52;
      for (std::uint64_t k = 0; k < 8; ++k) {
        f(std::bit_cast<double>(s | (first + k)));
        f(std::bit_cast<double>(s | (first - 1 - k)));
      }
    }
  }
  SplitMix64 rng(0xD0B1E);
  for (int i = 0; i < (1 << 20); ++i) f(random_bits<double>(rng));
}

TEST(DoubleNeighbours, NextUpNextDownUlpDistanceStepUlpsAgreeWithNextafter) {
  constexpr double inf = Limits<double>::infinity();
  std::uint64_t failures = 0;
  for_each_double_sample([&](double x) {
    const double up = std::nextafter(x, inf), down = std::nextafter(x, -inf);
    bool ok = true;
    if (std::isnan(x)) {  // any NaN will do: the payload is not specified
      ok = std::isnan(next_up(x)) && std::isnan(next_down(x)) &&
           ulp_distance(x, 0.0) == Limits<std::uint64_t>::max();
    } else {
      ok = test::bits(next_up(x)) == test::bits(up) &&
           test::bits(next_down(x)) == test::bits(down) &&
           ulp_distance(x, up) == (x == inf ? 0u : 1u) &&
           ulp_distance(down, x) == (x == -inf ? 0u : 1u) &&
           (x == inf || ordered(up) == ordered(x) + 1);
      ok = ok && steps_like_nextafter(x, 4);
    }
    if (!ok && failures++ < 5) ADD_FAILURE() << "at " << hex(x);
  });
  EXPECT_EQ(failures, 0u);
}

// ---------------------------------------------------------------------------
// Error-free transforms.

// Exponent ranges on which the transforms are exact (no overflow, no subnormal partial
// products) and the __int128 check suffices.
template <Scalar T>
constexpr int product_exponent_range = std::is_same_v<T, float> ? 30 : 300;

// hi + lo is the error-free form of the exact value: hi is the rounded result, hi + lo
// equals the exact value, and |lo| <= ulp(hi) / 2 (lo re-rounds away).
template <Scalar T>
bool is_error_free(T hi, T lo, T rounded, std::initializer_list<Dyadic> exact) {
  return hi == rounded && exactly_equal(exact, {to_dyadic(hi), to_dyadic(lo)}) && hi + lo == hi;
}

// The check both transforms' tests make of `r = transform(a, b)` (r.hi, r.lo): it is
// the error-free form of the operation (is_error_free, given its rounded value and its
// exact terms), and `also_ok` holds. Failures are counted, the first few reported with
// the operands.
template <Scalar T>
struct ErrorFreeCheck {
  const char* transform;
  int failures = 0;

  template <class R>
  void operator()(T a, T b, const R& r, T rounded, std::initializer_list<Dyadic> exact,
                  bool also_ok = true) {
    if (!(is_error_free(r.hi, r.lo, rounded, exact) && also_ok) && failures++ < 5)
      ADD_FAILURE() << transform << "(" << hex(a) << ", " << hex(b) << ") = " << hex(r.hi) << " + "
                    << hex(r.lo);
  }
};

TYPED_TEST(FpTest, TwoSumIsExact) {
  using T = TypeParam;
  SplitMix64 rng(0x7A05);
  ErrorFreeCheck<T> error_free{"two_sum"};
  auto check = [&](T a, T b) {
    error_free(a, b, two_sum(a, b), a + b, {to_dyadic(a), to_dyadic(b)});
  };
  const T eps = Limits<T>::epsilon();
  check(T(1), eps / 2);  // a tie, to even: lo = eps / 2
  check(T(1) + eps, eps / 2);
  check(T(1), -eps / 4);
  check(T(1), T(-1));
  check(T(0), T(-0.0));
  check(Limits<T>::denorm_min(), Limits<T>::denorm_min());  // subnormal sums are exact too
  constexpr int range = std::is_same_v<T, float> ? 60 : 900;
  for (int i = 0; i < 300'000; ++i) {
    const int e = rng.uniform_int(-range, range);
    const T a = random_scalar<T>(rng, e, e);
    T b = random_scalar<T>(rng, e - rng.uniform_int(0, 60), e + rng.uniform_int(0, 8));
    if (i % 4 == 0) b = -step_ulps(a, rng.uniform_int(-4, 4));  // cancellation
    check(a, b);
    check(b, a);
  }
  EXPECT_EQ(error_free.failures, 0);
  // Far apart: the small term is the whole error.
  const auto far = two_sum(T(1), T(0x1p-100));
  EXPECT_EQ(far.hi, T(1));
  EXPECT_EQ(far.lo, T(0x1p-100));
}

TYPED_TEST(FpTest, SplitHalvesTheSignificand) {
  using T = TypeParam;
  constexpr int p = digits<T>, s = (p + 1) / 2;  // Dekker: hi keeps p - s bits, lo s - 1
  SplitMix64 rng(0x5B117);
  int failures = 0;
  for (int i = 0; i < 200'000; ++i) {
    const T a = random_scalar<T>(rng, -product_exponent_range<T>, product_exponent_range<T>);
    const auto [hi, lo] = split(a);
    const bool ok = exactly_equal({to_dyadic(a)}, {to_dyadic(hi), to_dyadic(lo)}) &&
                    bit_length(to_dyadic(hi).odd) <= p - s &&
                    bit_length(to_dyadic(lo).odd) <= s - 1;
    if (!ok && failures++ < 5)
      ADD_FAILURE() << "split(" << hex(a) << ") = " << hex(hi) << " + " << hex(lo);
  }
  EXPECT_EQ(failures, 0);
}

TYPED_TEST(FpTest, TwoProdIsExact) {
  using T = TypeParam;
  SplitMix64 rng(0x7B0D);
  ErrorFreeCheck<T> error_free{"two_prod"};
  auto check = [&](T a, T b) {
    const auto r = two_prod(a, b);
    // For float, a second, independent witness: float products are exact in double.
    const bool exact_in_double =
        !std::is_same_v<T, float> || double(a) * double(b) == double(r.hi) + double(r.lo);
    error_free(a, b, r, a * b, {times(to_dyadic(a), to_dyadic(b))}, exact_in_double);
  };
  const T one_minus = T(1) - Limits<T>::epsilon() / 2;  // all ones
  check(one_minus, one_minus);
  check(T(1) + Limits<T>::epsilon(), T(1) - Limits<T>::epsilon());  // 1 - eps^2
  check(T(3), T(1) / T(3));
  check(T(0), T(-5));
  constexpr int range = product_exponent_range<T>;
  for (int i = 0; i < 300'000; ++i) {
    check(random_scalar<T>(rng, -range, range), random_scalar<T>(rng, -range, range));
  }
  EXPECT_EQ(error_free.failures, 0);
}

TYPED_TEST(FpTest, ExactSumIsExactAndNonoverlapping) {
  using T = TypeParam;
  SplitMix64 rng(0xE5A);
  int failures = 0;
  for (int i = 0; i < 200'000; ++i) {
    const int e = rng.uniform_int(-50, 50);
    std::array<T, 4> terms{};
    for (T& x : terms) x = random_scalar<T>(rng, e - rng.uniform_int(0, 50), e);
    if (i % 2 == 0) terms[2] = -(terms[0] + terms[1]);  // heavy cancellation
    const auto e4 = exact_sum(terms);
    bool ok = exactly_equal(
        {to_dyadic(terms[0]), to_dyadic(terms[1]), to_dyadic(terms[2]), to_dyadic(terms[3])},
        {to_dyadic(e4[0]), to_dyadic(e4[1]), to_dyadic(e4[2]), to_dyadic(e4[3])});
    // Nonoverlapping, smallest first (zeros aside): each nonzero component's highest bit lies
    // below the lowest bit of the next nonzero one.
    int previous_top = INT_MIN;
    for (T x : e4) {
      if (x == T(0)) continue;
      const Dyadic d = to_dyadic(x);
      ok = ok && previous_top < d.exponent;
      previous_top = d.exponent + bit_length(d.odd) - 1;
    }
    if (!ok && failures++ < 5)
      ADD_FAILURE() << "exact_sum of " << hex(terms[0]) << ", " << hex(terms[1]) << ", "
                    << hex(terms[2]) << ", " << hex(terms[3]);
  }
  EXPECT_EQ(failures, 0);
}

TYPED_TEST(FpTest, IsNormalOrZero) {
  using T = TypeParam;
  EXPECT_TRUE(is_normal_or_zero(T(0)));
  EXPECT_TRUE(is_normal_or_zero(T(-0.0)));
  EXPECT_TRUE(is_normal_or_zero(Limits<T>::min()));
  EXPECT_TRUE(is_normal_or_zero(-Limits<T>::max()));
  EXPECT_FALSE(is_normal_or_zero(Limits<T>::denorm_min()));
  EXPECT_FALSE(is_normal_or_zero(next_down(Limits<T>::min())));
  EXPECT_FALSE(is_normal_or_zero(Limits<T>::infinity()));
  EXPECT_FALSE(is_normal_or_zero(Limits<T>::quiet_NaN()));
}

// ---------------------------------------------------------------------------
// difference_of_products_exact.

TYPED_TEST(FpTest, DifferenceOfProductsIsZeroExactlyWhenTheProductsAreEqual) {
  using T = TypeParam;
  for (int k = -20; k <= 20; k += 5) {
    const T s = std::ldexp(T(1), k);
    EXPECT_EQ(difference_of_products_exact(T(3) * s, T(5), T(5), T(3) * s), T(0));
    EXPECT_EQ(difference_of_products_exact(T(15) * s, T(1) / s, T(5) / s, T(3) * s), T(0));
    const T third = T(1) / T(3);  // inexact, but (third s) 6 = (2 third s) 3 exactly
    EXPECT_EQ(difference_of_products_exact(third * s, T(6), T(2) * third * s, T(3)), T(0));
    EXPECT_EQ(difference_of_products_exact(T(0), T(7), T(-0.0), s), T(0));
  }
}

// a*b - c*d = 2^(k-2p) exactly while fl(a*b) == fl(c*d) ~ 2^k: with m = 2^p - 1,
// m * m = 2^2p - 2^(p+1) + 1 and (m - 1) * 2^p = 2^2p - 2^(p+1) round to the same T.
TYPED_TEST(FpTest, DifferenceOfProductsKeepsTheSignWhereTheNaiveFormulaCancels) {
  using T = TypeParam;
  constexpr int p = digits<T>;
  const T m = std::ldexp(T(1), p) - T(1);
  // Products from just above the smallest normal (float: their difference, down to 2^-173,
  // is far below the smallest subnormal float) to large ones; for double, down to where
  // two_prod's error terms are still normal.
  const int lowest = std::is_same_v<T, float> ? -125 : -900;
  const int highest = std::is_same_v<T, float> ? 100 : 900;
  for (int k = lowest; k <= highest; ++k) {
    const T a = std::ldexp(m, k - p), b = std::ldexp(m, -p);
    const T c = std::ldexp(m - T(1), k - p), d = T(1);
    ASSERT_EQ(a * b, c * d) << "the naive difference should cancel at scale " << k;
    const T r = difference_of_products_exact(a, b, c, d);
    const T r_swapped = difference_of_products_exact(c, d, a, b);
    EXPECT_GT(r, T(0)) << "scale " << k;
    EXPECT_LT(r_swapped, T(0)) << "scale " << k;
    EXPECT_EQ(r, -r_swapped);
    const int exponent = k - 2 * p;
    if (exponent >= Limits<T>::min_exponent - p) {
      EXPECT_EQ(r, std::ldexp(T(1), exponent)) << "representable, so exact, at scale " << k;
    } else {
      EXPECT_EQ(r, Limits<T>::denorm_min()) << "below the subnormals: the sign is kept";
    }
  }
}

// Near-cancelling random cases: d = fl(a b / c) stepped by a few ULPs, so a b - c d is a
// few units of the products' last places or smaller, with every sign.
TYPED_TEST(FpTest, DifferenceOfProductsSignIsExactAndValueWithinOneRounding) {
  using T = TypeParam;
  SplitMix64 rng(0xD1FF);
  constexpr int range = product_exponent_range<T> / 2;
  int sign_failures = 0, value_failures = 0, zeros = 0;
  for (int i = 0; i < 400'000; ++i) {
    const T a = random_scalar<T>(rng, -range, range), b = random_scalar<T>(rng, -range, range);
    const T c = random_scalar<T>(rng, -range, range);
    T d = step_ulps((a * b) / c, rng.uniform_int(-2, 2));
    if (i % 8 == 0) {  // no cancellation, but products within 2^10 of each other (__int128)
      const int e = std::ilogb((a * b) / c);
      d = random_scalar<T>(rng, e - 10, e + 10);
    }
    const T r = difference_of_products_exact(a, b, c, d);
    const int exact_sign = exact_sign_of_difference_of_products(a, b, c, d);
    zeros += exact_sign == 0;
    if (sign_of(r) != exact_sign && sign_failures++ < 5)
      ADD_FAILURE() << "sign of " << hex(a) << " * " << hex(b) << " - " << hex(c) << " * " << hex(d)
                    << ": got " << hex(r) << ", exact sign " << exact_sign;
    const T nearest = rounded_difference_of_products(a, b, c, d);
    if (ulp_distance(r, nearest) > 1 && value_failures++ < 5)
      ADD_FAILURE() << hex(a) << " * " << hex(b) << " - " << hex(c) << " * " << hex(d) << ": got "
                    << hex(r) << ", correctly rounded " << hex(nearest);
  }
  EXPECT_EQ(sign_failures, 0);
  EXPECT_EQ(value_failures, 0);
  EXPECT_GT(zeros, 400) << "the generator should produce exactly cancelling cases";
}

// For float the sign is exact on all finite inputs, even when the products and their
// difference fall below float's range (both are exact in double).
TEST(DifferenceOfProducts, FloatSignIsExactOnAllFiniteInputs) {
  SplitMix64 rng(0xF1D0);
  int failures = 0;
  for (int i = 0; i < 400'000; ++i) {
    const float a = random_scalar<float>(rng, -149, 127), b = random_scalar<float>(rng, -149, 127);
    const float c = random_scalar<float>(rng, -149, 127);
    float d = (i % 2 == 0)
                  ? step_ulps(float((double(a) * double(b)) / double(c)), rng.uniform_int(-2, 2))
                  : random_scalar<float>(rng, -149, 127);
    if (!std::isfinite(d)) d = Limits<float>::max();
    const float r = difference_of_products_exact(a, b, c, d);
    const int exact = exact_sign_of_difference_of_products(a, b, c, d);
    if (sign_of(r) != exact && failures++ < 5)
      ADD_FAILURE() << hex(a) << " * " << hex(b) << " - " << hex(c) << " * " << hex(d) << ": got "
                    << hex(r) << ", exact sign " << exact;
  }
  EXPECT_EQ(failures, 0);
}

// ---------------------------------------------------------------------------
// gamma(n).

static_assert(unit_roundoff<float> == 0x1p-24f && unit_roundoff<double> == 0x1p-53);
// u / (1 - u) = u (1 + u + u^2 + ...) lies just above the midpoint u (1 + u), so it rounds
// up to u (1 + 2u), one ULP above u.
static_assert(gamma<float>(1) == 0x1.000002p-24f);
static_assert(gamma<double>(1) == 0x1.0000000000001p-53);

TYPED_TEST(FpTest, GammaIsNUOverOneMinusNU) {
  using T = TypeParam;
  const T u = Limits<T>::epsilon() / 2;
  for (int n = 1; n <= 64; ++n) {
    EXPECT_EQ(gamma<T>(n), (T(n) * u) / (T(1) - T(n) * u)) << "n = " << n;
  }
}

// Re-derivation from first principles: u = 2^-p, so gamma(n) = n / (2^p - n) exactly as a
// rational; for n <= 2^(p-1) every step but the division is exact, so gamma<T>(n) is that
// rational correctly rounded.
TYPED_TEST(FpTest, GammaIsTheCorrectlyRoundedRationalNOver2PMinusN) {
  using T = TypeParam;
  constexpr int p = digits<T>;
  auto check = [](std::int64_t n) {
    const Int128 den = (Int128(1) << p) - n;
    EXPECT_EQ(gamma<T>(static_cast<int>(n)), round_quotient<T>(n, den)) << "n = " << n;
  };
  for (std::int64_t n = 1; n <= 4096; ++n) check(n);
  for (int k = 13; k <= std::min(p - 1, 30); ++k) {  // gamma takes an int
    check(std::int64_t(1) << k);
    check((std::int64_t(1) << k) - 1);
  }
}

// What gamma(n) is for: the recursive sum of n terms of one sign is within gamma(n - 1)
// times the sum of their magnitudes (Higham, eq. 4.4).
TYPED_TEST(FpTest, GammaBoundsTheErrorOfARecursiveSum) {
  using T = TypeParam;
  SplitMix64 rng(0x6A33A);
  for (int trial = 0; trial < 20'000; ++trial) {
    const int n = rng.uniform_int(2, 64);
    std::array<T, 64> terms{};
    T sum = T(0);
    long double magnitude = 0;
    for (int i = 0; i < n; ++i) {
      terms[i] = std::abs(random_scalar<T>(rng, -10, 10));
      sum += terms[i];
      magnitude += terms[i];
    }
    int base = to_dyadic(sum).exponent;
    for (int i = 0; i < n; ++i) base = std::min(base, to_dyadic(terms[i]).exponent);
    Int128 error = scaled(to_dyadic(sum), base);
    for (int i = 0; i < n; ++i) error -= scaled(to_dyadic(terms[i]), base);
    const long double abs_error =
        std::ldexp(static_cast<long double>(error < 0 ? -error : error), base);
    ASSERT_LE(abs_error, static_cast<long double>(gamma<T>(n - 1)) * magnitude) << "n = " << n;
  }
}

}  // namespace
}  // namespace rayrobust::fp
