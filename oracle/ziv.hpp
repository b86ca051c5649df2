// Correct rounding after Ziv, written once for every exact stage that rounds (the Mpzf
// ring in filter.hpp, the fixed-point ring in fixed_ring.hpp): a candidate within an ulp
// or two, then exact signs of the value against the rounding midpoints beside it.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <type_traits>

namespace rayrobust::oracle::ziv {

// Whether x's last significand bit is 0 (the tie-breaking rule's "even").
template <class T>
bool even(T x) {
  using Bits = std::conditional_t<std::is_same_v<T, float>, std::uint32_t, std::uint64_t>;
  return (std::bit_cast<Bits>(x) & 1) == 0;
}

// Correct rounding (to nearest, ties to even) of an exact value v to T: from a candidate c
// within an ulp or two, the exact sign of v against the midpoints beside it moves c one
// step at a time. side(a, b) is sign(v - (a + b) / 2) for adjacent a < b, as an int, or as
// a std::optional<int> that is empty where the exact stage cannot tell (its buffer would
// overflow). nullopt when c is not a normal T well inside the range (subnormals,
// overflow) or side could not tell: the caller rounds the rational then, as MPFR does with
// T's exponent range.
template <class T, class Side>
std::optional<T> round(T c, Side&& side) {
  constexpr T big = std::numeric_limits<T>::max() / 4;
  const auto sign = [&](T a, T b) -> std::optional<int> { return side(a, b); };
  for (int step = 0; step < 8; ++step) {
    if (!std::isnormal(c) || std::abs(c) > big || !std::isnormal(c / 4)) return std::nullopt;
    const T up = std::nextafter(c, std::numeric_limits<T>::infinity());
    const std::optional<int> above = sign(c, up);
    if (!above) return std::nullopt;
    if (*above > 0) {
      c = up;
      continue;
    }
    if (*above == 0) return even(c) ? c : up;
    const T down = std::nextafter(c, -std::numeric_limits<T>::infinity());
    const std::optional<int> below = sign(down, c);
    if (!below) return std::nullopt;
    if (*below < 0) {
      c = down;
      continue;
    }
    if (*below == 0) return even(c) ? c : down;
    return c;
  }
  return std::nullopt;
}

}  // namespace rayrobust::oracle::ziv
