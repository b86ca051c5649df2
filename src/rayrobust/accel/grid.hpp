// A uniform grid over a triangle soup, traversed by 3D-DDA (J. Amanatides, A. Woo, "A Fast
// Voxel Traversal Algorithm for Ray Tracing", Eurographics 1987): the seed's cells, the
// second structure of the mesh level (issue 14). Built in T, about two triangles per cell;
// the ray enters the grid's bounds by a box test (any aabb kernel), then walks the cells it
// crosses in order, testing each cell's triangles with the triangle kernel, and stops at the
// first cell whose exit parameter is past the nearest hit so far.
//
// What rounding does to it, and what the variants measure:
//   - the walk's parameters (the next boundary along each axis, t_max += t_delta) are
//     rounded, so at a cell's corner the walk can step into a diagonal neighbour and skip
//     a cell the exact ray crosses, and the start cell comes from a rounded entry point;
//   - built with a margin, each triangle is listed in every cell its box overlaps and in their
//     neighbours (one cell each way), so a skipped or misplaced cell's triangles are met in
//     the cells beside it; without (`tight`), in the overlapped cells only, as a grid built
//     without that thought is;
//   - a hit found in a cell can lie beyond it (a triangle spans several cells): the nearest
//     traversal stops only once the hit is within the current cell, with a slack of
//     2^-(digits - 8) of t as the BVH's pruning (prune_slack); tight_pruning compares them as
//     rounded; first_leaf_hit stops at the first cell with any hit, deliberately wrong: a nearer
//     triangle in a later cell is missed (wrong_nearest).
// Like bvh.hpp: header-only, CGAL-free, deterministic (the build is a function of the
// triangles alone).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "rayrobust/accel/structure.hpp"

namespace rayrobust::accel {

template <class T>
class Grid {
 public:
  // At most 128 cells a side: 2^21 cells in all.
  static constexpr int max_side = 128;

