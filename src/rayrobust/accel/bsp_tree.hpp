// A BSP tree over a triangle soup by auto-partition (H. Fuchs, Z. M. Kedem, B. F. Naylor, "On
// Visible Surface Generation by A Priori Tree Structures", SIGGRAPH 1980; the splitting planes
// the triangles' own, chosen as in M. Paterson, F. Yao, "Efficient Binary Space Partitions for
// Hidden-Surface Removal and Solid Modeling", 1990: among a few candidates, the plane that cuts
// fewest triangles and balances best). A triangle meeting both open sides of a plane goes to
// both; one lying in it stays at the node, tested whenever the node is reached. Traversed front
// to back (nearest_by_planes, structure.hpp): t_split = -dist / denom with dist = n . (o - p)
// and denom = n . u, the near side by the sign of dist.
//
// What rounding does to it: the plane is exact, {x : n . (x - p) = 0} for the normal n
// rounded once in T and p the triangle's first vertex, but dist and denom are dot products
// rounded several times (the k-d tree's have an exact sign): for an origin within about
// gamma(4) |n| |o - p| of the plane, the computed sign of dist can be the wrong one. The
// classic traversal (tight_pruning) then takes the wrong side as the near one, and where the
// rounded t_split lies behind the origin or past t1, the side the ray is really in is never
// visited. The robust traversal (nearest) bounds both (dist's error by gamma(6) sum |n_i| |o_i
// - p_i|, denom's by gamma(4) sum |n_i| |u_i|), visits both sides whole where dist's sign is
// uncertain, and widens t_split by them. The build classifies vertices against the plane in
// double with such a bound too: a vertex within it counts as on the plane, so a triangle can
// poke past a plane into a side it was not sent to by at most the plane's `thickness`, which the
// traversal adds to dist's bound: the ray is then in both sides over the whole stretch where
// that can matter. The bound is of T's precision (gamma(8) in T), since the splitter's own
// second and third vertices lie that far off the plane of its rounded normal.
//
// Auto-partition peels a convex mesh one triangle at a time (every plane has all the others
// behind it): the tree's depth is then bounded by max_depth, its last leaf holding the rest.
// Header-only, CGAL-free, deterministic (the build is a function of the triangles alone).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <span>
#include <utility>
#include <vector>

#include "rayrobust/accel/structure.hpp"

namespace rayrobust::accel {

template <class T>
class BspTree {
 public:
  static constexpr std::size_t leaf_size = 4;
  static constexpr std::size_t candidates = 8;
  // The depth bound (also the traversal's stack's): reached on convex meshes.
  static constexpr int max_depth = 64;

  explicit BspTree(std::span<const geom::Triangle<T>> triangles)
      : triangles_(triangles.begin(), triangles.end()) {
    if (triangles.empty()) return;
    bounds_ = bounds_of(triangles);
    std::vector<std::uint32_t> all(triangles.size());
    std::iota(all.begin(), all.end(), std::uint32_t{0});
    build(all, 0);
  }

  MeshHit<T> nearest(const geom::Ray<T>& ray, BoxTest<T> box_test, TriangleTest<T> triangle_test,
                     Work& work, Traversal traversal = Traversal::nearest) const {
    if (nodes_.empty()) return {};
    return nearest_by_planes<max_depth + 2>(*this, ray, box_test, triangle_test, work, traversal);
  }

  // The tree, as nearest_by_planes reads it.
  const geom::Aabb<T>& bounds() const { return bounds_; }
  bool is_leaf(std::uint32_t n) const { return nodes_[n].leaf; }
  void test_node(std::uint32_t n, const geom::Ray<T>& ray, TriangleTest<T> test, MeshHit<T>& best,
                 Work& work) const {
    lists_.test(nodes_[n].list, std::span<const geom::Triangle<T>>(triangles_), ray, test, best,
                work);
  }
  PlaneSide<T> side(std::uint32_t n, const geom::Ray<T>& ray) const {
    const Node& node = nodes_[n];
    const geom::Vec3<T> w = ray.origin - node.point;
    T magnitude = 0, rate_magnitude = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      magnitude += std::abs(node.normal[k]) * std::abs(w[k]);
      rate_magnitude += std::abs(node.normal[k]) * std::abs(ray.direction[k]);
    }
    return {dot(node.normal, w), fp::gamma<T>(6) * magnitude + node.thickness,
            dot(node.normal, ray.direction), fp::gamma<T>(4) * rate_magnitude};
  }
  std::pair<std::uint32_t, std::uint32_t> children(std::uint32_t n) const {
    return {n + 1, nodes_[n].front};
  }

