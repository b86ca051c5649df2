// What a fuzz target tells the build about its input (replay_main.cpp --describe writes it
// beside the target as <target>.options and <target>.dict, the OSS-Fuzz layout): the
// longest input its decoder reads (libFuzzer's max_len) and a dictionary of the byte
// strings that matter to it. Each target defines rayrobust::fuzz::describe().
//
// The dictionary's values are where floating-point code turns: signed zeros, powers of two
// (the unit roundoff and epsilon, 2^digits where integers stop being exact, the square
// roots of the smallest normal and of overflow), one and two ULPs around 1, 1/2 and 2, the
// subnormals' ends, the smallest and largest normals, infinities and NaNs (quiet,
// signalling, negative, with a payload). The family targets read them as the raw bytes of
// a float or a double (Bytes::take, little-endian); the readers as the text of a case file.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "rayrobust/fp/fp.hpp"

namespace rayrobust::fuzz {

struct Description {
  std::size_t max_len;     // the longest input the decoder reads
  std::string dictionary;  // libFuzzer's -dict= format, one `name="bytes"` per line
};
Description describe();

template <fp::Scalar T>
struct MagicValue {
  std::string name;
  T value;
};

template <fp::Scalar T>
std::vector<MagicValue<T>> magic_values() {
  using L = std::numeric_limits<T>;
  const auto two_to = [](int e) { return std::ldexp(T(1), e); };
  const int digits = L::digits, min_e = L::min_exponent - 1, max_e = L::max_exponent - 1;
  std::vector<MagicValue<T>> positive = {
      {"denorm_min", L::denorm_min()},
      {"denorm_min_times_2", 2 * L::denorm_min()},
      {"max_subnormal", fp::next_down(L::min())},
      {"min_normal", L::min()},
      {"min_normal_next_up", fp::next_up(L::min())},
      {"sqrt_min_normal", two_to(min_e / 2)},
      {"unit_roundoff", two_to(-digits)},
      {"epsilon", L::epsilon()},
      {"quarter", two_to(-2)},
      {"half", two_to(-1)},
      {"half_next_up", fp::next_up(T(0.5))},
      {"one_prev_2", fp::step_ulps(T(1), -2)},
      {"one_prev", fp::next_down(T(1))},
      {"one", T(1)},
      {"one_next", fp::next_up(T(1))},
      {"one_next_2", fp::step_ulps(T(1), 2)},
      {"two_prev", fp::next_down(T(2))},
      {"two", T(2)},
      {"four", T(4)},
      {"two_to_digits_minus_1", two_to(digits - 1)},
      {"two_to_digits", two_to(digits)},
      {"sqrt_overflow", two_to((max_e + 1) / 2)},
      {"max_power_of_two", two_to(max_e)},
      {"max_prev", fp::next_down(L::max())},
      {"max", L::max()},
      {"infinity", L::infinity()},
  };
  std::vector<MagicValue<T>> out = {{"zero", T(0)}, {"negative_zero", T(-0.0)}};
  for (const auto& m : positive) {
    out.push_back(m);
    out.push_back({"negative_" + m.name, -m.value});
  }
  using Bits = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
  const T quiet = L::quiet_NaN();
  out.push_back({"quiet_nan", quiet});
  out.push_back({"negative_quiet_nan", -quiet});
  out.push_back({"signaling_nan", L::signaling_NaN()});
  out.push_back({"nan_payload_1", std::bit_cast<T>(std::bit_cast<Bits>(quiet) | Bits(1))});
  return out;
}

// One dictionary line, `name="..."`: every byte of `bytes` escaped as \xHH, or, for `text`,
// only the quote, the backslash and the unprintable ones.
inline std::string dictionary_entry(const std::string& name, const std::string& bytes,
                                    bool text = false) {
  std::string line = name + "=\"";
  char hex[5];
  for (const unsigned char b : bytes) {
    if (text && b >= 0x20 && b < 0x7F && b != '"' && b != '\\') {
      line += static_cast<char>(b);
    } else {
      std::snprintf(hex, sizeof hex, "\\x%02X", b);
      line += hex;
    }
  }
  return line + "\"\n";
}

// The magic values of float and double as the bytes the family targets read.
inline std::string scalar_dictionary() {
  std::string dict =
      "# The magic values of float and double, as the little-endian bytes of the raw input\n"
      "# (fuzz/fuzz_dictionary.hpp).\n";
  const auto add = [&](const char* scalar, const auto& values) {
    for (const auto& m : values) {
      std::string bytes(sizeof m.value, '\0');
      std::memcpy(bytes.data(), &m.value, sizeof m.value);
      dict += dictionary_entry(std::string(scalar) + "_" + m.name, bytes);
    }
  };
  add("float", magic_values<float>());
  add("double", magic_values<double>());
  return dict;
}

}  // namespace rayrobust::fuzz
