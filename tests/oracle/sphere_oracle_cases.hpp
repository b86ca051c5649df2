// Hand-made exact ray-sphere cases and their whole verdicts (oracle/sphere_verdict.hpp),
// every value worked out by hand, shared by the tests of both sphere oracles: one
// table, checked on the primary and on the independent oracle alike.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include "oracle/sphere_verdict.hpp"
#include "rayrobust/geom/sphere.hpp"
#include "tests/oracle/hand_cases.hpp"

namespace rayrobust::oracle::test {

// What a sphere case expects besides the core fields: the root taken (1 near, 2 far,
// 0 none), the display margin (exact for these small cases) and X and Z as reduced
// fractions, when exact strings are requested ("" when there are none).
struct SphereExtra {
  int root;
  double margin;
  std::string x_exact, z_exact;
};
using SphereCase = HandCase<geom::Sphere<double>, SphereExtra>;

// Rays along the z axis at the unit sphere unless said otherwise; a = |u|^2, h = u.(p - c),
// k = |p - c|^2 - r^2, Q = h^2 - a k; X = -h / a and Z = Q / a^2; D = Q / (a r^2) and
// O = k / r^2, whose smaller magnitude is the margin of a hit from outside.
inline std::vector<SphereCase> sphere_cases() {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr float nanf = std::numeric_limits<float>::quiet_NaN();
  constexpr int zero = zero_margin_bucket;
  const geom::Sphere<double> unit{{0, 0, 0}, 1};
  const auto no_radius = [](const geom::Vec3<double>& c) { return geom::Sphere<double>{c, 0}; };
  using D = Decision;
  using B = BoundaryKind;
  // One case a line, as a table.
  // clang-format off
  return {
      // h = -2, k = 3, Q = 1: roots 1 and 3; D = 1, O = 3, min 1 -> bucket 0.
      {"near_root_from_outside", {{0, 0, -2}, {0, 0, 1}}, unit, {1, 1, "2", "1"},
       {D::hit, B::none, 0, 1, 1, 3, 3}},
      // From the centre: roots -1 and 1; O = -1 -> margin +1, bucket 0.
      {"far_root_from_the_centre", {{0, 0, 0}, {0, 0, 1}}, unit, {2, 1, "0", "1"},
       {D::hit, B::none, 0, 1, 1, -1, -1}},
      // From (0, 0, 1/2): h = 1/2, k = -3/4; X = -1/2, Z = 1: roots -3/2 and 1/2; |O| = 3/4.
      {"far_root_from_inside", {{0, 0, 0.5}, {0, 0, 1}}, unit, {2, 0.75, "-1/2", "1"},
       {D::hit, B::none, -1, 0.5, 0.5, -1.5, -1.5}},
      // (0, 1, -2) touches at (0, 1, 0): h = -2, k = 4, Q = 0; t = X = 2.
      {"tangent", {{0, 1, -2}, {0, 0, 1}}, unit, {0, 0, "2", "0"},
       {D::boundary, B::tangent, zero, 2, 2, 2, 2}},
      // (0, 1, 2): the double root X = -2 is behind; O = 4 -> margin -4, bucket 2.
      {"tangent_behind", {{0, 1, 2}, {0, 0, 1}}, unit, {0, -4, "-2", "0"},
       {D::miss, B::none, 2, nan, nanf, -2, -2}},
      // (0, 2, -2): h = -2, k = 7, Q = 4 - 7 = -3: D = -3 -> bucket 1; no roots.
      {"negative_discriminant", {{0, 2, -2}, {0, 0, 1}}, unit, {0, -3, "", ""},
       {D::miss, B::none, 1, nan, nanf, nan, nanf}},
      // (0, 0, 2): roots -3 and -1; O = 3 -> margin -3, bucket 1. The contract names no
      // other root for this miss: it is the far root X + sqrt(Z), nearest t = 0 (the
      // choice the primary oracle documents).
      {"sphere_behind", {{0, 0, 2}, {0, 0, 1}}, unit, {0, -3, "-2", "1"},
       {D::miss, B::none, 1, nan, nanf, -1, -1}},
      // (0, 0, -1): k = 0; t = +0, the other root 2X = 2.
      {"origin_on_the_surface", {{0, 0, -1}, {0, 0, 1}}, unit, {0, 0, "1", "1"},
       {D::boundary, B::origin, zero, 0, 0, 2, 2}},
      // r == 0 or u == 0: degenerate, no roots and no strings.
      {"zero_radius_on_the_line", {{0, 0, -2}, {0, 0, 1}}, no_radius({0, 0, 0}), {0, 0, "", ""},
       {D::boundary, B::degenerate, zero, nan, nanf, nan, nanf}},
      {"zero_radius_at_the_origin", {{0, 0, 0}, {0, 0, 1}}, no_radius({0, 0, 0}), {0, 0, "", ""},
       {D::boundary, B::degenerate, zero, nan, nanf, nan, nanf}},
      {"zero_direction_outside", {{0, 0, -2}, {0, 0, 0}}, unit, {0, 0, "", ""},
       {D::boundary, B::degenerate, zero, nan, nanf, nan, nanf}},
      {"zero_direction_inside", {{0, 0, 0}, {0, 0, 0}}, unit, {0, 0, "", ""},
       {D::boundary, B::degenerate, zero, nan, nanf, nan, nanf}},
      {"zero_direction_on_it", {{0, 0, -1}, {-0.0, 0, 0}}, unit, {0, 0, "", ""},
       {D::boundary, B::degenerate, zero, nan, nanf, nan, nanf}},
  };
  // clang-format on
}

// Every hand case on the oracle `judge(ray, sphere, request)`, through the default
// request and with exact strings: the core fields, the root, the margin, and X and Z
// (present only when asked for).
template <class Judge>
void expect_sphere_cases(Judge&& judge) {
  for_each_hand_case(
      sphere_cases(), both_paths,
      [&](const SphereCase& c, const Request& r) { return judge(c.ray, c.shape, r); },
      [](const SphereCase& c, const SphereVerdict& v, bool exact) {
        expect_core(c.expected, v);
        EXPECT_EQ(v.root, c.extra.root);
        EXPECT_EQ(v.margin, c.extra.margin);
        EXPECT_EQ(v.x_exact, exact ? c.extra.x_exact : "");
        EXPECT_EQ(v.z_exact, exact ? c.extra.z_exact : "");
      });
}

}  // namespace rayrobust::oracle::test
