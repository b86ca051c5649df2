// Checks one plane oracle's verdicts against the hand-made expectations of
// plane_oracle_cases.hpp, through both of its paths.
#pragma once

#include <gtest/gtest.h>

#include "tests/oracle/plane_oracle_cases.hpp"

namespace rayrobust::oracle::test {

// The core fields, the margin's sign, and the exact t: present and as worked out by
// hand when exact strings were requested, empty otherwise.
inline void expect_verdict(const PlaneExpectation& e, const PlaneVerdict& v, bool exact_strings) {
  expect_core(e.expected, v);
  if (e.expected.decision == Decision::hit) {
    EXPECT_GT(v.margin, 0);
  }
  if (e.expected.decision == Decision::miss) {
    EXPECT_LT(v.margin, 0);
  }
  if (exact_strings && e.extra.t_exact != "*") {
    EXPECT_EQ(v.t_exact, e.extra.t_exact);
  }
  if (!exact_strings) {
    EXPECT_TRUE(v.t_exact.empty());
  }
}

// Every hand case on the oracle `judge(ray, plane, semantics, request)`, through the
// default request and with exact strings.
template <class Judge>
void expect_plane_cases(Judge&& judge) {
  for_each_hand_case(
      plane_expectations(), both_paths,
      [&](const PlaneExpectation& e, const Request& r) {
        return judge(e.ray, e.shape, e.extra.semantics, r);
      },
      expect_verdict);
}

}  // namespace rayrobust::oracle::test
