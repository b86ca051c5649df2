// Hand-made exact ray-cylinder cases and their verdicts (oracle/cylinder_verdict.hpp),
// shared by the tests of both cylinder oracles. The cylinder: radius 1 around the z
// axis between z = 0 and z = 2 (base 0, axis (0, 0, 2)).
#pragma once

#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "oracle/cylinder_verdict.hpp"
#include "rayrobust/geom/cylinder.hpp"
#include "rayrobust/geom/ray.hpp"

namespace rayrobust::oracle::testing {

struct ExpectedCylinder {
  const char* name;
  geom::Ray<double> ray;
  Decision decision;
  BoundaryKind boundary;
  int part;
  double t, other;  // NaN: none
  int bucket;       // INT_MIN: zero margin
};

inline const geom::Cylinder<double> unit_cylinder{{0, 0, 0}, {0, 0, 2}, 1};

inline std::vector<ExpectedCylinder> expected_cylinder_cases() {
  const double none = std::numeric_limits<double>::quiet_NaN();
  using D = Decision;
  using B = BoundaryKind;
  return {
      // D = 1, H = 1/2 (the hit at mid-height), |O_side| = 8: margin 1/2.
      {"side", {{-3, 0, 1}, {1, 0, 0}}, D::hit, B::none, 0, 2, 4, -1},
      // S = 1, R = 1, |O_0| = 1/2.
      {"base_cap", {{0, 0, -1}, {0, 0, 1}}, D::hit, B::none, 1, 1, 3, -1},
      // Inside: H = 1/2, depths 1, 1/2, 1/2.
      {"inside", {{0, 0, 1}, {1, 0, 0}}, D::hit, B::none, 0, 1, -1, -1},
      // Inside, leaving through the top: S = 1, R = 1, depths 1, 1/4, 3/4.
      {"inside_top", {{0, 0, 0.5}, {0, 0, 1}}, D::hit, B::none, 2, 1.5, -0.5, -2},
      // Parallel to the caps above the slab: O_1 = -1/2.
      {"above", {{-3, 0, 3}, {1, 0, 0}}, D::miss, B::none, 0, none, none, -1},
      // Side roots t = 2, 4 at z = -2, -1, axial positions s = z / 2 = -1, -1/2: H = 1,
      // 1/2; caps at t = 6, 10 where rho = 3, 7: R = -8, -48.
      {"diagonal", {{-3, 0, -3}, {1, 0, 0.5}}, D::miss, B::none, 0, none, none, -1},
      // The solid behind: |O_side| = 8.
      {"behind", {{-3, 0, 1}, {-1, 0, 0}}, D::miss, B::none, 0, none, none, 3},
      // The solid behind, left through the rim (t = -1/4, a back tie of the top cap and the
      // side): the smaller of both origin terms, |O_side| = 9/16 against |O_1| = 2 (the
      // primary oracle took the cap's twice; found by the grid class).
      {"behind_rim", {{1.25, 0, 6}, {1, 0, 16}}, D::miss, B::none, 0, none, none, -1},
      // The line x = 2 beside it: D = -3.
      {"beside", {{2, -3, 1}, {0, 1, 0}}, D::miss, B::none, 0, none, none, 1},
      {"tangent", {{1, -3, 1}, {0, 1, 0}}, D::boundary, B::tangent, 0, 3, none, INT_MIN},
      {"in_top_plane", {{-3, 0, 2}, {1, 0, 0}}, D::boundary, B::coplanar, 0, 2, none, INT_MIN},
      {"on_side_surface", {{1, 0, -1}, {0, 0, 1}}, D::boundary, B::coplanar, 0, 1, none, INT_MIN},
      {"through_rim", {{-2, 0, 3}, {1, 0, -1}}, D::boundary, B::edge, 0, 1, none, INT_MIN},
      {"origin_on_side_in", {{1, 0, 1}, {-1, 0, 0}}, D::boundary, B::origin, 0, 0, none, INT_MIN},
      {"origin_on_side_out", {{1, 0, 1}, {1, 0, 0}}, D::boundary, B::origin, 0, 0, none, INT_MIN},
      {"origin_on_cap", {{0, 0, 0}, {1, 0, 1}}, D::boundary, B::origin, 0, 0, none, INT_MIN},
      {"zero_direction",
       {{-3, 0, 1}, {0, 0, 0}},
       D::boundary,
       B::degenerate,
       0,
       none,
       none,
       INT_MIN},
  };
}

// The checks both oracles' tests make, `judge(ray, cylinder, request)` being the oracle.

// Every hand case, through the filter and exactly.
template <class Judge>
void expect_cylinder_cases(Judge&& judge) {
  const auto same = [](double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; };
  for (const auto& e : expected_cylinder_cases()) {
    for (const bool exact : {false, true}) {
      SCOPED_TRACE(std::string(e.name) + (exact ? " (exact)" : " (filtered)"));
      Request request;
      request.exact_strings = exact;
      const auto v = judge(e.ray, unit_cylinder, request);
      EXPECT_EQ(v.decision, e.decision);
      EXPECT_EQ(v.boundary, e.boundary);
      if (e.decision == Decision::hit) {
        EXPECT_EQ(v.part, e.part);
      }
      EXPECT_TRUE(same(v.t_double, e.t)) << v.t_double;
      EXPECT_TRUE(same(v.t_float, static_cast<float>(e.t))) << v.t_float;
      EXPECT_TRUE(same(v.other_double, e.other)) << v.other_double;
      EXPECT_EQ(v.margin_bucket, e.bucket) << v.margin;
    }
  }
}

// X and Z of the side's quadratic, as reduced fractions: the ray (-3, 0, 1) + t (1, 0, 0)
// has side roots 2 and 4, X = 3, Z = 1; with u = (3, 0, 0), X = 1, Z = 1/9.
template <class Judge>
void expect_cylinder_exact_strings(Judge&& judge) {
  Request request;
  request.exact_strings = true;
  const auto v = judge({{-3, 0, 1}, {1, 0, 0}}, unit_cylinder, request);
  EXPECT_EQ(v.x_exact, "3");
  EXPECT_EQ(v.z_exact, "1");
  const auto w = judge({{-3, 0, 1}, {3, 0, 0}}, unit_cylinder, request);
  EXPECT_EQ(w.x_exact, "1");
  EXPECT_EQ(w.z_exact, "1/9");
  EXPECT_EQ(w.t_double, 2.0 / 3.0);
  EXPECT_EQ(w.t_float, 2.0f / 3.0f);
}

// A root X - sqrt(Z) with irrational sqrt(Z): the ray (-3, 0.5, 1) + t (1, 0, 0) enters at
// t = 3 - sqrt(3) / 2.
template <class Judge>
void expect_cylinder_irrational_root(Judge&& judge) {
  const auto v = judge({{-3, 0.5, 1}, {1, 0, 0}}, unit_cylinder, Request{});
  ASSERT_EQ(v.decision, Decision::hit);
  const long double t = 3.0L - std::sqrt(3.0L) / 2;
  EXPECT_EQ(v.t_double, static_cast<double>(t));
  EXPECT_EQ(v.t_float, static_cast<float>(t));
}

}  // namespace rayrobust::oracle::testing
