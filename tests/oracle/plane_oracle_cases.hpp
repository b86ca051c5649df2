// Hand-made exact ray-plane / line-plane cases and their exact verdicts (worked out by
// hand from oracle/plane_verdict.hpp), shared by the tests of both plane oracles.
#pragma once

#include <climits>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "oracle/plane_verdict.hpp"
#include "rayrobust/geom/plane.hpp"
#include "tests/oracle/hand_cases.hpp"

namespace rayrobust::oracle::test {

// What a plane case has besides the core fields: its semantics (an input) and the
// exact t ("" when s == 0 or degenerate; "*": not checked, too long to write).
struct PlaneExtra {
  PlaneSemantics semantics;
  std::string t_exact;
};
using PlaneExpectation = HandCase<geom::Plane<double>, PlaneExtra>;

// The other root is not part of the plane contract's table: left unchecked.
inline std::vector<PlaneExpectation> plane_expectations() {
  using enum PlaneSemantics;
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr float nanf = std::numeric_limits<float>::quiet_NaN();
  const double p40 = std::ldexp(1.0, -40), p30 = std::ldexp(1.0, -30);
  const geom::Plane<double> z2{{0, 0, 1}, 2};
  // One case a line, as a table.
  // clang-format off
  return {
      // S = 1, O = |g| / sqrt(d^2) = 1: bucket 0.
      {"ahead", {{0, 0, 0}, {0, 0, 1}}, z2, {ray, "2"}, {Decision::hit, BoundaryKind::none, 0, 2, 2}},
      {"behind", {{0, 0, 0}, {0, 0, -1}}, z2, {ray, "-2"}, {Decision::miss, BoundaryKind::none, 0, nan, nanf}},
      {"behind_line", {{0, 0, 0}, {0, 0, -1}}, z2, {line, "-2"}, {Decision::hit, BoundaryKind::none, 0, -2, -2}},
      {"parallel", {{0, 0, 0}, {1, 0, 0}}, z2, {ray, ""}, {Decision::miss, BoundaryKind::none, 0, nan, nanf}},
      {"parallel_line", {{0, 0, 0}, {1, 0, 0}}, z2, {line, ""}, {Decision::miss, BoundaryKind::none, 0, nan, nanf}},
      {"coplanar", {{0, 0, 2}, {1, 0, 0}}, z2, {ray, ""}, {Decision::boundary, BoundaryKind::coplanar, INT_MIN, nan, nanf}},
      {"coplanar_line", {{7, 0, 2}, {1, 3, 0}}, z2, {line, ""}, {Decision::boundary, BoundaryKind::coplanar, INT_MIN, nan, nanf}},
      {"origin", {{0, 0, 2}, {0, 0, 1}}, z2, {ray, "0"}, {Decision::boundary, BoundaryKind::origin, INT_MIN, 0, 0}},
      {"origin_line", {{0, 0, 2}, {0, 0, 1}}, z2, {line, "0"}, {Decision::hit, BoundaryKind::none, 0, 0, 0}},
      {"zero_normal", {{0, 0, 0}, {0, 0, 1}}, {{0, 0, 0}, 1}, {ray, ""},
       {Decision::boundary, BoundaryKind::degenerate, INT_MIN, nan, nanf}},
      {"zero_direction", {{0, 0, 0}, {0, 0, 0}}, z2, {line, ""}, {Decision::boundary, BoundaryKind::degenerate, INT_MIN, nan, nanf}},
      // S^2 = 2^-80 / (1 + 2^-80), just below 2^-80: bucket floor(-81 / 2) = -41.
      {"sine_2^-40", {{0, 0, 0}, {1, 0, p40}}, {{0, 0, 1}, 1}, {ray, "1099511627776"},
       {Decision::hit, BoundaryKind::none, -41, std::ldexp(1.0, 40), std::ldexp(1.0f, 40)}},
      // O^2 = 2^-60 / (1 + (1 + 2^-30)^2), below 2^-61: bucket -31.
      {"origin_2^-30_off", {{0, 0, 1}, {0, 0, 1}}, {{0, 0, 1}, 1 + p30}, {ray, "1/1073741824"},
       {Decision::hit, BoundaryKind::none, -31, p30, static_cast<float>(p30)}},
      // t = 1/3, correctly rounded in each format.
      {"third", {{0, 0, 0}, {0, 0, 3}}, {{0, 0, 1}, 1}, {line, "1/3"}, {Decision::hit, BoundaryKind::none, 0, 1.0 / 3, 1.0f / 3}},
      // |n|^2 = 2^1200 overflows a double interval: exact; t = 2^1000 is infinite in float.
      {"huge", {{0, 0, 0}, {0, 0, std::ldexp(1.0, -600)}}, {{0, 0, std::ldexp(1.0, 600)}, std::ldexp(1.0, 1000)}, {ray, "*"},
       {Decision::hit, BoundaryKind::none, 0, std::ldexp(1.0, 1000), std::numeric_limits<float>::infinity()}},
  };
  // clang-format on
}

}  // namespace rayrobust::oracle::test
