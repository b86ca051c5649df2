// A k-d tree over a triangle soup, built by the surface area heuristic (I. Wald, V. Havran,
// "On building fast kd-Trees for Ray Tracing, and on doing that in O(N log N)", IEEE
// Symposium on Interactive Ray Tracing, 2006: the sweep over sorted split events, planar
// triangles sent to the cheaper side, the empty-space bonus; here the O(N log^2 N) form, the
// events sorted again at every node, with the triangles' boxes clipped to the node's cell in
// place of their exact clipping) and traversed front to back (nearest_by_planes,
// structure.hpp), the ray's parameter interval cut at each split plane x_k = s by
// t_split = (s - o_k) / d_k.
//
// What rounding does to it:
//   - the cells are exact: every split s is a coordinate of a vertex in T, so a cell is a box
//     of T and a triangle is listed in every leaf whose closed cell its box meets;
//   - the origin's side, the sign of o_k - s, is exact (a rounded difference is zero only for
//     equal operands); t_split is not: two roundings, so the exact crossing may lie on the
//     other side of t0 or t1 from the computed one. The classic traversal (tight_pruning)
//     compares them as they are: where the ray crosses the plane just inside a leaf's end,
//     the computed t_split can fall beyond t1 and the leaf across the plane is not visited,
//     nor is the nearer one when t_split falls below t0; and it keeps a ray with d_k == 0 on
//     its origin's side, so a ray lying in a split plane (o_k == s) sees one cell of the two
//     whose faces it runs along (pbrt's rule, o_k == s and d_k <= 0: the lower one) and misses
//     what the kernel hits on the other's side (an edge in the plane, a triangle of the
//     plane sent the other way). The robust traversal (nearest) takes t_split's enclosure,
//     t_split (1 -+ gamma(6)), visits both sides whole for an origin in the plane, and
//     prunes with the BVH's slack; with a conservative box test at the root it loses nothing
//     of what the brute force hits (the claim no_false_cull; tests/accel/kd_tree_test.cpp);
//   - the root's exit is the slab exit, widened by Ize's factor for the robust traversal.
// Header-only, CGAL-free; the build's costs are fixed constants and its ties broken by
// index, so the tree is a function of its triangles alone.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <span>
#include <utility>
#include <vector>

#include "rayrobust/accel/structure.hpp"

namespace rayrobust::accel {

template <class T>
class KdTree {
 public:
  // Wald and Havran's costs: a traversal step 15, a triangle test 20; 0.8 of the cost of a
  // split that cuts off empty space.
  static constexpr double traversal_cost = 15, intersection_cost = 20, empty_bonus = 0.8;
  // Depth at most 8 + 1.3 log2 N (pbrt's rule), and never beyond max_depth, which bounds the
  // traversal's stack.
  static constexpr int max_depth = 40;

  explicit KdTree(std::span<const geom::Triangle<T>> triangles)
      : triangles_(triangles.begin(), triangles.end()) {
    if (triangles.empty()) return;
    bounds_ = bounds_of(triangles);
    boxes_.reserve(triangles.size());
    for (const auto& t : triangles) boxes_.push_back(box_of(t));
    std::vector<std::uint32_t> all(triangles.size());
    std::iota(all.begin(), all.end(), std::uint32_t{0});
    const int depth_limit = std::min(max_depth, int(8 + 1.3 * std::log2(double(triangles.size()))));
    build(all, bounds_, depth_limit);
    boxes_ = {};
    boxes_.shrink_to_fit();
  }

  MeshHit<T> nearest(const geom::Ray<T>& ray, BoxTest<T> box_test, TriangleTest<T> triangle_test,
                     Work& work, Traversal traversal = Traversal::nearest) const {
    if (nodes_.empty()) return {};
    return nearest_by_planes<max_depth + 2>(*this, ray, box_test, triangle_test, work, traversal);
  }

  // The tree, as nearest_by_planes reads it.
  const geom::Aabb<T>& bounds() const { return bounds_; }
  bool is_leaf(std::uint32_t n) const { return nodes_[n].axis == leaf_axis; }
  void test_node(std::uint32_t n, const geom::Ray<T>& ray, TriangleTest<T> test, MeshHit<T>& best,
                 Work& work) const {
    if (is_leaf(n))
      lists_.test(nodes_[n].index, std::span<const geom::Triangle<T>>(triangles_), ray, test, best,
                  work);
  }
  PlaneSide<T> side(std::uint32_t n, const geom::Ray<T>& ray) const {
    const Node& node = nodes_[n];
    return {ray.origin[node.axis] - node.split, T(0), ray.direction[node.axis], T(0)};
  }
  std::pair<std::uint32_t, std::uint32_t> children(std::uint32_t n) const {
    return {n + 1, nodes_[n].index};
  }

  std::size_t node_count() const { return nodes_.size(); }
  // Each inner node's split rectangle, its cell flattened onto the plane x_k = s: what
  // structure-aware rays aim at (its edges and corners) and lie in (its plane).
  std::vector<geom::Aabb<T>> split_rectangles() const {
    std::vector<geom::Aabb<T>> out;
    if (!nodes_.empty()) rectangles(0, bounds_, out);
    return out;
  }
  std::size_t bytes() const {
    return nodes_.size() * sizeof(Node) + lists_.bytes() +
           triangles_.size() * sizeof(geom::Triangle<T>);
  }

