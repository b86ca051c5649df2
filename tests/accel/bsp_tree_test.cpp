// The BSP tree (src/rayrobust/accel/bsp_tree.hpp) against the brute force of the same
// triangle kernel, on the mesh level's scenes where rounding matters (the thin-walled box,
// whose face planes hold whole faces of triangles; the sphere 2^20 from the origin, where
// dist = n . (o - p) rounds at large coordinates), in float and double, with rays aimed at the
// scene's box and rays lying in the tree's splitting planes (to within their rounding), where
// the sign of dist at the split is uncertain.
//   - The robust traversal keeps the brute force's answer on all of them.
//   - Auto-partition peels a convex mesh a triangle at a time: the sphere's tree is max_depth
//     deep.
#include "rayrobust/accel/bsp_tree.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "support/structure_support.hpp"

namespace {

namespace ra = rayrobust::accel;
namespace rg = rayrobust::geom;
namespace rt = rayrobust::test;

// Rays through points of splitting triangles' planes (near the triangles), lying in the plane
// (to within the rounding of their origin and direction) or crossing it at random, from 4
// bounding radii away. (From an origin on the scene's bounds going out, the kernel's t of the
// face it starts on rounds to about 1e-17, a hit the box test at the root rightly refuses: not
// the tree's to judge.)
template <class T>
std::vector<rg::Ray<T>> rays_on_planes(const ra::BspTree<T>& tree,
                                       const std::vector<rg::Triangle<T>>& tris, int count) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-0.5, 1.5), d(-1, 1);
  const auto splitters = tree.splitting_triangles();
  const auto b = rg::convert<double>(tree.bounds());
  const double reach = 2 * std::sqrt(dot(b.hi - b.lo, b.hi - b.lo));
  std::vector<rg::Ray<T>> out;
  for (int i = 0; i < count; ++i) {
    const auto t = rg::convert<double>(tris[splitters[rng() % splitters.size()]]);
    const auto o = t.v0 + u(rng) * (t.v1 - t.v0) + u(rng) * (t.v2 - t.v0);
    rg::Vec3<double> w{d(rng), d(rng), d(rng)};
    if (i % 2) w = cross(cross(t.v1 - t.v0, t.v2 - t.v0), w);  // in the plane
    w = (1 / std::sqrt(dot(w, w))) * w;
    out.push_back({rg::convert<T>(o - reach * w), rg::convert<T>(w)});
  }
  return out;
}

template <class T>
void keeps_the_brute_force(const std::string& name) {
  SCOPED_TRACE(name);
  const auto tris = rt::mesh_scene<T>(name);
  const ra::BspTree<T> tree(tris);
  rt::expect_brute_forces_answer(
      tree, tris, {rt::rays_at_box(tris, 1000, 32), rays_on_planes(tree, tris, 1000)});
}

TEST(BspTree, RobustTraversalKeepsTheBruteForcesAnswer) {
  for (const char* name : {"thin_box", "far_sphere"}) {
    keeps_the_brute_force<float>(name);
    keeps_the_brute_force<double>(name);
  }
}

TEST(BspTree, AutoPartitionOfAConvexMeshReachesItsDepthBound) {
  const auto sphere = rt::mesh_scene<double>("sphere");
  EXPECT_EQ(ra::BspTree<double>(sphere).depth(), std::size_t(ra::BspTree<double>::max_depth));
  // The thin box's planes each hold a face of triangles: a shallow tree.
  EXPECT_LT(ra::BspTree<double>(rt::mesh_scene<double>("thin_box")).depth(), 16u);
  const ra::BspTree<double> empty(std::vector<rg::Triangle<double>>{});
  ra::Work w;
  EXPECT_FALSE(empty
                   .nearest({{0, 0, 0}, {1, 0, 0}},
                            rayrobust::kernels::aabb_variants[0].kernel_double,
                            rayrobust::kernels::triangle_variants[0].kernel_double, w)
                   .hit);
}

}  // namespace
