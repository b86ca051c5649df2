// rayrobust/fp: the numeric layer. ULP distances, neighbours, error-free transforms
// and rounding-error bounds. Kernels read as algorithms because the floating-point
// tricks live here, each tested exhaustively or against exact arithmetic.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace rayrobust::fp {

template <class T>
concept Scalar = std::is_same_v<T, float> || std::is_same_v<T, double>;

template <Scalar T>
using Bits = std::conditional_t<std::is_same_v<T, float>, std::uint32_t, std::uint64_t>;

template <Scalar T>
inline constexpr const char* scalar_name = std::is_same_v<T, float> ? "float" : "double";

// Unit roundoff u = 2^-p (half the machine epsilon), as in Higham and pbrt-v4.
template <Scalar T>
inline constexpr T unit_roundoff = std::numeric_limits<T>::epsilon() * T(0.5);

// gamma(n) = n u / (1 - n u): the bound on the relative error of n successive
// roundings (Higham, "Accuracy and Stability of Numerical Algorithms", lemma 3.1).
template <Scalar T>
constexpr T gamma(int n) {
  return (T(n) * unit_roundoff<T>) / (T(1) - T(n) * unit_roundoff<T>);
}

// Maps a float to an integer so that integer order is float order and adjacent
// floats map to adjacent integers; -0 and +0 both map to 0.
template <Scalar T>
constexpr std::int64_t ordered(T x) {
  using B = Bits<T>;
  constexpr B sign = B(1) << (sizeof(B) * 8 - 1);
  const B b = std::bit_cast<B>(x);
  const std::int64_t magnitude = static_cast<std::int64_t>(b & ~sign);
  return (b & sign) ? -magnitude : magnitude;
}

// Number of representable values between a and b (0 when equal, -0 == +0).
// NaN gives the maximum: it is infinitely far from every answer.
template <Scalar T>
constexpr std::uint64_t ulp_distance(T a, T b) {
  if (std::isnan(a) || std::isnan(b)) return std::numeric_limits<std::uint64_t>::max();
  const std::int64_t ia = ordered(a), ib = ordered(b);
  // Subtract in unsigned arithmetic: for double, ia - ib overflows int64 across zero (from
  // -2 vs 2 on), while the distance itself, at most 2 ordered(inf), fits in 64 bits.
  const auto ua = static_cast<std::uint64_t>(ia), ub = static_cast<std::uint64_t>(ib);
  return ia > ib ? ua - ub : ub - ua;
}

// The next representable value above / below x (pbrt-v4's NextFloatUp/Down):
// +inf stays, -0 steps like +0, NaN propagates.
template <Scalar T>
constexpr T next_up(T x) {
  using B = Bits<T>;
  if (std::isinf(x) && x > 0) return x;
  if (x == T(0)) x = T(0);
  B b = std::bit_cast<B>(x);
  b = (x >= T(0)) ? b + 1 : b - 1;
  return std::isnan(x) ? x : std::bit_cast<T>(b);
}

template <Scalar T>
constexpr T next_down(T x) {
  using B = Bits<T>;
  if (std::isinf(x) && x < 0) return x;
  if (x == T(0)) x = T(-0.0);
  B b = std::bit_cast<B>(x);
  b = (x > T(0)) ? b - 1 : b + 1;
  return std::isnan(x) ? x : std::bit_cast<T>(b);
}

// The inverse of ordered(): the value with that ordered index (0 gives +0).
template <Scalar T>
constexpr T from_ordered(std::int64_t i) {
  using B = Bits<T>;
  constexpr B sign = B(1) << (sizeof(B) * 8 - 1);
  return i >= 0 ? std::bit_cast<T>(static_cast<B>(i)) : std::bit_cast<T>(static_cast<B>(-i) | sign);
}

// Steps x by k representable values (k may be negative), saturating at infinities.
template <Scalar T>
constexpr T step_ulps(T x, std::int64_t k) {
  for (; k > 0; --k) x = next_up(x);
  for (; k < 0; ++k) x = next_down(x);
  return x;
}

// Error-free transforms: the rounded result and its exact rounding error.
template <Scalar T>
struct Expansion2 {
  T hi, lo;  // hi + lo is exact; |lo| <= ulp(hi)/2
};

// Knuth's TwoSum: a + b = hi + lo exactly, for any finite a, b.
template <Scalar T>
constexpr Expansion2<T> two_sum(T a, T b) {
  const T s = a + b;
  const T bb = s - a;
  const T err = (a - (s - bb)) + (b - bb);
  return {s, err};
}

// Dekker's split and TwoProduct (no FMA needed, so results do not depend on
// -mfma): a * b = hi + lo exactly, barring overflow and underflow.
template <Scalar T>
constexpr Expansion2<T> split(T a) {
  constexpr T factor = std::is_same_v<T, float> ? T(4097) : T(134217729);  // 2^ceil(p/2) + 1
  const T c = factor * a;
  const T hi = c - (c - a);
  return {hi, a - hi};
}

template <Scalar T>
constexpr Expansion2<T> two_prod(T a, T b) {
  const T p = a * b;
  const auto [ah, al] = split(a);
  const auto [bh, bl] = split(b);
  const T err = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
  return {p, err};
}

// Sums n terms into a nonoverlapping expansion (Shewchuk's Grow-Expansion) and
// returns the components, smallest first. Exact barring overflow.
template <Scalar T, std::size_t N>
constexpr std::array<T, N> exact_sum(const std::array<T, N>& terms) {
  std::array<T, N> e{};
  std::size_t count = 0;
  for (T b : terms) {
    T q = b;
    for (std::size_t i = 0; i < count; ++i) {
      const auto [s, err] = two_sum(q, e[i]);
      e[i] = err;
      q = s;
    }
    e[count++] = q;
  }
  return e;
}

// a*b - c*d, with its sign exact and its value within one rounding, barring
// overflow and underflow of the products (for float, the sign is exact for all finite
// inputs). Used where pbrt-v4 falls back to double precision: here the fallback works
// for double too.
template <Scalar T>
constexpr T difference_of_products_exact(T a, T b, T c, T d) {
  if constexpr (std::is_same_v<T, float>) {
    // float products are exact in double (24 + 24 < 53 bits, and no float product
    // leaves double's normal range), so the double difference has the exact sign.
    const double difference = double(a) * double(b) - double(c) * double(d);
    const float rounded = static_cast<float>(difference);
    // A difference below float's subnormals (from normal products as large as 2^-104)
    // would round to zero and lose its sign: return the smallest float of that sign.
    if (rounded == 0.0f && difference != 0.0)
      return difference > 0.0 ? std::numeric_limits<float>::denorm_min()
                              : -std::numeric_limits<float>::denorm_min();
    return rounded;
  } else {
    const auto ab = two_prod(a, b);
    const auto cd = two_prod(c, d);
    const auto e = exact_sum<T, 4>({ab.lo, -cd.lo, ab.hi, -cd.hi});
    // Nonoverlapping components: summing smallest first keeps the sign of the
    // largest nonzero one, and the result is zero only if all are.
    T sum = T(0);
    for (T x : e) sum += x;
    return sum;
  }
}

// True when x is finite and not subnormal (or zero): the inputs on which the
// error-free transforms above are exact.
template <Scalar T>
constexpr bool is_normal_or_zero(T x) {
  return x == T(0) || std::isnormal(x);
}

}  // namespace rayrobust::fp
