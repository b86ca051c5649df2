// The culling claim conservative tried on a family's generated cases, for the
// bounding-volume kernel tests (obb_test.cpp, kdop_test.cpp): every case of class `cls`
// that the oracle finds met ahead (a hit, or a touch it counts: verify::conservative_verdict)
// must be hit by `robust`, and each of `losers` (the textbook form, the deliberately wrong
// variant) must lose at least one of them, so that the class is shown to reach the
// roundings the robust form covers.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "rayrobust/verify/claim_check.hpp"

namespace rayrobust::test {

template <class Spec, class T, class Robust, class... Losers>
void expect_conservative_on(std::string_view cls, Robust robust, Losers... losers) {
  int met = 0;
  std::array<int, sizeof...(Losers)> lost{};
  for (std::uint64_t i = 0; i < 3000; ++i) {
    const auto c = Spec::template generate<T>(1, std::string(cls), i);
    const auto truth = Spec::judge(c, false);
    const auto answer = robust(c.ray, Spec::primitive(c));
    const auto missed =
        verify::conservative_verdict(truth, answer, Spec::classify(truth, answer).outcome);
    if (!missed) continue;
    ++met;
    ASSERT_FALSE(*missed) << cls << " case " << i;
    std::size_t k = 0;
    ((lost[k++] += !losers(c.ray, Spec::primitive(c)).hit), ...);
  }
  EXPECT_GT(met, 1000) << cls;
  for (const int n : lost) EXPECT_GT(n, 0) << cls;
}

}  // namespace rayrobust::test