  std::size_t node_count() const { return nodes_.size(); }
  std::size_t depth() const { return depth_; }
  // The input index of each inner node's splitting triangle: structure-aware rays aim at
  // points of its plane and lie in it.
  std::vector<std::uint32_t> splitting_triangles() const {
    std::vector<std::uint32_t> out;
    for (const Node& node : nodes_)
      if (!node.leaf) out.push_back(node.splitter);
    return out;
  }
  std::size_t bytes() const {
    return nodes_.size() * sizeof(Node) + lists_.bytes() +
           triangles_.size() * sizeof(geom::Triangle<T>);
  }

 private:
  // An inner node: the plane n . (x - point) = 0, its back child next to it, its front child
  // at `front`, and list `list` of lists_ the triangles lying in the plane; a leaf: list
  // `list` its triangles.
  struct Node {
    geom::Vec3<T> normal{}, point{};
    T thickness = 0;
    std::uint32_t list = 0, front = 0, splitter = 0;
    bool leaf = true;
  };
  // Where a triangle lies against a plane, its vertices' distances classified in double with
  // a bound on their rounding; thickness, the largest |distance| + bound of a vertex counted
  // as on the plane.
  struct Sides {
    bool back = false, front = false;
    double thickness = 0;
  };
  Sides classify(const geom::Triangle<T>& t, const geom::Vec3<T>& normal,
                 const geom::Vec3<T>& point) const {
    Sides s;
    for (const auto* v : {&t.v0, &t.v1, &t.v2}) {
      double d = 0, magnitude = 0;
      for (std::size_t k = 0; k < 3; ++k) {
        const double w = double((*v)[k]) - double(point[k]);
        d += double(normal[k]) * w;
        magnitude += std::abs(double(normal[k])) * std::abs(w);
      }
      // In T's precision, not double's: the splitter's own v1 and v2 lie off the plane of its
      // rounded normal by about that much, and count as on it.
      const double bound = double(fp::gamma<T>(8)) * magnitude;
      if (d > bound)
        s.front = true;
      else if (d < -bound)
        s.back = true;
      else
        s.thickness = std::max(s.thickness, std::abs(d) + bound);
    }
    return s;
  }

  void build(const std::vector<std::uint32_t>& ids, int depth) {
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({});
    depth_ = std::max(depth_, std::size_t(depth));
    // The candidates: every (ids.size() / candidates)-th triangle with a normal; the best cuts
    // fewest and balances best, ties to the first.
    std::size_t chosen = ids.size();
    std::size_t best_score = std::numeric_limits<std::size_t>::max();
    if (ids.size() > leaf_size && depth < max_depth) {
      const std::size_t stride = std::max<std::size_t>(1, ids.size() / candidates);
      for (std::size_t c = 0; c < ids.size(); c += stride) {
        const auto& t = triangles_[ids[c]];
        const geom::Vec3<T> normal = cross(t.v1 - t.v0, t.v2 - t.v0);
        if (!(dot(normal, normal) > 0) || !std::isfinite(dot(normal, normal))) continue;
        std::size_t back = 0, front = 0, both = 0;
        for (const std::uint32_t i : ids) {
          const Sides s = classify(triangles_[i], normal, t.v0);
          back += s.back, front += s.front, both += s.back && s.front;
        }
        // No progress: one side holds every triangle the plane does not hold.
        if (back == ids.size() || front == ids.size()) continue;
        const std::size_t score = 3 * both + (back > front ? back - front : front - back);
        if (score < best_score) best_score = score, chosen = c;
      }
    }
    if (chosen == ids.size()) {
      nodes_[index].list = lists_.add(ids);
      return;
    }
    const auto& splitter = triangles_[ids[chosen]];
    Node node;
    node.normal = cross(splitter.v1 - splitter.v0, splitter.v2 - splitter.v0);
    node.point = splitter.v0;
    node.splitter = ids[chosen];
    node.leaf = false;
    std::vector<std::uint32_t> back, front, in_plane;
    double thickness = 0;
    for (const std::uint32_t i : ids) {
      const Sides s = classify(triangles_[i], node.normal, node.point);
      thickness = std::max(thickness, s.thickness);
      if (s.back) back.push_back(i);
      if (s.front) front.push_back(i);
      if (!s.back && !s.front) in_plane.push_back(i);
    }
    // Rounded up to T: a bound.
    node.thickness = T(thickness);
    if (double(node.thickness) < thickness)
      node.thickness = std::nextafter(node.thickness, std::numeric_limits<T>::infinity());
    node.list = lists_.add(in_plane);
    nodes_[index] = node;
    build(back, depth + 1);
    nodes_[index].front = static_cast<std::uint32_t>(nodes_.size());
    build(front, depth + 1);
  }

  std::vector<geom::Triangle<T>> triangles_;
  geom::Aabb<T> bounds_{};
  std::vector<Node> nodes_;
  TriangleLists lists_;
  std::size_t depth_ = 0;
};

}  // namespace rayrobust::accel
