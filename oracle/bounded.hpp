// The first filter: floating-point arithmetic that carries a bound on its own error, so
// that a sign, a margin bucket or a correct rounding is settled without switching the
// rounding mode (as intervals must, twice per case) and, in long double, with 11 bits
// beyond a double for t.
//
// Bounded<F> holds v and e with |v - x| <= e for the exact value x. Each operation rounds v
// to nearest (unit roundoff u = 2^-53 for double, 2^-64 for x86-64 long double:
// |fl(s) - s| <= u |fl(s)|, Higham, "Accuracy and Stability of Numerical Algorithms", 2nd
// ed., Thm 2.3) and propagates the bound by the first-order rules plus their second-order
// terms:
//   a + b:  e_a + e_b + u |v|
//   a b:    |a| e_b + |b| e_a + e_a e_b + u |v|
//   a / b:  (e_a + |v| e_b) / (|b| - e_b) + u |v|      (|b| > e_b, else unbounded)
//   sqrt a: e_a / sqrt(a), or sqrt(e_a) where that is smaller, + u sqrt(a)
// Each bound is itself computed in F, to nearest: it is scaled up by 1 + 2^-40 afterwards
// (a few roundings of at most u each cannot undo that), and a divisor bound down by as
// much. Static<F> (below) is the cheaper form for the polynomial part of a decision.
// Inputs are doubles, exact in F. In long double the oracles' quantities (degree at most 8
// in them) can neither overflow nor underflow (its range is 2^+-16382); in double the
// caller lifts only inputs in [2^-100, 2^100] or zero (`liftable`), for which they cannot
// either. An unknown or unbounded error (NaN or infinite e) settles nothing.
//
// The decision procedures are templates over the number type: these types run them first,
// then intervals where they cannot settle, then the ring (filter.hpp). tests/oracle/
// bounded_test.cpp checks every bound against exact rationals.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <type_traits>

