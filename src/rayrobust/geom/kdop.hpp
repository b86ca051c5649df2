#pragma once

#include <array>
#include <cstddef>

#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::geom {

// The discrete oriented polytope of k faces (J. T. Klosowski, M. Held, J. S. B. Mitchell,
// H. Sowizral, K. Zikan, "Efficient Collision Detection Using Bounding Volume Hierarchies of
// k-DOPs", IEEE TVCG 4(1), 1998): the closed set {x : lo_j <= n_j . x <= hi_j, j < k / 2}
// over fixed small-integer normals, for the usual k = 14 (the 3 axes and the 4 corner
// diagonals (+-1, +-1, 1)), 18 (the axes and the 6 edge diagonals (1, +-1, 0) and their
// permutations) and 26 (all 13). Slab j of a k-DOP uses normal kdop_normal(k, j); lo and hi
// past k / 2 are ignored. Another k has no slabs (kdop_slab_count 0): the kernels miss it
// and the oracle calls it degenerate. lo_j > hi_j is the empty set; slabs whose offsets
// are not tight may also leave it empty.
template <class T>
struct Kdop {
  static constexpr std::size_t max_slabs = 13;
  int k = 26;
  std::array<T, max_slabs> lo{}, hi{};
};

// The 13 normals: the axes, the corner diagonals, the edge diagonals.
inline constexpr std::array<Vec3<int>, 13> kdop_normals{{{1, 0, 0},
                                                         {0, 1, 0},
                                                         {0, 0, 1},
                                                         {1, 1, 1},
                                                         {1, 1, -1},
                                                         {1, -1, 1},
                                                         {-1, 1, 1},
                                                         {1, 1, 0},
                                                         {1, -1, 0},
                                                         {1, 0, 1},
                                                         {1, 0, -1},
                                                         {0, 1, 1},
                                                         {0, 1, -1}}};

// The number of slabs of a k-DOP: 7, 9 or 13; 0 for any other k.
constexpr std::size_t kdop_slab_count(int k) {
  return k == 14 ? 7 : (k == 18 ? 9 : (k == 26 ? 13 : 0));
}

// The index in kdop_normals of slab j of a k-DOP (j < kdop_slab_count(k)): the 18-DOP
// skips the corner diagonals.
constexpr std::size_t kdop_normal_index(int k, std::size_t j) {
  return k == 18 && j >= 3 ? j + 4 : j;
}

template <class T>
constexpr Vec3<T> kdop_normal(int k, std::size_t j) {
  const Vec3<int>& n = kdop_normals[kdop_normal_index(k, j)];
  return {T(n.x), T(n.y), T(n.z)};
}

template <class U, class T>
constexpr Kdop<U> convert(const Kdop<T>& b) {
  Kdop<U> out;
  out.k = b.k;
  for (std::size_t j = 0; j < Kdop<T>::max_slabs; ++j) {
    out.lo[j] = static_cast<U>(b.lo[j]);
    out.hi[j] = static_cast<U>(b.hi[j]);
  }
  return out;
}

}  // namespace rayrobust::geom
