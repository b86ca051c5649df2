// A composite structure: a coarse uniform grid whose cells each hold a BVH over their
// triangles (after the two-level grids of D. Jevans, B. Wyvill, "Adaptive Voxel Subdivision for
// Ray Tracing", Graphics Interface 1989, with a BVH in place of the inner grid): the grid's
// 3D-DDA walk (grid.hpp), about one cell per 32 triangles, a triangle listed in the cells its
// box meets and their neighbours (the grid's cell of margin), and in each cell crossed the
// cell's binned-SAH BVH (bvh.hpp) traversed from the nearest hit so far, with the same box
// test, triangle kernel and traversal. Nothing of either is written again here.
//
// What rounding does to it is what it does to its parts: the walk steps on rounded
// parameters and starts from a rounded entry point (the margin absorbs a cell's error, not
// the several cells' of a far origin), and the BVHs' boxes are exact and pruned with the
// slack of prune_slack; first_leaf_hit stops at the first leaf of the first cell with a hit.
// Header-only, CGAL-free, deterministic.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "rayrobust/accel/bvh.hpp"
#include "rayrobust/accel/grid.hpp"

namespace rayrobust::accel {

template <class T>
class GridOfBvhs {
 public:
  static constexpr double cells_per_triangle = 1.0 / 32;

  explicit GridOfBvhs(std::span<const geom::Triangle<T>> triangles)
      : grid_(triangles, true, cells_per_triangle) {
    bvhs_.reserve(grid_.node_count());
    for (std::size_t c = 0; c < grid_.node_count(); ++c)
      bvhs_.emplace_back(triangles, grid_.cell_triangles(c), Split::sah_binned);
  }

  MeshHit<T> nearest(const geom::Ray<T>& ray, BoxTest<T> box_test, TriangleTest<T> triangle_test,
                     Work& work, Traversal traversal = Traversal::nearest) const {
    MeshHit<T> best;
    grid_.walk(ray, box_test, work, traversal, best, [&](std::size_t c) {
      bvhs_[c].nearest(ray, box_test, triangle_test, work, traversal, best);
    });
    return best;
  }

  // Its cells, then its BVHs' nodes.
  std::size_t node_count() const {
    std::size_t n = grid_.node_count();
    for (const auto& b : bvhs_) n += b.node_count();
    return n;
  }
  const Grid<T>& grid() const { return grid_; }
  const Bvh<T>& cell_bvh(std::size_t c) const { return bvhs_.at(c); }
  // What it holds: the grid (its lists and triangles, read by the walk's build only) and the
  // BVHs (each with its own copy of its cell's triangles).
  std::size_t bytes() const {
    std::size_t n = grid_.bytes();
    for (const auto& b : bvhs_) n += b.bytes();
    return n;
  }

 private:
  Grid<T> grid_;
  std::vector<Bvh<T>> bvhs_;
};

}  // namespace rayrobust::accel
