// Hand-made ray-quadric cases with their exact verdicts (oracle/quadric_verdict.hpp),
// worked out on paper; both quadric oracles' tests run them. Helpers for
// quadric_oracle_test.cpp and quadric_oracle_mp_test.cpp.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "oracle/quadric_verdict.hpp"
#include "rayrobust/geom/quadric.hpp"
#include "tests/oracle/hand_cases.hpp"

namespace rayrobust::oracle::testing {

// A quadric case expects, besides the core fields, its root (1 or 2, 0 when none).
using QuadricCase = oracle::test::HandCase<geom::Quadric<double>, int>;

inline geom::Quadric<double> quadric(double A, double B, double C, double G, double H, double J,
                                     double K) {
  geom::Quadric<double> q;
  q.A = A;
  q.B = B;
  q.C = C;
  q.G = G;
  q.H = H;
  q.J = J;
  q.K = K;
  return q;
}

inline std::vector<QuadricCase> hand_cases() {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr float nanf = std::numeric_limits<float>::quiet_NaN();
  constexpr int zero = zero_margin_bucket;
  const auto sphere = quadric(1, 1, 1, 0, 0, 0, -1);
  const auto plane = quadric(0, 0, 0, 0, 0, 1, 0);
  const auto degenerate_nudged = quadric(2, -2, 2, -6, -4, -2, 3);
  const double near2 = static_cast<double>(2.0L - std::sqrt(2.0L));
  const double far2 = static_cast<double>(2.0L + std::sqrt(2.0L));
  const float near2f = static_cast<float>(2.0L - std::sqrt(2.0L));
  const float far2f = static_cast<float>(2.0L + std::sqrt(2.0L));
  using D = Decision;
  using B = BoundaryKind;
  // One case a line, as a table.
  // clang-format off
  return {
      // a = 1, b = -4, c = 3: roots 1, 3; N = 4 / 28, O = 3 / 5: bucket of 1/7.
      {"sphere_ahead", {{0, 0, -2}, {0, 0, 1}}, sphere, 1, {D::hit, B::none, -3, 1, 1, 3, 3}},
      // c = -1, S_c = 1: O = -1.
      {"sphere_inside", {{0, 0, 0}, {0, 0, 1}}, sphere, 2, {D::hit, B::none, 0, 1, 1, -1, -1}},
      {"sphere_behind", {{0, 0, 2}, {0, 0, 1}}, sphere, 0, {D::miss, B::none, -1, nan, nanf, -1, -1}},
      // a = 1, b = -4, c = 7: disc = -12, N = -12 / 44.
      {"sphere_beside", {{0, 2, -2}, {0, 0, 1}}, sphere, 0, {D::miss, B::none, -2, nan, nanf, nan, nanf}},
      {"tangent", {{0, 1, -2}, {0, 0, 1}}, sphere, 0, {D::boundary, B::tangent, zero, 2, 2, 2, 2}},
      // c = 4, S_c = 6.
      {"tangent_behind", {{0, 1, 2}, {0, 0, 1}}, sphere, 0, {D::miss, B::none, -1, nan, nanf, -2, -2}},
      {"origin_on_surface", {{0, 0, -1}, {0, 0, 1}}, sphere, 0, {D::boundary, B::origin, zero, 0, 0, 2, 2}},
      {"origin_on_surface_out", {{0, 0, -1}, {0, 0, -1}}, sphere, 0, {D::boundary, B::origin, zero, 0, 0, -2, -2}},
      // x^2 + y^2 + z^2 = 2: roots 2 -+ sqrt(2), rounded; N = 8 / 24, O = 2 / 6.
      {"irrational_roots", {{0, 0, -2}, {0, 0, 1}}, quadric(1, 1, 1, 0, 0, 0, -2), 1, {D::hit, B::none, -2, near2, near2f, far2, far2f}},
      // -x^2 + y^2 + z^2 + 1 (a < 0): a = -1, b = 6, c = -8, roots 2, 4; N = 4 / 68, O = -8 / 10.
      {"negative_a", {{-3, 0, 0}, {1, 0, 0}}, quadric(-1, 1, 1, 0, 0, 0, 1), 1, {D::hit, B::none, -5, 2, 2, 4, 4}},
      // Linear: b = 1, c = -2; O = -1, L = 1.
      {"plane_ahead", {{0, 0, -2}, {0, 0, 1}}, plane, 1, {D::hit, B::none, 0, 2, 2, nan, nanf}},
      {"plane_behind", {{0, 0, -2}, {0, 0, -1}}, plane, 0, {D::miss, B::none, 0, nan, nanf, -2, -2}},
      {"plane_parallel", {{0, 0, -2}, {1, 0, 0}}, plane, 0, {D::miss, B::none, 0, nan, nanf, nan, nanf}},
      {"ray_in_plane", {{0, 0, 0}, {1, 0, 0}}, plane, 0, {D::boundary, B::coplanar, zero, nan, nanf, nan, nanf}},
      // x^2 + y^2 - z^2 along its generator: b = 10, c = -1, t = 1/10; O = -1, L = 1.
      {"cone_generator", {{0, 0, -1}, {3, 4, 5}}, quadric(1, 1, -1, 0, 0, 0, 0), 1, {D::hit, B::none, 0, 0.1, 0.1f, nan, nanf}},
      // From (0, 0, 1): b = -10, c = -1, the linear root -1/10 is behind; S_a = 50, so a
      // direction a hair off (3, 4, 5) puts the far root ahead: |Q| = 0, a zero margin.
      {"cone_generator_behind", {{0, 0, 1}, {3, 4, 5}}, quadric(1, 1, -1, 0, 0, 0, 0), 0, {D::miss, B::none, zero, nan, nanf, -0.1, -0.1f}},
      // The quadric fuzz target's finding: a degenerate case, its direction's x nudged 1 ulp
      // below 3/8. Exact a = -13510798882111487 / 2^107 (|Q| in [2^-55, 2^-54)), b = 12,
      // c ~ 24.5 + 2^-46: one root each side, root 2 at t ~ 1.44e17, margin |Q|, not |O|
      // (bucket -3). Nudged 1 ulp above 3/8 instead, a > 0: both roots behind, |Q| again.
      {"nearly_degenerate_far_hit", {{0x1.4000000000001p+2, -2.5, 2}, {0x1.7ffffffffffffp-2, 0.625, 0.5}}, degenerate_nudged, 2, {D::hit, B::none, -55, 0x1.0000000000001p+57, 0x1p+57f, -0x1.0555555555557p+1, -0x1.055556p+1f}},
      {"nearly_degenerate_behind", {{0x1.4000000000001p+2, -2.5, 2}, {0x1.8000000000001p-2, 0.625, 0.5}}, degenerate_nudged, 0, {D::miss, B::none, -55, nan, nanf, -0x1.0555555555557p+1, -0x1.055556p+1f}},
      {"zero_direction", {{0, 0, -2}, {0, 0, 0}}, sphere, 0, {D::boundary, B::degenerate, zero, nan, nanf, nan, nanf}},
  };
  // clang-format on
}

// Every case of `cases` on the oracle `judge(ray, quadric, request)` through each of
// `paths` (oracle::test::for_each_hand_case): the core fields and the root.
template <class Judge>
void expect_quadric_cases(const std::vector<QuadricCase>& cases, std::initializer_list<bool> paths,
                          Judge&& judge) {
  oracle::test::for_each_hand_case(
      cases, paths,
      [&](const QuadricCase& c, const Request& r) { return judge(c.ray, c.shape, r); },
      [](const QuadricCase& c, const QuadricVerdict& v, bool) {
        oracle::test::expect_core(c.expected, v);
        EXPECT_EQ(v.root, c.extra);
      });
}

// The exact strings are the equation a t^2 + b t + c of the ray in the unit sphere
// x^2 + y^2 + z^2 - 1: from (0, 0, -1/2) along (0, 0, 3), a = 9, b = -3, c = -3/4.
template <class Judge>
void expect_quadric_exact_strings(Judge&& judge) {
  Request exact;
  exact.exact_strings = true;
  geom::Quadric<double> q;
  q.A = q.B = q.C = 1;
  q.K = -1;
  const auto v = judge({{0, 0, -0.5}, {0, 0, 3}}, q, exact);
  EXPECT_EQ(v.a_exact, "9");
  EXPECT_EQ(v.b_exact, "-3");
  EXPECT_EQ(v.c_exact, "-3/4");
}

}  // namespace rayrobust::oracle::testing
