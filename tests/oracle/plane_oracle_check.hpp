// Checks one oracle's verdict against a hand-made expectation (plane_oracle_cases.hpp).
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "tests/oracle/plane_oracle_cases.hpp"

namespace rayrobust::oracle::test {

inline bool same_bits(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
inline bool same_bits(float a, float b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}

inline void expect_verdict(const PlaneExpectation& e, const PlaneVerdict& v, bool exact_strings) {
  SCOPED_TRACE(e.name + (exact_strings ? " (exact strings)" : ""));
  EXPECT_EQ(v.decision, e.decision);
  EXPECT_EQ(v.boundary, e.boundary);
  EXPECT_EQ(v.margin_bucket, e.bucket);
  EXPECT_TRUE(same_bits(v.t_double, e.t_double)) << v.t_double << " vs " << e.t_double;
  EXPECT_TRUE(same_bits(v.t_float, e.t_float)) << v.t_float << " vs " << e.t_float;
  if (e.decision == Decision::hit) {
    EXPECT_GT(v.margin, 0);
  }
  if (e.decision == Decision::miss) {
    EXPECT_LT(v.margin, 0);
  }
  if (exact_strings && e.t_exact != "*") {
    EXPECT_EQ(v.t_exact, e.t_exact);
  }
  if (!exact_strings) {
    EXPECT_TRUE(v.t_exact.empty());
  }
}

}  // namespace rayrobust::oracle::test
