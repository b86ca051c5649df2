// An octree over a triangle soup (after A. S. Glassner, "Space Subdivision for Fast Ray
// Tracing", IEEE CG&A 4(10), 1984): the scene's box halved on every axis at once, down to
// cells of at most leaf_size triangles, each triangle listed in every cell its box meets.
// Traversed as a tree of boxes (nearest_in_boxes, structure.hpp): a cell's box tested with any
// aabb kernel, its children taken front to back: in the order i ^ mask, i = 0 .. 7, mask the
// signs of the direction (a ray moving down an axis meets the upper half first; two cells the
// ray crosses in turn differ on the axes it moves along, in that order: J. Revelles, C.
// Urena, M. Lastra, "An Efficient Parametric Algorithm for Octree Traversal", WSCG 2000).
//
// What rounding does to it: the cells' boxes are exact (a parent's midpoint is rounded once,
// and both halves share it, so the children tile their parent exactly, and a cell is a box
// of T); a triangle is listed in every closed cell its box meets, so the cell that holds the
// exact hit point lists the triangle, and a conservative box test does not cull that cell.
// What can round is the box test's entry t against the nearest hit's t when pruning: the
// robust traversal prunes with the BVH's slack (prune_slack), tight_pruning as rounded; a
// triangle crossing several cells is found in the first and kept until a cell's entry lies
// beyond it. A cell whose extent on some axis has no T strictly inside it cannot be halved,
// and is a leaf.
// Header-only, CGAL-free, deterministic (the build is a function of the triangles alone).
#pragma once

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <span>
#include <vector>

#include "rayrobust/accel/structure.hpp"

namespace rayrobust::accel {

template <class T>
class Octree {
 public:
  static constexpr std::size_t leaf_size = 8;
  // Depth at most max_depth: the traversal's stack holds at most 7 per level, plus one.
  static constexpr int max_depth = 10;

  explicit Octree(std::span<const geom::Triangle<T>> triangles)
      : triangles_(triangles.begin(), triangles.end()) {
    if (triangles.empty()) return;
    boxes_.reserve(triangles.size());
    for (const auto& t : triangles) boxes_.push_back(box_of(t));
    std::vector<std::uint32_t> all(triangles.size());
    std::iota(all.begin(), all.end(), std::uint32_t{0});
    nodes_.push_back({bounds_of(triangles)});
    build(0, all, 0);
    boxes_ = {};
    boxes_.shrink_to_fit();
  }

  MeshHit<T> nearest(const geom::Ray<T>& ray, BoxTest<T> box_test, TriangleTest<T> triangle_test,
                     Work& work, Traversal traversal = Traversal::nearest) const {
    MeshHit<T> best;
    if (!nodes_.empty())
      nearest_in_boxes<7 * max_depth + 2>(*this, ray, box_test, triangle_test, work, traversal,
                                          best);
    return best;
  }

  // The tree, as nearest_in_boxes reads it.
  const geom::Aabb<T>& box(std::uint32_t n) const { return nodes_[n].box; }
  bool is_leaf(std::uint32_t n) const { return nodes_[n].children == 0; }
  void test_leaf(std::uint32_t n, const geom::Ray<T>& ray, TriangleTest<T> test, MeshHit<T>& best,
                 Work& work) const {
    lists_.test(nodes_[n].index, std::span<const geom::Triangle<T>>(triangles_), ray, test, best,
                work);
  }
  // The children far first, so that the nearest is taken next.
  template <class Push>
  void push_children(std::uint32_t n, const geom::Ray<T>& ray, Push&& push) const {
    const Node& node = nodes_[n];
    unsigned mask = 0;
    for (unsigned k = 0; k < 3; ++k)
      if (std::signbit(ray.direction[k])) mask |= 1u << k;
    for (unsigned i = 8; i-- > 0;) {
      const unsigned c = i ^ mask;
      if (node.children & (1u << c))
        push(node.index + std::uint32_t(std::popcount(node.children & ((1u << c) - 1))));
    }
  }

  std::size_t node_count() const { return nodes_.size(); }
  // Cell n's box (the root is node 0): what structure-aware rays are aimed at.
  const geom::Aabb<T>& cell_box(std::size_t n) const { return nodes_.at(n).box; }
  std::size_t bytes() const {
    return nodes_.size() * sizeof(Node) + lists_.bytes() +
           triangles_.size() * sizeof(geom::Triangle<T>);
  }

 private:
  // A leaf (children == 0) holds list `index` of lists_; an inner node's children are the
  // octants c (bit k of c: the upper half on axis k) whose bit is set in `children`, stored
  // in that order from `index` on. An octant no triangle meets is left out.
  struct Node {
    geom::Aabb<T> box;
    std::uint32_t index = 0;
    std::uint8_t children = 0;
  };

  void build(std::uint32_t n, const std::vector<std::uint32_t>& ids, int depth) {
    const geom::Aabb<T> cell = nodes_[n].box;
    geom::Vec3<T> mid;
    bool halves = true;
    for (std::size_t k = 0; k < 3; ++k) {
      mid[k] = cell.lo[k] + (cell.hi[k] - cell.lo[k]) / T(2);
      halves = halves && cell.lo[k] < mid[k] && mid[k] < cell.hi[k];
    }
    std::array<std::vector<std::uint32_t>, 8> parts;
    std::array<geom::Aabb<T>, 8> boxes;
    bool smaller = false;
    if (ids.size() > leaf_size && depth < max_depth && halves) {
      for (unsigned c = 0; c < 8; ++c) {
        for (std::size_t k = 0; k < 3; ++k) {
          const bool upper = (c >> k) & 1u;
          boxes[c].lo[k] = upper ? mid[k] : cell.lo[k];
          boxes[c].hi[k] = upper ? cell.hi[k] : mid[k];
        }
        for (const std::uint32_t i : ids)
          if (overlaps(boxes_[i], boxes[c])) parts[c].push_back(i);
        smaller = smaller || parts[c].size() < ids.size();
      }
    }
    // A leaf when small, deep or thin enough, or when no octant would hold fewer triangles.
    if (!smaller) {
      nodes_[n].index = lists_.add(ids);
      return;
    }
    const auto first = static_cast<std::uint32_t>(nodes_.size());
    std::uint8_t children = 0;
    for (unsigned c = 0; c < 8; ++c)
      if (!parts[c].empty()) {
        children = std::uint8_t(children | (1u << c));
        nodes_.push_back({boxes[c]});
      }
    nodes_[n].index = first;
    nodes_[n].children = children;
    std::uint32_t child = first;
    for (unsigned c = 0; c < 8; ++c)
      if (!parts[c].empty()) build(child++, parts[c], depth + 1);
  }

  std::vector<geom::Triangle<T>> triangles_;
  std::vector<geom::Aabb<T>> boxes_;  // during the build
  std::vector<Node> nodes_;
  TriangleLists lists_;
};

}  // namespace rayrobust::accel
