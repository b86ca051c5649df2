// The uniform bicubic B-spline control points of a bicubic Bezier patch: the basis change the
// Embree plugin's subdivision kernels make (embree_plugin.cpp) and scene_test.cpp checks, in
// one place.
//
// A uniform cubic B-spline segment over the points b0 .. b3 is the cubic Bezier curve over
//   p0 = (b0 + 4 b1 + b2) / 6,  p1 = (2 b1 + b2) / 3,  p2 = (b1 + 2 b2) / 3,
//   p3 = (b1 + 4 b2 + b3) / 6
// (the uniform cubic B-spline basis functions written in the Bernstein basis; scene_test.cpp
// checks the identity). Its inverse, solved from p1 and p2 for b1 and b2, then p0 and p3:
//   b1 = 2 p1 - p2,  b2 = 2 p2 - p1,  b0 = 6 p0 - 7 p1 + 2 p2,  b3 = 2 p1 - 7 p2 + 6 p3.
// The patch is a tensor product, so the inverse is applied along one parameter and then the
// other. Each row of weights sums to 1, so the map commutes with translation, but their
// absolute values sum to 15 per direction: in floating point, b carries a rounding error of
// the order of 15 * 15 = 225 times the control points' magnitude times the unit roundoff
// (the magnitude, not the patch's size: a patch far from the origin loses the most), and that
// rounding is part of what the kernels using it are judged on (scene_test.cpp measures it).
#pragma once

#include <cstddef>

namespace rayrobust::embree_client {

// A Bezier patch of degree m x n <= 3 x 3 (points p[(n + 1) i + j]) as the bicubic one it is,
// by degree elevation (Farin, "Curves and Surfaces for CAGD", 5.1: from degree d to d + 1,
// P'_i = (i / (d + 1)) P_(i - 1) + (1 - i / (d + 1)) P_i), one direction, then the other,
// each coordinate in T (the weights i / 2, i / 3 round in T: part of what is judged). A
// bicubic patch is copied as it is.
template <class T>
void bicubic_from_bezier(int m, int n, const T (*p)[3], T (&out)[16][3]) {
  T grid[4][4][3] = {};
  for (int i = 0; i <= m; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k < 3; ++k) grid[i][j][k] = p[(n + 1) * i + j][k];
  // Elevates line `line` (points grid[..][line] along u, or grid[line][..] along v) from
  // degree d to d + 1.
  const auto elevate = [&](bool along_u, int line, int d) {
    T next[4][3];
    auto at = [&](int i) -> T(&)[3] { return along_u ? grid[i][line] : grid[line][i]; };
    for (int i = 0; i <= d + 1; ++i)
      for (int k = 0; k < 3; ++k) {
        const T a = T(i) / T(d + 1);
        next[i][k] = (i > 0 ? a * at(i - 1)[k] : T(0)) + (i <= d ? (T(1) - a) * at(i)[k] : T(0));
      }
    for (int i = 0; i <= d + 1; ++i)
      for (int k = 0; k < 3; ++k) at(i)[k] = next[i][k];
  };
  for (int d = m; d < 3; ++d)
    for (int j = 0; j <= n; ++j) elevate(true, j, d);
  for (int d = n; d < 3; ++d)
    for (int i = 0; i < 4; ++i) elevate(false, i, d);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 3; ++k) out[4 * i + j][k] = grid[i][j][k];
}

// B-spline points b[4 i + j] (i along u, j along v, like the Bezier points p[4 i + j] of
// sum_ij B_i(u) B_j(v) p[4 i + j]), each coordinate computed in T.
template <class T>
void bspline_from_bezier(const T (*p)[3], T (&b)[16][3]) {
  // The inverse above on four points at stride `step` of `in`, into `out` at the same places.
  const auto invert = [](const T(*in)[3], T(&out)[16][3], std::size_t first, std::size_t step,
                         std::size_t k) {
    const T p0 = in[first][k], p1 = in[first + step][k], p2 = in[first + 2 * step][k],
            p3 = in[first + 3 * step][k];
    out[first][k] = T(6) * p0 - T(7) * p1 + T(2) * p2;
    out[first + step][k] = T(2) * p1 - p2;
    out[first + 2 * step][k] = T(2) * p2 - p1;
    out[first + 3 * step][k] = T(2) * p1 - T(7) * p2 + T(6) * p3;
  };
  T along_u[16][3];
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t j = 0; j < 4; ++j) invert(p, along_u, j, 4, k);  // column j: i = 0 .. 3
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t i = 0; i < 4; ++i) invert(along_u, b, 4 * i, 1, k);  // row i: j = 0 .. 3
}

}  // namespace rayrobust::embree_client
