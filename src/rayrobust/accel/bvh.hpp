// A bounding volume hierarchy over a triangle soup, the first acceleration structure of the
// mesh level (issue 14): built in T (float or double) by binned SAH or by median split,
// traversed with any box-test kernel and any triangle kernel of kernels/ (their function
// pointers, as the variant lists hold them). What a structure loses is kept apart from
// what its triangle kernel loses: `brute_force` (structure.hpp) runs the same triangle kernel over
// every triangle, so a ray the brute force hits and the hierarchy misses is the structure's
// false cull, whatever the exact answer (oracle/mesh_oracle.hpp) says.
//
// Header-only and CGAL-free like the kernels: a renderer can read it as it reads theirs.
//
// Node boxes are the componentwise min and max of their triangles' vertices in T, exact
// (min and max do not round), so every box holds its triangles exactly: a box test that
// is conservative (kernels::claims::conservative) never culls a node whose triangles the
// kernel would hit. The traversal is the usual nearest-hit loop (nearest_in_boxes,
// structure.hpp): a stack, children pushed far first (by the sign of the ray's direction on the
// node's split axis), a node skipped when its box test misses or when its entry parameter exceeds
// the nearest hit so far (not when the origin is inside the box, where the box test reports its
// exit). The build's choices (bins, leaf size, the SAH's costs) are fixed constants, so a hierarchy
// is a function of its triangles alone: deterministic.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <span>
#include <string_view>
#include <vector>

#include "rayrobust/accel/structure.hpp"

namespace rayrobust::accel {

enum class Split : std::uint8_t { sah_binned, median };
constexpr std::string_view to_string(Split s) { return s == Split::sah_binned ? "sah" : "median"; }

template <class T>
class Bvh {
 public:
  // Leaves hold at most leaf_size triangles, unless their centroids coincide.
  static constexpr std::size_t leaf_size = 4;
  static constexpr int bins = 12;
  // Below this depth every node splits as its rule says; at it, a leaf, whatever its size,
  // so that the traversal's fixed stack (max_depth + 1 entries deep at most) cannot overflow.
  static constexpr int max_depth = 100;

