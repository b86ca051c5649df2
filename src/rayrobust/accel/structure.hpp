// What the mesh level's structures (issue 14) share, written once: the hit they report and
// the rule that keeps the nearest (the brute force's rule), the work a ray cost, the boxes'
// geometry, the surface area heuristic's weight, the leaf loop, the pruning slack, and the two
// traversal skeletons with their stacks:
//   - nearest_in_boxes: a tree of boxes (the BVH, the octree, and the cells' BVHs of the grid of
//     BVHs): each node's box tested with the box kernel, a node skipped when the test misses or
//     when its entry lies beyond the nearest hit so far, children pushed far first;
//   - nearest_by_planes: a tree of split planes (the k-d tree, the BSP tree): the ray's
//     parameter interval [t0, t1] cut at each inner node's plane, t_split = -dist / denom, the
//     near side first (the classic front-to-back traversal, Jansen 1986; as in Havran's thesis,
//     "Heuristic Ray Shooting Algorithms", 2000, and pbrt's KdTreeAccel), with the rounding of
//     dist, denom and t_split bounded or, for the classic traversal, ignored.
// Header-only and CGAL-free like the kernels.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/aabb.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/triangle.hpp"
#include "rayrobust/kernels/aabb.hpp"
#include "rayrobust/kernels/triangle.hpp"