namespace rayrobust::oracle::bounded {

static_assert(std::numeric_limits<long double>::digits >= 64,
              "the bounds assume 64-bit long double significands (x86-64)");

// u, the unit roundoff of F; the factors that absorb the roundings of a bound's own
// computation.
template <class F>
inline constexpr F unit = F(1) / F(std::uint64_t{1} << (std::numeric_limits<F>::digits - 1)) / 2;
template <class F>
inline constexpr F up = 1 + F(0x1p-40);
template <class F>
inline constexpr F down = 1 - F(0x1p-40);

namespace detail {
// floor(log2 x) for a normal x > 0: from the bits (no libm call), for double and for x86-64's
// 80-bit long double (its sign and 15-bit exponent in the 16 bits above the 64-bit
// significand, biased by 16383).
template <class F>
[[gnu::always_inline]] inline int binade(F x) {
  if constexpr (std::is_same_v<F, double>) {
    return int((std::bit_cast<std::uint64_t>(x) >> 52) & 0x7ff) - 1023;
  } else if constexpr (std::is_same_v<F, long double> &&
                       std::numeric_limits<long double>::digits == 64 &&
                       sizeof(long double) == 16) {
    struct Bits {
      std::uint64_t significand;
      std::uint16_t sign_exponent;
      unsigned char padding[6];  // unspecified bits: read as bytes only, never
    };
    return int(std::bit_cast<Bits>(x).sign_exponent & 0x7fff) - 16383;
  } else {
    return std::ilogb(x);
  }
}
// 2^k in F, exact for |k| <= 2044, from the bits of two normal doubles.
template <class F>
[[gnu::always_inline]] inline F pow2(int k) {
  const auto p = [](int j) { return std::bit_cast<double>(std::uint64_t(j + 1023) << 52); };
  return F(p(k / 2)) * F(p(k - k / 2));
}
}  // namespace detail

// --- A value and a bound on its error --------------------------------------------------
template <class F>
struct Bounded {
  F v = 0, e = 0;
  Bounded() = default;
  explicit Bounded(double x) : v(x) {}  // exact
  Bounded(F value, F error) : v(value), e(error) {}
};

template <class F>
[[gnu::always_inline]] inline Bounded<F> operator-(const Bounded<F>& a) {
  return {-a.v, a.e};
}
template <class F>
[[gnu::always_inline]] inline Bounded<F> operator+(const Bounded<F>& a, const Bounded<F>& b) {
  const F v = a.v + b.v;
  return {v, (a.e + b.e + unit<F> * std::abs(v)) * up<F>};
}
template <class F>
[[gnu::always_inline]] inline Bounded<F> operator-(const Bounded<F>& a, const Bounded<F>& b) {
  return a + (-b);
}
template <class F>
[[gnu::always_inline]] inline Bounded<F> operator*(const Bounded<F>& a, const Bounded<F>& b) {
  const F v = a.v * b.v;
  return {v,
          (std::abs(a.v) * b.e + std::abs(b.v) * a.e + a.e * b.e + unit<F> * std::abs(v)) * up<F>};
}
// By a small integer (1, 2, -1): exact.
template <class F>
[[gnu::always_inline]] inline Bounded<F> operator*(int s, const Bounded<F>& a) {
  return {F(s) * a.v, F(std::abs(s)) * a.e};
}
template <class F>
[[gnu::always_inline]] inline Bounded<F> operator/(const Bounded<F>& a, const Bounded<F>& b) {
  const F v = a.v / b.v;
  const F gap = (std::abs(b.v) - b.e) * down<F>;  // below |B| for every B allowed
  if (!(gap > 0)) return {v, std::numeric_limits<F>::infinity()};
  return {v, ((a.e + std::abs(v) * b.e) / gap + unit<F> * std::abs(v)) * up<F>};
}
template <class F>
[[gnu::always_inline]] inline Bounded<F> sqrt(const Bounded<F>& a) {
  if (!(a.v > 0)) return {F(0), std::sqrt(a.e + std::abs(a.v)) * up<F>};  // 0 <= x <= e + |v|
  const F s = std::sqrt(a.v);
  return {s, (std::min(a.e / s, std::sqrt(a.e)) + unit<F> * s) * up<F>};
}

template <class F>
[[gnu::always_inline]] inline std::optional<int> sign_of(const Bounded<F>& x) {
  if (x.e == 0) return (x.v > 0) - (x.v < 0);  // exact
  if (std::abs(x.v) > x.e) return x.v > 0 ? 1 : -1;
  return std::nullopt;  // also for a NaN or infinite bound
}
// floor(log2 |x|) where every value within the bound has it.
template <class F>
[[gnu::always_inline]] inline std::optional<int> bucket_of(const Bounded<F>& x) {
  const F lo = (std::abs(x.v) - x.e) * down<F>, hi = (std::abs(x.v) + x.e) * up<F>;
  if (!(lo > 0) || !std::isfinite(hi) || !std::isnormal(lo)) return std::nullopt;
  const int b = detail::binade(lo);
  if (b != detail::binade(hi)) return std::nullopt;
  return b;
}

// Of a quotient num / den (den's enclosure excluding 0), as a procedure over several number
// types reads it.
template <class F>
[[gnu::always_inline]] inline std::optional<int> bucket_of(const Bounded<F>& num,
                                                           const Bounded<F>& den) {
  return bucket_of(num / den);
}
// For display only.
template <class F>
[[gnu::always_inline]] inline double approx(const Bounded<F>& num, const Bounded<F>& den) {
  return static_cast<double>(num.v / den.v);
}

// x correctly rounded to T (to nearest, ties to even) where every value within the bound
// rounds alike: c = RN(v) is the answer when v is farther than e from both midpoints
// beside c; nullopt otherwise, or where c is not a normal T well inside the range. F must
// hold the midpoints of T exactly (long double for double, double or wider for float).
template <class T, class F>
[[gnu::always_inline]] inline std::optional<T> rounded(const Bounded<F>& x) {
  static_assert(std::numeric_limits<F>::digits > std::numeric_limits<T>::digits);
  if (x.e == 0 && x.v == 0) return T(0);  // an exact zero is +0
  constexpr T big = std::numeric_limits<T>::max() / 4;
  const T c = static_cast<T>(x.v);
  if (!std::isnormal(c) || std::abs(c) > big || !std::isnormal(c / 4) || !std::isfinite(x.e))
    return std::nullopt;
  // The midpoints beside c: half the gap above |c| and below it (halved at a power of 2).
  using Bits = std::conditional_t<std::is_same_v<T, float>, std::uint32_t, std::uint64_t>;
  constexpr int fraction_bits = std::numeric_limits<T>::digits - 1;
  const Bits bits = std::bit_cast<Bits>(std::abs(c));
  const int exponent = int(bits >> fraction_bits) - std::numeric_limits<T>::max_exponent + 1;
  const F half_gap = detail::pow2<F>(exponent - fraction_bits - 1);  // ulp(c) / 2
  const bool power = (bits & ((Bits{1} << fraction_bits) - 1)) == 0;
  const F half_gap_in = power ? half_gap / 2 : half_gap;
  const F lc = c;
  const F above = c > 0 ? lc + half_gap : lc + half_gap_in;
  const F below = c > 0 ? lc - half_gap_in : lc - half_gap;  // both exact
  if (x.v - below > x.e && above - x.v > x.e) return c;      // differences exact (Sterbenz)
  return std::nullopt;
}

// --- A value, its magnitude and its depth (the decisions' cheap form) -------------------
// For a polynomial evaluated by + - x in F from exact inputs, the computed value is within
// gamma_d M of the exact one, M the same polynomial on the inputs' absolute values with
// every - read as +, d the depth counted as below (Higham, ch. 3, gamma_d = d u / (1 - d u)):
// a sum has depth max + 1, a product the sum + 1, an input 0. m, M computed the same way,
// is at least (1 - gamma_d) M, so the error is at most gamma_d / (1 - gamma_d) m, within
// d u (1 + 2^-40) m for the depths here (d u < 2^-45). Two flops an operation, against
// the six to ten of Bounded; converted to Bounded (`bounded`) for quotients and roots.
// In double it holds only where nothing underflows: the caller lifts into it only inputs
// within [2^-100, 2^100] (or zero), whose products to degree 8 stay normal.
template <class F>
struct Static {
  F v = 0, m = 0;
  int d = 0;
  Static() = default;
  explicit Static(double x) : v(x), m(std::abs(x)) {}
  Static(F value, F magnitude, int depth) : v(value), m(magnitude), d(depth) {}
  F error() const { return d == 0 ? F(0) : m * (F(d) * unit<F> * up<F>); }
};
template <class F>
[[gnu::always_inline]] inline Static<F> operator-(const Static<F>& a) {
  return {-a.v, a.m, a.d};
}
template <class F>
[[gnu::always_inline]] inline Static<F> operator+(const Static<F>& a, const Static<F>& b) {
  return {a.v + b.v, a.m + b.m, std::max(a.d, b.d) + 1};
}
template <class F>
[[gnu::always_inline]] inline Static<F> operator-(const Static<F>& a, const Static<F>& b) {
  return {a.v - b.v, a.m + b.m, std::max(a.d, b.d) + 1};
}
template <class F>
[[gnu::always_inline]] inline Static<F> operator*(const Static<F>& a, const Static<F>& b) {
  return {a.v * b.v, a.m * b.m, a.d + b.d + 1};
}
// a - b for inputs a and b (depth 0): the rounded difference is within u of itself, so
// it gets its own magnitude, |a - b| (1 + 2u), rather than |a| + |b| (a far centre or
// origin would otherwise widen every bound after it).
template <class F>
[[gnu::always_inline]] inline Static<F> input_difference(const Static<F>& a, const Static<F>& b) {
  if (a.d != 0 || b.d != 0) return a - b;
  const F v = a.v - b.v;
  return {v, std::abs(v) * (1 + 2 * unit<F>), 1};
}
template <class F>
[[gnu::always_inline]] inline Bounded<F> bounded(const Static<F>& x) {
  return {x.v, x.error()};
}
template <class F>
[[gnu::always_inline]] inline std::optional<int> sign_of(const Static<F>& x) {
  return sign_of(bounded(x));
}
template <class F>
[[gnu::always_inline]] inline std::optional<int> bucket_of(const Static<F>& num,
                                                           const Static<F>& den) {
  return bucket_of(bounded(num) / bounded(den));
}
// For display only.
template <class F>
[[gnu::always_inline]] inline double approx(const Static<F>& num, const Static<F>& den) {
  return static_cast<double>(num.v / den.v);
}
// Whether x may be lifted into Static<double>.
[[gnu::always_inline]] inline bool liftable(double x) {
  const double a = std::abs(x);
  return a == 0 || (a >= 0x1p-100 && a <= 0x1p100);
}

}  // namespace rayrobust::oracle::bounded
