// Internal to the Boost.Multiprecision oracles (oracle/*_oracle_mp.cpp): exact reading
// of doubles as integers, integer vectors, exact floor(log2) of ratios, correct rounding
// to float and double of a / b and of (A + s sqrt(W)) / a, and reduced fraction
// strings. Integers only: no floating-point format is used between the exact value and
// the rounded result.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <boost/multiprecision/cpp_int.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include "oracle/verdict.hpp"

namespace rayrobust::oracle::mp::detail {

namespace bmp = boost::multiprecision;

// The arbitrary-precision integer, and a fixed-width one (no allocation) used whenever
// a bound on the bit lengths proves it cannot overflow (see the callers).
// Expression templates off: every expression is a plain integer (simpler generic code).
using BigInt = bmp::number<bmp::cpp_int_backend<>, bmp::et_off>;
inline constexpr unsigned fixed_bits = 1024;
using FixedInt = bmp::number<
    bmp::cpp_int_backend<fixed_bits, fixed_bits, bmp::signed_magnitude, bmp::unchecked, void>,
    bmp::et_off>;

// ---- exact reading of the input -----------------------------------------------------

// x = m * 2^e exactly, m odd (or x == 0, m == 0).
struct Dyadic {
  std::int64_t m = 0;
  long e = 0;
};

inline Dyadic decompose(double x) {
  if (x == 0) return {};
  int e = 0;
  const double f = std::frexp(x, &e);  // |f| in [0.5, 1), exact (also for subnormals)
  auto m = static_cast<std::int64_t>(std::ldexp(f, 53));  // |m| < 2^53, exact
  const int tz = std::countr_zero(static_cast<std::uint64_t>(m < 0 ? -m : m));
  return {m >> tz, static_cast<long>(e) - 53 + tz};  // m has tz zero low bits: exact
}

// A case's K coordinates as dyadics; scaled by 2^-e_min (e_min the least exponent of
// the nonzero ones) they are integers, each below 2^bits in magnitude: the bound the
// callers turn into the width their intermediates need.
template <std::size_t K>
struct IntegerCase {
  std::array<Dyadic, K> d{};
  long e_min = std::numeric_limits<long>::max();
  long bits = 0;
};

template <std::size_t K>
IntegerCase<K> integer_case(const std::array<double, K>& x) {
  IntegerCase<K> c;
  for (std::size_t k = 0; k < K; ++k) {
    c.d[k] = decompose(x[k]);
    if (c.d[k].m != 0) c.e_min = std::min(c.e_min, c.d[k].e);
  }
  for (const Dyadic& v : c.d) {
    if (v.m == 0) continue;
    const long bits = std::bit_width(static_cast<std::uint64_t>(v.m < 0 ? -v.m : v.m));
    c.bits = std::max(c.bits, bits + (v.e - c.e_min));
  }
  return c;
}

// ---- exact bucket arithmetic -------------------------------------------------------

template <class Int>
Int shifted(const Int& a, long s) {  // a * 2^s, s >= 0
  return a << static_cast<unsigned long>(s);
}

// A dyadic of a case as its integer d 2^-e_min (e_min <= d.e when d != 0).
template <class Int>
Int scaled_integer(const Dyadic& d, long e_min) {
  return d.m == 0 ? Int(0) : shifted(Int(d.m), d.e - e_min);
}

// The integer e with 2^e <= a / b < 2^(e + 1), for a, b > 0.
template <class Int>
long floor_log2(const Int& a, const Int& b) {
  const long e = static_cast<long>(bmp::msb(a)) - static_cast<long>(bmp::msb(b));
  // Now 2^(e-1) < a / b < 2^(e+1); it is 2^e or more iff a >= b * 2^e.
  const bool below = e >= 0 ? a < shifted(b, e) : shifted(a, -e) < b;
  return below ? e - 1 : e;
}

// floor(x / 2), also for negative x (C++20: >> on a negative value is arithmetic).
inline long floor_half(long x) { return x >> 1; }

// ---- integer vectors -----------------------------------------------------------------

template <class Int>
struct IVec {
  Int x, y, z;
};

template <class Int>
Int dot(const IVec<Int>& a, const IVec<Int>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

// ---- exact fractions -----------------------------------------------------------------

// n / d with d > 0, kept unreduced: sums, products and quotients cost no gcd; signs and
// comparisons come from integer products.
struct Fraction {
  BigInt n, d{1};
};

inline Fraction exact(double x) {
  const Dyadic v = decompose(x);
  if (v.m == 0) return {};
  if (v.e >= 0) return {shifted(BigInt(v.m), v.e), BigInt(1)};
  return {BigInt(v.m), shifted(BigInt(1), -v.e)};
}
inline Fraction operator+(const Fraction& a, const Fraction& b) {
  return {a.n * b.d + b.n * a.d, a.d * b.d};
}
inline Fraction operator-(const Fraction& a, const Fraction& b) {
  return {a.n * b.d - b.n * a.d, a.d * b.d};
}
inline Fraction operator*(const Fraction& a, const Fraction& b) { return {a.n * b.n, a.d * b.d}; }
inline Fraction operator/(const Fraction& a, const Fraction& b) {  // b != 0
  return b.n.sign() < 0 ? Fraction{-(a.n * b.d), a.d * -b.n} : Fraction{a.n * b.d, a.d * b.n};
}
inline Fraction absolute(const Fraction& a) { return {abs(a.n), a.d}; }
inline int sign(const Fraction& a) { return a.n.sign(); }
inline int compare(const Fraction& a, const Fraction& b) { return sign(a - b); }

// The reduced rational of Boost.Multiprecision, for a family that wants normalised
// values (at the price of a gcd per operation), and a double read into it exactly.
using Rational = bmp::number<bmp::cpp_rational_backend, bmp::et_off>;

inline Rational rational(double x) {
  const Dyadic v = decompose(x);
  if (v.m == 0) return Rational(0);
  if (v.e >= 0) return Rational(shifted(BigInt(v.m), v.e));
  return Rational(BigInt(v.m), shifted(BigInt(1), -v.e));
}

// ---- correct rounding of rationals -------------------------------------------------

// (-1)^negative * (a / b) * 2^scale rounded to nearest, ties to even, into T, with
// gradual underflow and overflow to infinity as IEEE 754 does; a >= 0, b > 0. Computed
// directly from the integers: never through another floating-point format.
template <class T, class Int>
T round_quotient(bool negative, const Int& a, const Int& b, long scale = 0) {
  using L = std::numeric_limits<T>;
  constexpr long precision = L::digits;       // 53, 24 (with the hidden bit)
  constexpr long emin = L::min_exponent - 1;  // -1022, -126: smallest normal exponent
  constexpr long emax = L::max_exponent - 1;  // 1023, 127
  T magnitude = 0;
  if (!a.is_zero()) {
    const long e = floor_log2(a, b) + scale;  // 2^e <= |x| < 2^(e+1)
    if (e > emax) {
      magnitude = L::infinity();
    } else {
      // Weight of the last mantissa bit; fixed at the subnormal quantum below emin.
      const long q = std::max(e, emin) - (precision - 1);
      // mantissa = round(a / b * 2^(scale - q)), at most `precision` bits before rounding.
      const long s = scale - q;
      const Int num = s >= 0 ? shifted(a, s) : a;
      const Int den = s >= 0 ? b : shifted(b, -s);
      Int mantissa, remainder;
      bmp::divide_qr(num, den, mantissa, remainder);
      remainder <<= 1;
      const int c = remainder.compare(den);
      if (c > 0 || (c == 0 && bmp::bit_test(mantissa, 0))) ++mantissa;
      // mantissa <= 2^precision: exact in T; ldexp is exact for representable results,
      // and gives infinity when rounding carried past the largest finite value.
      magnitude = std::ldexp(static_cast<T>(mantissa.template convert_to<std::uint64_t>()),
                             static_cast<int>(q));
    }
  }
  return negative ? -magnitude : magnitude;
}

// Signed ratio a / b rounded to T.
template <class T, class Int>
T round_ratio(const Int& a, const Int& b) {
  return round_quotient<T>(a.sign() * b.sign() < 0, abs(a), abs(b));
}

// An exact fraction rounded to T (the slab oracles' ends of I).
template <class T>
T rounded(const Fraction& a) {
  return round_quotient<T>(a.n.sign() < 0, BigInt(abs(a.n)), a.d);
}

// sqrt(a / b) for display, a, b > 0: a / b = r * 4^k with r in [1, 4) rounded to double,
// then sqrt(r) * 2^k. Equals sqrt(double(a / b)) whenever a / b is a normal double, and
// stays accurate beyond the double range.
template <class Int>
double sqrt_ratio(const Int& a, const Int& b) {
  const long k = floor_half(floor_log2(a, b));
  const double r = round_quotient<double>(false, a, b, -2 * k);
  const long kk = std::clamp(k, -100000L, 100000L);
  return std::ldexp(std::sqrt(r), static_cast<int>(kk));
}

// ---- numbers A + s sqrt(W) ---------------------------------------------------------

// floor(sqrt(n)), n >= 0, by Newton's iteration on integers: from any start above
// floor(sqrt(n)) the iterates decrease strictly until they reach it.
template <class Int>
Int isqrt(const Int& n) {
  if (n.is_zero()) return n;
  // 2^b <= n < 2^(b+1): the start 2^(floor(b/2)+1) exceeds sqrt(n).
  const unsigned long b = bmp::msb(n);
  Int x = Int(1) << (b / 2 + 1);
  for (;;) {
    Int y = (x + n / x) >> 1;
    if (y >= x) return x;
    x = std::move(y);
  }
}

// The sign of A + s sqrt(W), s = +-1, W >= 0: when the two terms have opposite signs,
// the larger of A^2 and W wins.
template <class Int>
int sign_of_sum(const Int& A, int s, const Int& W) {
  const int root_sign = W.is_zero() ? 0 : s;
  const int a_sign = A.sign();
  if (root_sign == 0) return a_sign;
  if (a_sign == 0 || a_sign == root_sign) return root_sign;
  const int c = (A * A).compare(W);
  return c > 0 ? a_sign : (c < 0 ? root_sign : 0);
}

// Is (A + s sqrt(W)) / a >= 2^j?  (a > 0)
template <class Int>
bool root_at_least_pow2(const Int& A, int s, const Int& W, const Int& a, long j) {
  if (j >= 0) return sign_of_sum(Int(A - shifted(a, j)), s, W) >= 0;
  return sign_of_sum(Int(shifted(A, -j) - a), s, shifted(W, -2 * j)) >= 0;
}

// The integer e with 2^e <= v < 2^(e+1), v = (A + s sqrt(W)) / a > 0, a > 0, W >= 0.
template <class Int>
long floor_log2_root(const Int& A, int s, const Int& W, const Int& a) {
  if (W.is_zero()) return floor_log2(A, a);                       // then A > 0
  if (A.is_zero()) return floor_half(floor_log2(W, Int(a * a)));  // s > 0, v^2 = W / a^2
  const long la = static_cast<long>(bmp::msb(a));
  // m with 2^m <= max(|A|, sqrt W) < 2^(m+1), so 2^m <= |A| + sqrt W < 2^(m+2).
  const long m = std::max(static_cast<long>(bmp::msb(abs(A))), static_cast<long>(bmp::msb(W)) / 2);
  long e = 0;
  if (A.sign() == s) {
    // |A + s sqrt W| = |A| + sqrt W: v in [2^(m-la-1), 2^(m-la+2)).
    e = m - la;
  } else {
    // |A + s sqrt W| = |A^2 - W| / (|A| + sqrt W): v in (2^(n-m-la-3), 2^(n-m-la+1)).
    const Int diff = abs(Int(A * A - W));  // nonzero as v > 0
    e = static_cast<long>(bmp::msb(diff)) - m - la;
  }
  // The estimate is within 3 of the answer: settle it by exact comparisons.
  while (!root_at_least_pow2(A, s, W, a, e)) --e;
  while (root_at_least_pow2(A, s, W, a, e + 1)) ++e;
  return e;
}

// (A + s sqrt(W)) / a rounded to nearest, ties to even, into T, with gradual underflow
// and overflow to infinity; s = +-1, W >= 0, a > 0. Exact: the exponent by comparisons
// with powers of two; the mantissa y = v 2^-q by the integer square root S of the scaled
// W' = W 4^-q: when W' = S^2, y is rational and rounds by one division; otherwise
// sqrt W' lies strictly between S and S + 1, so y's integer part is that of the integer
// below A' +- sqrt W' over a', no tie is possible, and the half-way test compares
// 2 (A' +- sqrt W') with an integer through isqrt(4 W'), which is 2S or 2S + 1 by the
// remainder W' - S^2.
template <class T, class Int>
T round_root(const Int& A, int s, const Int& W, const Int& a) {
  using L = std::numeric_limits<T>;
  constexpr long precision = L::digits;
  constexpr long emin = L::min_exponent - 1;
  constexpr long emax = L::max_exponent - 1;
  const int sign = sign_of_sum(A, s, W);
  if (sign == 0) return T(0);
  // |v| = (An + sn sqrt W) / a.
  const Int An = sign > 0 ? A : Int(-A);
  const int sn = sign > 0 ? s : -s;
  const long e = floor_log2_root(An, sn, W, a);
  T magnitude = 0;
  if (e > emax) {
    magnitude = L::infinity();
  } else {
    const long q = std::max(e, emin) - (precision - 1);  // weight of the last bit
    // y = |v| 2^-q = (Ap + sn sqrt Wp) / ap, below 2^precision.
    const Int Ap = q <= 0 ? shifted(An, -q) : An;
    const Int Wp = q <= 0 ? shifted(W, -2 * q) : W;
    const Int ap = q <= 0 ? a : shifted(a, q);
    const Int S = isqrt(Wp);
    const Int rem = Wp - S * S;
    Int mantissa;
    bool up = false;
    if (rem.is_zero()) {
      const Int n = sn > 0 ? Int(Ap + S) : Int(Ap - S);  // y = n / ap exactly, n > 0
      Int r;
      bmp::divide_qr(n, ap, mantissa, r);
      r <<= 1;
      const int c = r.compare(ap);
      up = c > 0 || (c == 0 && bmp::bit_test(mantissa, 0));
    } else {
      // n = Ap + sn sqrt Wp lies in (lo, lo + 1), lo >= 0 as n > 0.
      const Int lo = sn > 0 ? Int(Ap + S) : Int(Ap - S - 1);
      mantissa = lo / ap;
      // 2n = 2 Ap + sn sqrt(4 Wp) lies in (lo2, lo2 + 1), with T2 = isqrt(4 Wp).
      const Int T2 = 2 * S + ((rem << 2) >= 4 * S + 1 ? 1 : 0);
      const Int lo2 = sn > 0 ? Int(2 * Ap + T2) : Int(2 * Ap - T2 - 1);
      // y > mantissa + 1/2  <=>  2n > (2 mantissa + 1) ap  <=>  lo2 >= (2 mantissa + 1) ap.
      up = lo2 >= (2 * mantissa + 1) * ap;
    }
    if (up) ++mantissa;
    magnitude = std::ldexp(static_cast<T>(mantissa.template convert_to<std::uint64_t>()),
                           static_cast<int>(q));
  }
  return sign < 0 ? -magnitude : magnitude;
}

// ---- exact strings -----------------------------------------------------------------

// p / q reduced, as GMP writes it: "p/q", "p" when q == 1, "-" on the numerator.
template <class Int>
std::string fraction(const Int& p, const Int& q) {  // q != 0
  Int g = bmp::gcd(abs(p), abs(q));
  Int num = p / g, den = q / g;
  if (den.sign() < 0) {
    num = -num;
    den = -den;
  }
  if (den == 1) return num.str();
  return num.str() + "/" + den.str();
}

// ---- verdicts ------------------------------------------------------------------------

// The answer for a case that is degenerate on its inputs alone (a zero direction,
// radius, normal or axis, an empty box).
template <class Verdict>
Verdict degenerate() {
  Verdict v = fresh<Verdict>();
  v.decision = Decision::boundary;
  v.boundary = BoundaryKind::degenerate;
  return v;
}

}  // namespace rayrobust::oracle::mp::detail
