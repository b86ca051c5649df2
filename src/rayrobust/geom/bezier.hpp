#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::geom {

// The Bezier patch of degree m x n, q(u, v) = sum_ij B^m_i(u) B^n_j(v) P_ij over the closed
// parameter square [0, 1]^2, B^k_i the Bernstein polynomials of degree k, 1 <= m, n <=
// max_degree (bicubic by default). The (m + 1)(n + 1) control points are stored row by
// row in `net`: point(i, j) = net[(n + 1) i + j], i the power of u, j of v (for a bicubic
// patch net[4 i + j]); used() is those points. The storage past them is unused and kept
// zero, so that two patches compare equal exactly when their degrees and points do. The patch is
// the set of points q(u, v), both sides, its boundary curves (u or v = 0 or 1) included.
template <class T>
struct BezierPatch {
  static constexpr int max_degree = 7;
  static constexpr std::size_t capacity = (max_degree + 1) * (max_degree + 1);
  int degree_u = 3, degree_v = 3;  // m, n
  std::array<Vec3<T>, capacity> net{};

  static constexpr bool valid_degree(int k) { return k >= 1 && k <= max_degree; }
  constexpr bool bicubic() const { return degree_u == 3 && degree_v == 3; }
  // The number of control points, (m + 1)(n + 1), and those points.
  constexpr std::size_t count() const {
    return std::size_t(degree_u + 1) * std::size_t(degree_v + 1);
  }
  constexpr std::span<const Vec3<T>> used() const { return {net.data(), count()}; }
  constexpr std::span<Vec3<T>> used() { return {net.data(), count()}; }
  constexpr std::size_t index(int i, int j) const {
    return std::size_t(i) * std::size_t(degree_v + 1) + std::size_t(j);
  }
  constexpr const Vec3<T>& point(int i, int j) const { return net[index(i, j)]; }
  constexpr Vec3<T>& point(int i, int j) { return net[index(i, j)]; }
  friend bool operator==(const BezierPatch&, const BezierPatch&) = default;
};

template <class U, class T>
constexpr BezierPatch<U> convert(const BezierPatch<T>& b) {
  BezierPatch<U> out;
  out.degree_u = b.degree_u, out.degree_v = b.degree_v;
  for (std::size_t k = 0; k < b.count(); ++k) out.net[k] = convert<U>(b.net[k]);
  return out;
}

}  // namespace rayrobust::geom
