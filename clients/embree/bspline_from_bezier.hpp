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

// B-spline points b[4 i + j] (i along u, j along v, like the Bezier points p[4 i + j] of
// sum_ij B_i(u) B_j(v) p[4 i + j]), each coordinate computed in T.
template <class T>
void bspline_from_bezier(const T (&p)[16][3], T (&b)[16][3]) {
  // The inverse above on four points at stride `step` of `in`, into `out` at the same places.
  const auto invert = [](const T(&in)[16][3], T(&out)[16][3], std::size_t first, std::size_t step,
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