namespace rayrobust::accel {

template <class T>
using BoxTest = kernels::AabbHit<T> (*)(const geom::Ray<T>&, const geom::Aabb<T>&);
template <class T>
using TriangleTest = kernels::TriangleHit<T> (*)(const geom::Ray<T>&, const geom::Triangle<T>&);

// The nearest hit a structure (or the brute force) reports: its t and the triangle's index
// in the input soup; triangle -1 for a miss.
template <class T>
struct MeshHit {
  bool hit = false;
  T t = std::numeric_limits<T>::infinity();
  std::int32_t triangle = -1;
};

// What a ray cost: nodes visited (boxes tested, or cells walked) and triangles tested.
struct Work {
  std::uint64_t nodes = 0, triangle_tests = 0;
};

// nearest: the structure's robust traversal: every comparison of rounded parameters made with
// a bound on their rounding, so that it does not lose the brute force's nearest hit. A node
// is pruned when its entry parameter exceeds the nearest hit so far by more than a slack of
// 2^-(digits - 8) of it (256 ulps, prune_slack): a box's t_near and the triangle kernel's t
// are each rounded, so a triangle on a box's face can have a computed t below the box's
// computed entry.
// tight_pruning compares rounded parameters as they are, as many traversals do: for the
// box trees and the grid the pruning; for the split-plane trees the classic traversal
// (t_split against t0 and t1 as rounded, the origin's side by the sign of its rounded
// distance, a ray parallel to a plane kept on its side: one ray lying in a split plane sees one
// side of it only).
// first_leaf_hit is deliberately wrong: it returns the nearest hit of the first leaf (or
// cell) that has one, as a traversal that forgets to keep going does; on a mesh where a ray
// meets several triangles it reports farther hits than the brute force (wrong_nearest).
enum class Traversal : std::uint8_t { nearest, tight_pruning, first_leaf_hit };

// A hit replaces the nearest so far at a smaller t, or at an equal t with a smaller input
// index: the brute force and a structure name the same triangle whatever their order.
template <class T>
void keep_nearest(MeshHit<T>& best, const kernels::TriangleHit<T>& h, std::size_t index) {
  const auto i = static_cast<std::int32_t>(index);
  if (h.hit && (!best.hit || h.t < best.t || (h.t == best.t && i < best.triangle)))
    best = {true, h.t, i};
}

// 1 + 2^-(digits - 8): the relative slack of the robust pruning (above).
template <class T>
constexpr T prune_slack = T(1) + T(1) / T(std::uint64_t{1} << (std::numeric_limits<T>::digits - 8));

// The bound past which a node's entry parameter prunes it, for a nearest hit at t.
template <class T>
T pruning_bound(T t, Traversal traversal) {
  return traversal == Traversal::tight_pruning ? t : t * prune_slack<T>;
}

// A triangle's box (exact: min and max do not round), a box grown by another, and whether a
// point is in a box (its faces included): the structures' shared geometry.
template <class T>
geom::Aabb<T> box_of(const geom::Triangle<T>& t) {
  geom::Aabb<T> b{t.v0, t.v0};
  for (const auto* v : {&t.v1, &t.v2})
    for (std::size_t k = 0; k < 3; ++k) {
      b.lo[k] = std::min(b.lo[k], (*v)[k]);
      b.hi[k] = std::max(b.hi[k], (*v)[k]);
    }
  return b;
}
template <class T>
void grow(geom::Aabb<T>& b, const geom::Aabb<T>& o) {
  for (std::size_t k = 0; k < 3; ++k) {
    b.lo[k] = std::min(b.lo[k], o.lo[k]);
    b.hi[k] = std::max(b.hi[k], o.hi[k]);
  }
}
template <class T>
bool contains(const geom::Aabb<T>& b, const geom::Vec3<T>& p) {
  for (std::size_t k = 0; k < 3; ++k)
    if (!(b.lo[k] <= p[k] && p[k] <= b.hi[k])) return false;
  return true;
}
// The closed boxes share a point.
template <class T>
bool overlaps(const geom::Aabb<T>& a, const geom::Aabb<T>& b) {
  for (std::size_t k = 0; k < 3; ++k)
    if (!(a.lo[k] <= b.hi[k] && b.lo[k] <= a.hi[k])) return false;
  return true;
}
// The bounds of a soup (its first triangle's box for one, the empty box {0, 0} for none).
template <class T>
geom::Aabb<T> bounds_of(std::span<const geom::Triangle<T>> triangles) {
  if (triangles.empty()) return {};
  geom::Aabb<T> b = box_of(triangles[0]);
  for (const auto& t : triangles) grow(b, box_of(t));
  return b;
}

// Half a box's surface area, in double whatever T: areas only steer builds.
template <class T>
double half_area(const geom::Aabb<T>& b) {
  const double x = double(b.hi.x) - double(b.lo.x), y = double(b.hi.y) - double(b.lo.y),
               z = double(b.hi.z) - double(b.lo.z);
  return x * y + y * z + z * x;
}

// The surface area heuristic (J. Goldsmith, J. Salmon, "Automatic Creation of Object
// Hierarchies for Ray Tracing", IEEE CG&A 7(5), 1987; J. D. MacDonald, K. S. Booth,
// "Heuristics for Ray Tracing Using Space Subdivision", The Visual Computer 6, 1990): a split's
// expected triangle tests, up to the parent's area, are each side's count times its half area.
// The BVH minimises this weight; the k-d tree adds its traversal cost and compares it with a
// leaf's (kd_tree.hpp).
inline double sah_weight(double left_area, std::size_t n_left, double right_area,
                         std::size_t n_right) {
  return double(n_left) * left_area + double(n_right) * right_area;
}

// The leaf loop: triangles ids[0 .. n) (their input indices), triangle j read as at(j).
template <class T, class At>
void test_triangles(const geom::Ray<T>& ray, TriangleTest<T> test,
                    std::span<const std::uint32_t> ids, At&& at, MeshHit<T>& best, Work& work) {
  for (std::size_t j = 0; j < ids.size(); ++j) {
    ++work.triangle_tests;
    keep_nearest(best, test(ray, at(j)), ids[j]);
  }
}

// Lists of input indices, one per leaf (or cell), in one array: list i is
// items[start[i] .. start[i + 1]), tested over the soup in input order.
class TriangleLists {
 public:
  TriangleLists() : start_{0} {}
  std::uint32_t add(std::span<const std::uint32_t> ids) {
    items_.insert(items_.end(), ids.begin(), ids.end());
    start_.push_back(static_cast<std::uint32_t>(items_.size()));
    return static_cast<std::uint32_t>(start_.size() - 2);
  }
  std::span<const std::uint32_t> list(std::size_t i) const {
    return {items_.data() + start_[i], items_.data() + start_[i + 1]};
  }
  std::size_t size() const { return start_.size() - 1; }
  std::size_t bytes() const { return (start_.size() + items_.size()) * sizeof(std::uint32_t); }
  template <class T>
  void test(std::size_t i, std::span<const geom::Triangle<T>> triangles, const geom::Ray<T>& ray,
            TriangleTest<T> test, MeshHit<T>& best, Work& work) const {
    const auto ids = list(i);
    test_triangles(
        ray, test, ids,
        [&](std::size_t j) -> const geom::Triangle<T>& { return triangles[ids[j]]; }, best, work);
  }

