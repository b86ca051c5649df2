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
#include "rayrobust/geom/ray.hpp"

namespace rayrobust::oracle::testing {

struct HandCase {
  std::string name;
  geom::Ray<double> ray;
  geom::Quadric<double> quadric;
  Decision decision;
  BoundaryKind boundary;
  int root;
  int bucket;
  double t, other;  // NaN when none
  float t_float, other_float;
};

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

inline std::vector<HandCase> hand_cases() {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr float nanf = std::numeric_limits<float>::quiet_NaN();
  constexpr int zero = zero_margin_bucket;
  const auto sphere = quadric(1, 1, 1, 0, 0, 0, -1);
  const auto plane = quadric(0, 0, 0, 0, 0, 1, 0);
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
      {"sphere_ahead", {{0, 0, -2}, {0, 0, 1}}, sphere, D::hit, B::none, 1, -3, 1, 3, 1, 3},
      // c = -1, S_c = 1: O = -1.
      {"sphere_inside", {{0, 0, 0}, {0, 0, 1}}, sphere, D::hit, B::none, 2, 0, 1, -1, 1, -1},
      {"sphere_behind", {{0, 0, 2}, {0, 0, 1}}, sphere, D::miss, B::none, 0, -1, nan, -1, nanf, -1},
      // a = 1, b = -4, c = 7: disc = -12, N = -12 / 44.
      {"sphere_beside", {{0, 2, -2}, {0, 0, 1}}, sphere, D::miss, B::none, 0, -2, nan, nan, nanf, nanf},
      {"tangent", {{0, 1, -2}, {0, 0, 1}}, sphere, D::boundary, B::tangent, 0, zero, 2, 2, 2, 2},
      // c = 4, S_c = 6.
      {"tangent_behind", {{0, 1, 2}, {0, 0, 1}}, sphere, D::miss, B::none, 0, -1, nan, -2, nanf, -2},
      {"origin_on_surface", {{0, 0, -1}, {0, 0, 1}}, sphere, D::boundary, B::origin, 0, zero, 0, 2, 0, 2},
      {"origin_on_surface_out", {{0, 0, -1}, {0, 0, -1}}, sphere, D::boundary, B::origin, 0, zero, 0, -2, 0, -2},
      // x^2 + y^2 + z^2 = 2: roots 2 -+ sqrt(2), rounded; N = 8 / 24, O = 2 / 6.
      {"irrational_roots", {{0, 0, -2}, {0, 0, 1}}, quadric(1, 1, 1, 0, 0, 0, -2), D::hit, B::none, 1, -2,
       near2, far2, near2f, far2f},
      // -x^2 + y^2 + z^2 + 1 (a < 0): a = -1, b = 6, c = -8, roots 2, 4; N = 4 / 68, O = -8 / 10.
      {"negative_a", {{-3, 0, 0}, {1, 0, 0}}, quadric(-1, 1, 1, 0, 0, 0, 1), D::hit, B::none, 1, -5, 2, 4, 2, 4},
      // Linear: b = 1, c = -2; O = -1, L = 1.
      {"plane_ahead", {{0, 0, -2}, {0, 0, 1}}, plane, D::hit, B::none, 1, 0, 2, nan, 2, nanf},
      {"plane_behind", {{0, 0, -2}, {0, 0, -1}}, plane, D::miss, B::none, 0, 0, nan, -2, nanf, -2},
      {"plane_parallel", {{0, 0, -2}, {1, 0, 0}}, plane, D::miss, B::none, 0, 0, nan, nan, nanf, nanf},
      {"ray_in_plane", {{0, 0, 0}, {1, 0, 0}}, plane, D::boundary, B::coplanar, 0, zero, nan, nan, nanf, nanf},
      // x^2 + y^2 - z^2 along its generator: b = 10, c = -1, t = 1/10; O = -1, L = 1.
      {"cone_generator", {{0, 0, -1}, {3, 4, 5}}, quadric(1, 1, -1, 0, 0, 0, 0), D::hit, B::none, 1, 0, 0.1, nan,
       0.1f, nanf},
      {"zero_direction", {{0, 0, -2}, {0, 0, 0}}, sphere, D::boundary, B::degenerate, 0, zero, nan, nan, nanf, nanf},
  };
  // clang-format on
}

inline bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

inline void expect_verdict(const HandCase& c, const QuadricVerdict& v) {
  SCOPED_TRACE(c.name);
  EXPECT_EQ(v.decision, c.decision);
  EXPECT_EQ(v.boundary, c.boundary);
  EXPECT_EQ(v.root, c.root);
  EXPECT_EQ(v.margin_bucket, c.bucket);
  EXPECT_TRUE(same(v.t_double, c.t)) << v.t_double;
  EXPECT_TRUE(same(v.t_float, c.t_float)) << v.t_float;
  EXPECT_TRUE(same(v.other_double, c.other)) << v.other_double;
  EXPECT_TRUE(same(v.other_float, c.other_float)) << v.other_float;
}

}  // namespace rayrobust::oracle::testing
