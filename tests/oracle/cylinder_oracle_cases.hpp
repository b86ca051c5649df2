// Hand-made exact ray-cylinder cases and their verdicts (oracle/cylinder_verdict.hpp),
// shared by the tests of both cylinder oracles. The cylinder: radius 1 around the z
// axis between z = 0 and z = 2 (base 0, axis (0, 0, 2)).
#pragma once

#include <climits>
#include <limits>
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
      // The line x = 2 beside it: D = -3.
      {"beside", {{2, -3, 1}, {0, 1, 0}}, D::miss, B::none, 0, none, none, 1},
      {"tangent", {{1, -3, 1}, {0, 1, 0}}, D::boundary, B::tangent, 0, 3, none, INT_MIN},
      {"in_top_plane", {{-3, 0, 2}, {1, 0, 0}}, D::boundary, B::coplanar, 0, 2, none, INT_MIN},
      {"on_side_surface", {{1, 0, -1}, {0, 0, 1}}, D::boundary, B::coplanar, 0, 1, none, INT_MIN},
      {"through_rim", {{-2, 0, 3}, {1, 0, -1}}, D::boundary, B::edge, 0, 1, none, INT_MIN},
      {"origin_on_side_in", {{1, 0, 1}, {-1, 0, 0}}, D::boundary, B::origin, 0, 0, none, INT_MIN},
      {"origin_on_side_out", {{1, 0, 1}, {1, 0, 0}}, D::boundary, B::origin, 0, 0, none, INT_MIN},
      {"origin_on_cap", {{0, 0, 0}, {1, 0, 1}}, D::boundary, B::origin, 0, 0, none, INT_MIN},
      {"zero_direction", {{-3, 0, 1}, {0, 0, 0}}, D::boundary, B::degenerate, 0, none, none, INT_MIN},
  };
}

}  // namespace rayrobust::oracle::testing
