// What the oracle agreement tests share: bit-identity of rounded values, and the check
// that two verdicts agree on every VerdictCore field that is part of the contract (the
// display-only margin and the filter_decided statistic are not). Assertions are
// RC_ASSERT: rapidcheck prints the case each test logs before judging it.
#pragma once

#include <rapidcheck.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <initializer_list>

#include "oracle/verdict.hpp"

namespace rayrobust::oracle::test {

// Bit-identical (signed zeros told apart), or both NaN.
inline bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
inline bool same(float a, float b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

inline void assert_same_core(const VerdictCore& expected, const VerdictCore& actual) {
  RC_ASSERT(expected.decision == actual.decision);
  RC_ASSERT(expected.boundary == actual.boundary);
  RC_ASSERT(expected.margin_bucket == actual.margin_bucket);
  RC_ASSERT(same(expected.t_double, actual.t_double));
  RC_ASSERT(same(expected.t_float, actual.t_float));
  RC_ASSERT(same(expected.other_double, actual.other_double));
  RC_ASSERT(same(expected.other_float, actual.other_float));
}

// `expected` against each of `others`: the core fields, then the family's own through
// `same_extras(expected, other)` (which asserts).
template <class Verdict, class SameExtras>
void assert_agreement(const Verdict& expected, std::initializer_list<const Verdict*> others,
                      SameExtras&& same_extras) {
  for (const Verdict* v : others) {
    assert_same_core(expected, *v);
    same_extras(expected, *v);
  }
}

}  // namespace rayrobust::oracle::test
