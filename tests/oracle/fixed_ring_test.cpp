// The fixed-width integers of oracle/fixed_ring.hpp (fixed::Exact) against GMP's mpz on
// random operands of every sign and of magnitudes up to each type's bound, including the
// bound's edges: sums, differences, negation, products of each width the oracles use, the
// order, and the conversion to fixed::Int. The ring's exact readings: the margin bucket
// floor(log2 |x / y|) against mpq, and the correctly rounded root (p + s sqrt(d)) / den
// against QuadraticSurd (oracle/exact_rounding.hpp, MPFR and exact midpoints), on random
// operands and on roots built exactly at, just above and just below rounding midpoints.
#include "oracle/fixed_ring.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "oracle/exact_rounding.hpp"

namespace fx = rayrobust::oracle::fixed;

namespace {

template <int B>
mpz_class to_mpz(const fx::Exact<B>& x) {
  const fx::Int i = fx::to_int(x);
  mpz_t v;
  mpz_roinit_n(v, i.d, i.size);
  return mpz_class(v);
}

// A random Exact<B>: a magnitude of a random bit length up to B (often B itself, or 0),
// each bit random, then a random sign.
template <int B>
rc::Gen<fx::Exact<B>> exact() {
  return rc::gen::apply(
      [](int length, std::vector<std::uint64_t> words, bool negative) {
        fx::Exact<B> x{};
        for (int i = 0; i < x.n; ++i) {
          const int low = 64 * i;
          if (low >= length) break;
          std::uint64_t w = words[std::size_t(i)];
          if (length - low < 64) w &= (std::uint64_t{1} << (length - low)) - 1;
          x.d[i] = w;
        }
        return negative ? -x : x;
      },
      rc::gen::weightedOneOf<int>(
          {{1, rc::gen::just(0)}, {2, rc::gen::just(B)}, {6, rc::gen::inRange(1, B + 1)}}),
      rc::gen::container<std::vector<std::uint64_t>>(std::size_t(fx::Exact<B>::n),
                                                     rc::gen::arbitrary<std::uint64_t>()),
      rc::gen::arbitrary<bool>());
}

template <int A, int B>
void check_pair() {
  const auto a = *exact<A>(), b = *exact<B>();
  const mpz_class x = to_mpz(a), y = to_mpz(b);
  RC_ASSERT(abs(x) < mpz_class(1) << A);
  RC_ASSERT(to_mpz(a + b) == x + y);
  RC_ASSERT(to_mpz(a - b) == x - y);
  RC_ASSERT(to_mpz(-a) == -x);
  RC_ASSERT(to_mpz(a * b) == x * y);
  RC_ASSERT((a < b) == (x < y));
  // The conversion agrees with Int's own arithmetic.
  RC_ASSERT((fx::to_int(a * b) - fx::to_int(a) * fx::to_int(b)).sign() == 0);
}

}  // namespace

// The widths of the triangle's quantities: inputs (120), differences (121), cross
// products (243), volumes and t's numerator (366), the normal (245).
RC_GTEST_PROP(FixedExact, InputTimesInput, ()) { check_pair<120, 120>(); }
RC_GTEST_PROP(FixedExact, DifferenceTimesDifference, ()) { check_pair<121, 121>(); }
RC_GTEST_PROP(FixedExact, InputTimesCross, ()) { check_pair<120, 243>(); }
RC_GTEST_PROP(FixedExact, NormalTimesNormal, ()) { check_pair<245, 245>(); }
RC_GTEST_PROP(FixedExact, OddWidths, ()) { check_pair<63, 129>(); }

// Lifting a double onto the case's scale gives the double's value over 2^E exactly.
RC_GTEST_PROP(FixedExact, LiftIsExact, ()) {
  const double small = *rc::gen::inRange(-1000000, 1000000) / 1024.0;
  const double x = std::ldexp(*rc::gen::inRange(-(1 << 30), 1 << 30), *rc::gen::inRange(-40, 40));
  fx::Scale scale;
  scale.add(small);
  scale.add(x);
  RC_PRE(scale.fits());
  const int e = scale.exponent();
  for (const double v : {small, x}) {
    mpq_class expected(v);
    expected /= e >= 0 ? mpq_class(mpz_class(1) << e) : mpq_class(1, 1);
    if (e < 0) expected *= mpq_class(mpz_class(1) << -e);
    RC_ASSERT(mpq_class(to_mpz(scale.lift(v))) == expected);
  }
}