 private:
  static constexpr std::uint8_t leaf_axis = 3;
  // An inner node splits at x_axis = split, its back (lower) child next to it and its front
  // child at `index`; a leaf (axis 3) holds list `index` of lists_.
  struct Node {
    T split{};
    std::uint32_t index = 0;
    std::uint8_t axis = leaf_axis;
  };
  // A split event of Wald and Havran: a clipped box's end, lying flat in the plane, or start.
  enum class Event : std::uint8_t { end, planar, start };
  struct Candidate {
    double cost = 0;
    int axis = -1;
    T split{};
    bool planar_back = true;
  };

  void build(const std::vector<std::uint32_t>& ids, const geom::Aabb<T>& cell, int depth_left) {
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({});
    const Candidate c = depth_left > 0 ? best_split(ids, cell) : Candidate{};
    if (c.axis < 0 || !(c.cost < intersection_cost * double(ids.size()))) {
      nodes_[index].index = lists_.add(ids);
      return;
    }
    const auto k = std::size_t(c.axis);
    std::vector<std::uint32_t> back, front;
    for (const std::uint32_t i : ids) {
      const T lo = std::max(boxes_[i].lo[k], cell.lo[k]),
              hi = std::min(boxes_[i].hi[k], cell.hi[k]);
      if (lo == c.split && hi == c.split) {
        (c.planar_back ? back : front).push_back(i);
        continue;
      }
      if (lo < c.split) back.push_back(i);
      if (hi > c.split) front.push_back(i);
    }
    geom::Aabb<T> back_cell = cell, front_cell = cell;
    back_cell.hi[k] = front_cell.lo[k] = c.split;
    nodes_[index].axis = static_cast<std::uint8_t>(c.axis);
    nodes_[index].split = c.split;
    build(back, back_cell, depth_left - 1);
    nodes_[index].index = static_cast<std::uint32_t>(nodes_.size());
    build(front, front_cell, depth_left - 1);
  }

  // The least SAH cost over every axis and event inside the cell (a plane on the cell's own
  // face cuts off nothing): Wald and Havran's sweep, counting the triangles left of, in and
  // right of each candidate plane.
  Candidate best_split(const std::vector<std::uint32_t>& ids, const geom::Aabb<T>& cell) const {
    Candidate best{std::numeric_limits<double>::infinity()};
    const double area = half_area(cell);
    if (!(area > 0)) return {};
    std::vector<std::pair<T, Event>> events;
    for (std::size_t k = 0; k < 3; ++k) {
      events.clear();
      for (const std::uint32_t i : ids) {
        const T lo = std::max(boxes_[i].lo[k], cell.lo[k]),
                hi = std::min(boxes_[i].hi[k], cell.hi[k]);
        if (lo == hi) {
          events.push_back({lo, Event::planar});
        } else {
          events.push_back({lo, Event::start});
          events.push_back({hi, Event::end});
        }
      }
      std::sort(events.begin(), events.end());
      std::size_t n_back = 0, n_front = ids.size();
      for (std::size_t e = 0; e < events.size();) {
        const T p = events[e].first;
        std::size_t ending = 0, planar = 0, starting = 0;
        for (; e < events.size() && events[e].first == p && events[e].second == Event::end; ++e)
          ++ending;
        for (; e < events.size() && events[e].first == p && events[e].second == Event::planar; ++e)
          ++planar;
        for (; e < events.size() && events[e].first == p && events[e].second == Event::start; ++e)
          ++starting;
        n_front -= planar + ending;
        if (cell.lo[k] < p && p < cell.hi[k]) {
          geom::Aabb<T> back_cell = cell, front_cell = cell;
          back_cell.hi[k] = front_cell.lo[k] = p;
          const double a_back = half_area(back_cell), a_front = half_area(front_cell);
          const auto cost = [&](std::size_t nb, std::size_t nf) {
            const double bonus = nb == 0 || nf == 0 ? empty_bonus : 1.0;
            return bonus * (traversal_cost +
                            intersection_cost * sah_weight(a_back, nb, a_front, nf) / area);
          };
          const double planar_back = cost(n_back + planar, n_front),
                       planar_front = cost(n_back, n_front + planar);
          const bool to_back = planar_back <= planar_front;
          const double c = to_back ? planar_back : planar_front;
          if (c < best.cost) best = {c, int(k), p, to_back};
        }
        n_back += starting + planar;
      }
    }
    return best;
  }

  void rectangles(std::uint32_t n, const geom::Aabb<T>& cell,
                  std::vector<geom::Aabb<T>>& out) const {
    const Node& node = nodes_[n];
    if (node.axis == leaf_axis) return;
    geom::Aabb<T> plane = cell, back = cell, front = cell;
    plane.lo[node.axis] = plane.hi[node.axis] = node.split;
    back.hi[node.axis] = front.lo[node.axis] = node.split;
    out.push_back(plane);
    rectangles(n + 1, back, out);
    rectangles(node.index, front, out);
  }

  std::vector<geom::Triangle<T>> triangles_;
  std::vector<geom::Aabb<T>> boxes_;  // during the build
  geom::Aabb<T> bounds_{};
  std::vector<Node> nodes_;
  TriangleLists lists_;
};

}  // namespace rayrobust::accel