  // Over triangles, named by their index there; or over triangles[ids[i]], named ids[i].
  Bvh(std::span<const geom::Triangle<T>> triangles, Split split)
      : Bvh(triangles, all_of(triangles.size()), split) {}
  Bvh(std::span<const geom::Triangle<T>> triangles, std::span<const std::uint32_t> ids, Split split)
      : split_(split) {
    const std::size_t n = ids.size();
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), std::uint32_t{0});
    triangles_.reserve(n);
    for (const std::uint32_t i : ids) triangles_.push_back(triangles[i]);
    centroids_.reserve(n);
    for (const auto& t : triangles_) centroids_.push_back(centroid(box_of(t)));
    nodes_.reserve(2 * n + 1);
    if (n > 0) build(0, n, 0);
    // The leaves' triangles in leaf order, for the traversal's locality; order_ then names
    // each by its index in the input.
    std::vector<geom::Triangle<T>> ordered;
    ordered.reserve(n);
    for (std::uint32_t& i : order_) {
      ordered.push_back(triangles_[i]);
      i = ids[i];
    }
    triangles_ = std::move(ordered);
    centroids_ = {};
    centroids_.shrink_to_fit();
  }

  MeshHit<T> nearest(const geom::Ray<T>& ray, BoxTest<T> box_test, TriangleTest<T> triangle_test,
                     Work& work, Traversal traversal = Traversal::nearest) const {
    MeshHit<T> best;
    nearest(ray, box_test, triangle_test, work, traversal, best);
    return best;
  }
  // The same from the nearest hit so far, best (the grid of BVHs' cells).
  void nearest(const geom::Ray<T>& ray, BoxTest<T> box_test, TriangleTest<T> triangle_test,
               Work& work, Traversal traversal, MeshHit<T>& best) const {
    if (!nodes_.empty())
      nearest_in_boxes<max_depth + 2>(*this, ray, box_test, triangle_test, work, traversal, best);
  }

  // The tree, as nearest_in_boxes reads it.
  const geom::Aabb<T>& box(std::uint32_t n) const { return nodes_[n].box; }
  bool is_leaf(std::uint32_t n) const { return nodes_[n].count > 0; }
  void test_leaf(std::uint32_t n, const geom::Ray<T>& ray, TriangleTest<T> test, MeshHit<T>& best,
                 Work& work) const {
    const Node& node = nodes_[n];
    // By the input's index, so that the brute force and the hierarchy name a triangle alike.
    test_triangles(
        ray, test, std::span<const std::uint32_t>(order_.data() + node.first, node.count),
        [&](std::size_t j) -> const geom::Triangle<T>& { return triangles_[node.first + j]; }, best,
        work);
  }
  // Children: the near one last on the stack, so it is taken first.
  template <class Push>
  void push_children(std::uint32_t n, const geom::Ray<T>& ray, Push&& push) const {
    const Node& node = nodes_[n];
    const std::uint32_t left = n + 1, right = node.first;
    const bool negative = std::signbit(ray.direction[node.axis]);
    push(negative ? left : right);
    push(negative ? right : left);
  }

  std::size_t node_count() const { return nodes_.size(); }
  // Node i's box (the root is node 0): what structure-aware rays are aimed at.
  const geom::Aabb<T>& node_box(std::size_t i) const { return nodes_.at(i).box; }
  // The memory the traversal reads: nodes, triangles and their input indices.
  std::size_t bytes() const {
    return nodes_.size() * sizeof(Node) + triangles_.size() * sizeof(geom::Triangle<T>) +
           order_.size() * sizeof(std::uint32_t);
  }
  Split split() const { return split_; }

 private:
  // A leaf (count > 0) holds triangles [first, first + count) of triangles_; an inner node
  // has its left child next to it and its right child at `first`.
  struct Node {
    geom::Aabb<T> box;
    std::uint32_t first = 0, count = 0;
    std::uint8_t axis = 0;
  };

  static std::vector<std::uint32_t> all_of(std::size_t n) {
    std::vector<std::uint32_t> ids(n);
    std::iota(ids.begin(), ids.end(), std::uint32_t{0});
    return ids;
  }
  // Centroids only steer the build: in double, whatever T.
  static geom::Vec3<double> centroid(const geom::Aabb<T>& b) {
    return {0.5 * (double(b.lo.x) + double(b.hi.x)), 0.5 * (double(b.lo.y) + double(b.hi.y)),
            0.5 * (double(b.lo.z) + double(b.hi.z))};
  }
  // Builds the node for order_[begin, end) and returns its index.
  std::uint32_t build(std::size_t begin, std::size_t end, int depth) {
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({});
    geom::Aabb<T> box = box_of(triangles_[order_[begin]]);
    double c_lo[3], c_hi[3];
    for (std::size_t k = 0; k < 3; ++k) c_lo[k] = c_hi[k] = centroids_[order_[begin]][k];
    for (std::size_t i = begin; i < end; ++i) {
      grow(box, box_of(triangles_[order_[i]]));
      for (std::size_t k = 0; k < 3; ++k) {
        c_lo[k] = std::min(c_lo[k], centroids_[order_[i]][k]);
        c_hi[k] = std::max(c_hi[k], centroids_[order_[i]][k]);
      }
    }
    nodes_[index].box = box;
    const std::size_t count = end - begin;
    std::size_t axis = 0;
    for (std::size_t k = 1; k < 3; ++k)
      if (c_hi[k] - c_lo[k] > c_hi[axis] - c_lo[axis]) axis = k;
    const double extent = c_hi[axis] - c_lo[axis];
    if (count <= leaf_size || !(extent > 0) || depth >= max_depth) return leaf(index, begin, count);

    std::size_t mid = begin + count / 2;
    const auto by_axis = [&](std::uint32_t a, std::uint32_t b) {
      const double ca = centroids_[a][axis], cb = centroids_[b][axis];
      return ca < cb || (ca == cb && a < b);
    };
    if (split_ == Split::median) {
      std::nth_element(order_.begin() + std::ptrdiff_t(begin), order_.begin() + std::ptrdiff_t(mid),
                       order_.begin() + std::ptrdiff_t(end), by_axis);
    } else {
      // Binned SAH (Wald, "On fast Construction of SAH-based Bounding Volume Hierarchies",
      // 2007): centroids in `bins` equal bins along the axis, the split between bins with
      // the least count-weighted half areas; a leaf where no split beats its own cost.
      std::array<std::size_t, bins> n{};
      std::array<geom::Aabb<T>, bins> b{};
      const auto bin_of = [&](std::uint32_t i) {
        const int j = int(double(bins) * (centroids_[i][axis] - c_lo[axis]) / extent);
        return std::clamp(j, 0, bins - 1);
      };
      for (std::size_t i = begin; i < end; ++i) {
        const int j = bin_of(order_[i]);
        const auto tb = box_of(triangles_[order_[i]]);
        if (n[std::size_t(j)]++ == 0)
          b[std::size_t(j)] = tb;
        else
          grow(b[std::size_t(j)], tb);
      }
      double best_cost = std::numeric_limits<double>::infinity();
      int best_split = -1;
      for (int s = 1; s < bins; ++s) {
        std::size_t nl = 0, nr = 0;
        geom::Aabb<T> bl{}, br{};
        for (int j = 0; j < bins; ++j) {
          const auto uj = std::size_t(j);
          if (n[uj] == 0) continue;
          auto& side = j < s ? bl : br;
          auto& ns = j < s ? nl : nr;
          if (ns == 0)
            side = b[uj];
          else
            grow(side, b[uj]);
          ns += n[uj];
        }
        if (nl == 0 || nr == 0) continue;
        const double cost = sah_weight(half_area(bl), nl, half_area(br), nr);
        if (cost < best_cost) {
          best_cost = cost;
          best_split = s;
        }
      }
      // The costs of traversing a node and of testing a triangle taken as equal.
      if (best_split < 0) return leaf(index, begin, count);
      const auto first_right = std::partition(
          order_.begin() + std::ptrdiff_t(begin), order_.begin() + std::ptrdiff_t(end),
          [&](std::uint32_t i) { return bin_of(i) < best_split; });
      mid = std::size_t(first_right - order_.begin());
      // Within each side, by index: std::partition's order is the library's own.
      std::sort(order_.begin() + std::ptrdiff_t(begin), order_.begin() + std::ptrdiff_t(mid));
      std::sort(order_.begin() + std::ptrdiff_t(mid), order_.begin() + std::ptrdiff_t(end));
    }
    nodes_[index].axis = static_cast<std::uint8_t>(axis);
    build(begin, mid, depth + 1);
    const std::uint32_t right = build(mid, end, depth + 1);
    nodes_[index].first = right;
    return index;
  }
  std::uint32_t leaf(std::uint32_t index, std::size_t begin, std::size_t count) {
    nodes_[index].first = static_cast<std::uint32_t>(begin);
    nodes_[index].count = static_cast<std::uint32_t>(count);
    return index;
  }

  Split split_;
  std::vector<Node> nodes_;
  std::vector<geom::Triangle<T>> triangles_;
  std::vector<std::uint32_t> order_;  // triangles_[i] is input triangle order_[i]
  std::vector<geom::Vec3<double>> centroids_;
};

}  // namespace rayrobust::accel