 private:
  std::vector<std::uint32_t> start_, items_;
};

// The triangle kernel over every triangle.
template <class T>
MeshHit<T> brute_force(const geom::Ray<T>& ray, std::span<const geom::Triangle<T>> triangles,
                       TriangleTest<T> test, Work& work) {
  MeshHit<T> best;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    ++work.triangle_tests;
    keep_nearest(best, test(ray, triangles[i]), i);
  }
  return best;
}

// --- A tree of boxes -----------------------------------------------------------------------
// Tree gives box(n), is_leaf(n), test_leaf(n, ray, test, best, work) and
// push_children(n, ray, push), which pushes the children far first (the near one is taken
// next); node 0 is the root. `best` comes in as the nearest hit so far (a miss to start): a
// node is skipped when its box test misses, or when its entry parameter is past `best`'s
// (pruning_bound), unless the origin is inside it (the box test then reports its exit).
// StackSize bounds the pending nodes (the tree's depth times its children but one, plus one).
template <std::size_t StackSize, class T, class Tree>
void nearest_in_boxes(const Tree& tree, const geom::Ray<T>& ray, BoxTest<T> box_test,
                      TriangleTest<T> triangle_test, Work& work, Traversal traversal,
                      MeshHit<T>& best) {
  std::array<std::uint32_t, StackSize> stack;
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t n = stack[--top];
    ++work.nodes;
    const geom::Aabb<T>& box = tree.box(n);
    const kernels::AabbHit<T> b = box_test(ray, box);
    if (!b.hit) continue;
    if (best.hit && b.t > pruning_bound(best.t, traversal) && !contains(box, ray.origin)) continue;
    if (tree.is_leaf(n)) {
      tree.test_leaf(n, ray, triangle_test, best, work);
      if (traversal == Traversal::first_leaf_hit && best.hit) return;
      continue;
    }
    tree.push_children(n, ray, [&](std::uint32_t child) { stack[top++] = child; });
  }
}

// --- A tree of split planes ----------------------------------------------------------------
// At an inner node, the ray against its plane: dist, the origin's signed distance (positive on
// the front side), and denom, the direction's rate along the same normal, so that the ray
// meets the plane at t_split = -dist / denom; each with a bound on its rounding error (the
// k-d tree's dist = o_k - s has an exact sign and denom = d_k is exact: zero bounds).
template <class T>
struct PlaneSide {
  T dist, dist_error, denom, denom_error;
};

// The root's parameter interval: from the box test's entry (0 when the origin is inside) to
// the slab exit, min over the axes of the far slab's parameter, NaN (an origin in a slab's
// plane, the direction parallel to it) skipped; for the robust traversal widened by Ize's
// 1 + 2 gamma(3) (T. Ize, "Robust BVH Ray Traversal", JCGT 2(2), 2013), which bounds the
// rounding of (bound - o_k) / d_k.
template <class T>
T slab_exit(const geom::Ray<T>& ray, const geom::Aabb<T>& box, bool widened) {
  T t_far = std::numeric_limits<T>::infinity();
  for (std::size_t k = 0; k < 3; ++k) {
    const T d = ray.direction[k];
    const T t = ((std::signbit(d) ? box.lo[k] : box.hi[k]) - ray.origin[k]) / d;
    if (t < t_far) t_far = t;
  }
  return widened ? t_far * kernels::ize_factor<T>() : t_far;
}

// The relative error bound of t_split's enclosure: the rounding of dist (or of dist and
// its bound), of the quotient and of the widening itself, gamma(6) with room to spare.
template <class T>
constexpr T split_bound = fp::gamma<T>(6);

