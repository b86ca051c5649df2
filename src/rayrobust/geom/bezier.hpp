#pragma once

#include <array>
#include <cstddef>

#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::geom {

// The bicubic Bezier patch q(u, v) = sum_ij B_i(u) B_j(v) P_ij over the closed parameter
// square [0, 1]^2, B_k the cubic Bernstein polynomials. The 16 control points are stored
// row by row: point(i, j) = points[4 i + j], i the power of u, j of v. The patch is the
// set of points q(u, v), both sides, its boundary curves (u or v = 0 or 1) included.
template <class T>
struct BezierPatch {
  static constexpr int degree = 3;
  static constexpr std::size_t count = 16;
  std::array<Vec3<T>, count> points{};
  constexpr const Vec3<T>& point(int i, int j) const { return points[std::size_t(4 * i + j)]; }
  constexpr Vec3<T>& point(int i, int j) { return points[std::size_t(4 * i + j)]; }
  friend bool operator==(const BezierPatch&, const BezierPatch&) = default;
};

template <class U, class T>
constexpr BezierPatch<U> convert(const BezierPatch<T>& b) {
  BezierPatch<U> out;
  for (std::size_t k = 0; k < BezierPatch<T>::count; ++k) out.points[k] = convert<U>(b.points[k]);
  return out;
}

}  // namespace rayrobust::geom