namespace {

fx::Int to_fixed(const mpz_class& z) {
  fx::Int r;
  const std::size_t n = mpz_size(z.get_mpz_t());
  RC_PRE(n <= std::size_t(fx::limbs));
  for (std::size_t i = 0; i < n; ++i) r.d[i] = mpz_getlimbn(z.get_mpz_t(), mp_size_t(i));
  r.size = sgn(z) < 0 ? -int(n) : int(n);
  return r;
}

// An integer of a random length up to `bits` bits, each bit random, random sign (from a
// generator seeded by RapidCheck, so that the bits do not shrink toward 0 with its size).
mpz_class random_integer(int bits) {
  std::mt19937_64 bits_of(*rc::gen::arbitrary<std::uint64_t>());
  const int length = 1 + int(bits_of() % std::uint64_t(bits));
  mpz_class z = 0;
  for (int i = 0; i < length; i += 32) z = (z << 32) + static_cast<unsigned long>(bits_of() >> 32);
  z >>= static_cast<mp_bitcnt_t>(((length + 31) / 32) * 32 - length);
  return (bits_of() & 1) ? mpz_class(-z) : z;
}

// (p + sigma sqrt(d)) / den against QuadraticSurd: X = p / den, Z = d / den^2, and the
// sign of sqrt(Z) is sigma's times den's.
template <class T>
void check_surd(const mpz_class& p, int sigma, const mpz_class& d, const mpz_class& den) {
  const std::optional<T> got =
      fx::rounded_surd<T>(to_fixed(p), sigma, to_fixed(d), to_fixed(den), to_fixed(p * p - d));
  const mpz_class den_abs = abs(den);
  const mpz_class xn = sgn(den) < 0 ? mpz_class(-p) : p;
  const rayrobust::oracle::QuadraticSurd surd(xn, den_abs, d, den_abs * den_abs);
  const int s = sgn(den) < 0 ? -sigma : sigma;
  const T expected = std::is_same_v<T, float> ? T(surd.to_float(s)) : T(surd.to_double(s));
  // nullopt only where the result is not a normal T well inside the range.
  if (!got) {
    RC_ASSERT(!(std::isnormal(expected) && std::isnormal(expected / 4) &&
                std::abs(expected) < std::numeric_limits<T>::max() / 8));
    return;
  }
  using Bits = std::conditional_t<std::is_same_v<T, float>, std::uint32_t, std::uint64_t>;
  RC_ASSERT(std::bit_cast<Bits>(*got) == std::bit_cast<Bits>(expected));
}

template <class T>
void random_surd() {
  const mpz_class p = random_integer(240), den = random_integer(240);
  RC_PRE(den != 0);
  mpz_class d = abs(random_integer(480));
  check_surd<T>(p, *rc::gen::element(-1, 1), d, den);
}

// A root exactly at a rounding midpoint of T (then one unit of p above and below it):
// mid = (2M + 1) 2^(e - 1) for a T = M 2^e of [1, 2^20), den = D 2^(1 - e), d = s^2 and
// p = (2M + 1) D - sigma s, so that (p + sigma s) / den = mid.
template <class T>
void midpoint_surd() {
  constexpr int digits = std::numeric_limits<T>::digits;
  const std::uint64_t m =
      (std::uint64_t{1} << (digits - 1)) | (*rc::gen::arbitrary<std::uint64_t>() >> (65 - digits));
  const int e = *rc::gen::inRange(-digits + 1, -digits + 21);  // M 2^e in [1, 2^20)
  const mpz_class dd = abs(random_integer(100)) + 1;
  const mpz_class den =
      (dd << static_cast<mp_bitcnt_t>(1 - e)) * (*rc::gen::arbitrary<bool>() ? 1 : -1);
  const mpz_class s = abs(random_integer(150));
  const int sigma = *rc::gen::element(-1, 1);
  const mpz_class odd = mpz_class(2) * mpz_class(static_cast<unsigned long>(m)) + 1;
  const mpz_class p = odd * dd * (sgn(den) < 0 ? -1 : 1) - sigma * s;
  const int nudge = *rc::gen::element(-1, 0, 1);
  check_surd<T>(p + nudge, sigma, mpz_class(s * s), den);
}

}  // namespace

RC_GTEST_PROP(FixedRounding, SurdIsCorrectlyRoundedToDouble, ()) { random_surd<double>(); }
RC_GTEST_PROP(FixedRounding, SurdIsCorrectlyRoundedToFloat, ()) { random_surd<float>(); }
RC_GTEST_PROP(FixedRounding, SurdAtAMidpointOfDouble, ()) { midpoint_surd<double>(); }
RC_GTEST_PROP(FixedRounding, SurdAtAMidpointOfFloat, ()) { midpoint_surd<float>(); }

// floor(log2 |x / y|) against mpq, powers of two included.
RC_GTEST_PROP(FixedRounding, BucketIsFloorLog2, ()) {
  mpz_class x = random_integer(300), y = random_integer(300);
  RC_PRE(x != 0 && y != 0);
  if (*rc::gen::arbitrary<bool>()) {  // |x / y| exactly a power of two
    const int k = *rc::gen::inRange(-200, 200);
    y = random_integer(200);
    RC_PRE(y != 0);
    x = k >= 0 ? mpz_class(y << static_cast<mp_bitcnt_t>(k)) : y;
    if (k < 0) y <<= static_cast<mp_bitcnt_t>(-k);
  }
  const std::optional<int> got = fx::bucket_of(to_fixed(x), to_fixed(y));
  RC_ASSERT(got.has_value());
  mpq_class q(abs(x), abs(y));
  q.canonicalize();
  const mpq_class low = *got >= 0 ? mpq_class(mpz_class(1) << static_cast<mp_bitcnt_t>(*got))
                                  : mpq_class(1, mpz_class(1) << static_cast<mp_bitcnt_t>(-*got));
  RC_ASSERT(low <= q);
  RC_ASSERT(q < 2 * low);
}