// Tree gives bounds(), is_leaf(n), test_node(n, ray, test, best, work) (a leaf's triangles,
// or an inner node's own, as the BSP's triangles in its plane), side(n, ray) (a PlaneSide)
// and children(n) ({back, front}); node 0 is the root.
// The robust traversal (nearest) cuts [t0, t1] at the enclosure [t_lo, t_hi] of t_split,
// giving the near side [t0, min(t1, t_hi)] and the far side [max(t0, t_lo), t1], and takes
// both sides whole when the origin's side is uncertain (|dist| <= its bound: a ray starting in
// the plane, or lying in it); a direction whose rate may be zero (|denom| <= its bound) meets
// the plane no sooner than t_lo, perhaps never. The classic one (tight_pruning) compares the
// rounded t_split with t0 and t1 as it is and keeps a ray parallel to the plane on its
// origin's side (pbrt's rule: an origin in the plane goes with the direction's sign).
template <std::size_t StackSize, class T, class Tree>
MeshHit<T> nearest_by_planes(const Tree& tree, const geom::Ray<T>& ray, BoxTest<T> box_test,
                             TriangleTest<T> triangle_test, Work& work, Traversal traversal) {
  MeshHit<T> best;
  ++work.nodes;
  const kernels::AabbHit<T> entry = box_test(ray, tree.bounds());
  if (!entry.hit) return best;
  const bool classic = traversal == Traversal::tight_pruning;
  struct Pending {
    std::uint32_t node;
    T t0, t1;
  };
  std::array<Pending, StackSize> stack;
  std::size_t top = 0;
  stack[top++] = {0, contains(tree.bounds(), ray.origin) ? T(0) : std::max(T(0), entry.t),
                  slab_exit(ray, tree.bounds(), !classic)};
  while (top > 0) {
    auto [n, t0, t1] = stack[--top];
    for (;;) {
      if (best.hit && t0 > pruning_bound(best.t, traversal)) break;
      ++work.nodes;
      tree.test_node(n, ray, triangle_test, best, work);
      if (tree.is_leaf(n)) {
        if (traversal == Traversal::first_leaf_hit && best.hit) return best;
        break;
      }
      const PlaneSide<T> s = tree.side(n, ray);
      const auto [back, front] = tree.children(n);
      if (classic) {
        const bool back_first = s.dist < 0 || (s.dist == 0 && s.denom <= 0);
        const std::uint32_t near = back_first ? back : front, far = back_first ? front : back;
        if (s.denom == 0) {
          n = near;
          continue;
        }
        const T t = -s.dist / s.denom;
        if (t > t1 || t <= 0) {
          n = near;
        } else if (t < t0) {
          n = far;
        } else {
          stack[top++] = {far, t, t1};
          n = near, t1 = t;
        }
        continue;
      }
      if (!(std::abs(s.dist) > s.dist_error)) {  // the origin's side uncertain: both, whole
        stack[top++] = {front, t0, t1};
        n = back;
        continue;
      }
      const bool back_near = s.dist < 0;
      const std::uint32_t near = back_near ? back : front, far = back_near ? front : back;
      const bool parallel = !(std::abs(s.denom) > s.denom_error);
      // Toward the plane: the rate's sign opposite to the distance's, or unknown.
      if (!parallel && std::signbit(s.denom) == back_near) {
        n = near;
        continue;
      }
      const T distance = std::abs(s.dist);
      const T t_lo =
          (distance - s.dist_error) / (std::abs(s.denom) + s.denom_error) * (T(1) - split_bound<T>);
      const T t_hi = parallel ? std::numeric_limits<T>::infinity()
                              : (distance + s.dist_error) / (std::abs(s.denom) - s.denom_error) *
                                    (T(1) + split_bound<T>);
      if (!(t_lo <= t1)) {
        n = near;
      } else if (t_hi < t0) {
        n = far;
      } else {
        stack[top++] = {far, std::max(t0, t_lo), t1};
        n = near, t1 = std::min(t1, t_hi);
      }
    }
  }
  return best;
}

}  // namespace rayrobust::accel