  // About cells_per_triangle cells per triangle: 2 for the grid (a triangle's box overlaps
  // about two cells, so about two triangles are listed per cell), fewer for the grid of BVHs.
  Grid(std::span<const geom::Triangle<T>> triangles, bool margin, double cells_per_triangle = 2)
      : triangles_(triangles.begin(), triangles.end()) {
    if (triangles.empty()) return;
    bounds_ = bounds_of(triangles);
    // n_a proportional to the extent, the product near cells_per_triangle N.
    std::array<double, 3> extent{};
    double longest = 0;
    for (int a = 0; a < 3; ++a) {
      extent[std::size_t(a)] = double(bounds_.hi[a]) - double(bounds_.lo[a]);
      longest = std::max(longest, extent[std::size_t(a)]);
    }
    const double target = std::max(1.0, cells_per_triangle * double(triangles.size()));
    double volume = 1;
    for (const double e : extent) volume *= std::max(e, longest * 1e-3);
    const double per_length = std::cbrt(target / volume);
    std::size_t total = 1;
    for (int a = 0; a < 3; ++a) {
      const double want = std::max(extent[std::size_t(a)], longest * 1e-3) * per_length;
      n_[std::size_t(a)] = int(std::clamp(std::round(want), 1.0, double(max_side)));
      total *= std::size_t(n_[std::size_t(a)]);
    }
    for (int a = 0; a < 3; ++a) {
      size_[std::size_t(a)] = (bounds_.hi[a] - bounds_.lo[a]) / T(n_[std::size_t(a)]);
      if (!(size_[std::size_t(a)] > 0)) size_[std::size_t(a)] = std::numeric_limits<T>::min();
    }
    // Each triangle in the cells its box overlaps (and, with margin, one more each way).
    std::vector<std::vector<std::uint32_t>> lists(total);
    const int grow = margin ? 1 : 0;
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      const geom::Aabb<T> b = box_of(triangles[i]);
      std::array<int, 3> lo{}, hi{};
      for (int a = 0; a < 3; ++a) {
        const T mn = b.lo[a], mx = b.hi[a];
        // Clamped both ways: a coordinate on the bounds' upper face is in the last cell.
        const int last = n_[std::size_t(a)] - 1;
        lo[std::size_t(a)] = std::clamp(cell_of(mn, a) - grow, 0, last);
        hi[std::size_t(a)] = std::clamp(cell_of(mx, a) + grow, 0, last);
      }
      for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y)
          for (int x = lo[0]; x <= hi[0]; ++x)
            lists[index_of({x, y, z})].push_back(std::uint32_t(i));
    }
    for (const auto& l : lists) lists_.add(l);
  }

  MeshHit<T> nearest(const geom::Ray<T>& ray, BoxTest<T> box_test, TriangleTest<T> triangle_test,
                     Work& work, Traversal traversal = Traversal::nearest) const {
    MeshHit<T> best;
    walk(ray, box_test, work, traversal, best, [&](std::size_t c) {
      lists_.test(c, std::span<const geom::Triangle<T>>(triangles_), ray, triangle_test, best,
                  work);
    });
    return best;
  }

  // The 3D-DDA walk, cell_test(c) run on each cell c crossed, in order, until the nearest hit
  // so far (best, which cell_test updates) lies within the current cell.
  template <class CellTest>
  void walk(const geom::Ray<T>& ray, BoxTest<T> box_test, Work& work, Traversal traversal,
            MeshHit<T>& best, CellTest&& cell_test) const {
    if (triangles_.empty()) return;
    ++work.nodes;
    const kernels::AabbHit<T> entry = box_test(ray, bounds_);
    if (!entry.hit) return;
    const bool inside = contains(bounds_, ray.origin);
    const T t0 = inside ? T(0) : std::max(T(0), entry.t);
    std::array<int, 3> cell{}, step{};
    std::array<T, 3> t_max{}, t_delta{};
    for (int a = 0; a < 3; ++a) {
      const std::size_t k = std::size_t(a);
      const T p = ray.origin[a] + t0 * ray.direction[a];
      cell[k] = std::clamp(cell_of(p, a), 0, n_[k] - 1);
      const T d = ray.direction[a];
      if (d == 0 || !std::isfinite(d)) {
        step[k] = 0;
        t_max[k] = t_delta[k] = std::numeric_limits<T>::infinity();
        continue;
      }
      step[k] = d > 0 ? 1 : -1;
      const T boundary = bounds_.lo[a] + T(cell[k] + (d > 0 ? 1 : 0)) * size_[k];
      t_max[k] = (boundary - ray.origin[a]) / d;
      t_delta[k] = size_[k] / std::abs(d);
    }
    // A walk crosses at most the sum of the sides' cells (plus one for each corner step).
    const int limit = n_[0] + n_[1] + n_[2] + 3;
    for (int visited = 0; visited < limit; ++visited) {
      ++work.nodes;
      cell_test(index_of(cell));
      const int axis =
          t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
      const T t_exit = t_max[std::size_t(axis)];
      if (best.hit &&
          (traversal == Traversal::first_leaf_hit || best.t <= pruning_bound(t_exit, traversal)))
        return;
      if (step[std::size_t(axis)] == 0) return;  // every t_max infinite: the last cell
      cell[std::size_t(axis)] += step[std::size_t(axis)];
      if (cell[std::size_t(axis)] < 0 || cell[std::size_t(axis)] >= n_[std::size_t(axis)]) return;
      t_max[std::size_t(axis)] += t_delta[std::size_t(axis)];
    }
  }

  std::size_t node_count() const { return lists_.size(); }  // its cells
  // Cell c's triangles (input indices), and its box: what structure-aware rays aim at.
  std::span<const std::uint32_t> cell_triangles(std::size_t c) const { return lists_.list(c); }
  geom::Aabb<T> cell_box(std::size_t c) const {
    const std::size_t x = c % std::size_t(n_[0]), y = c / std::size_t(n_[0]) % std::size_t(n_[1]),
                      z = c / std::size_t(n_[0]) / std::size_t(n_[1]);
    const std::array<std::size_t, 3> at{x, y, z};
    geom::Aabb<T> b;
    for (int a = 0; a < 3; ++a) {
      const std::size_t k = std::size_t(a);
      b.lo[a] = bounds_.lo[a] + T(at[k]) * size_[k];
      b.hi[a] = bounds_.lo[a] + T(at[k] + 1) * size_[k];  // the walk's boundaries
    }
    return b;
  }
  std::size_t bytes() const {
    return lists_.bytes() + triangles_.size() * sizeof(geom::Triangle<T>);
  }

 private:
  int cell_of(T x, int a) const {
    const T f = std::floor((x - bounds_.lo[a]) / size_[std::size_t(a)]);
    if (!(f > -1)) return -1;  // also NaN
    if (!(f < T(n_[std::size_t(a)]))) return n_[std::size_t(a)];
    return int(f);
  }
  std::size_t index_of(const std::array<int, 3>& c) const {
    return (std::size_t(c[2]) * std::size_t(n_[1]) + std::size_t(c[1])) * std::size_t(n_[0]) +
           std::size_t(c[0]);
  }

  std::vector<geom::Triangle<T>> triangles_;
  geom::Aabb<T> bounds_{};
  std::array<int, 3> n_{1, 1, 1};
  std::array<T, 3> size_{};
  TriangleLists lists_;  // cell c's triangles: lists_.list(c)
};

}  // namespace rayrobust::accel
