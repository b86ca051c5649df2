// The k-d tree (src/rayrobust/accel/kd_tree.hpp) against the brute force of the same triangle
// kernel, on the mesh level's scenes where rounding matters: the thin-walled box (its walls
// 2^-12 apart, every face a candidate split plane, many triangles lying in split planes) and
// the sphere 2^20 from the origin (t_split's two roundings at large coordinates), in float and
// double, with rays aimed at the scene's box and rays lying in the tree's own split planes.
//   - The robust traversal keeps the brute force's answer bit for bit on all of them.
//   - The classic traversal (t_split compared as rounded, a ray in a split plane kept on one
//     side) loses hits on the rays lying in split planes (on the sphere and the fan; on the thin
//     box, whose in-plane rays meet walls across the plane, it loses none of these).
//   - The deliberately wrong first-leaf traversal reports farther hits.
#include "rayrobust/accel/kd_tree.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/structure_support.hpp"

namespace {

namespace ra = rayrobust::accel;
namespace rt = rayrobust::test;

constexpr const char* box = "aabb.robust";
constexpr const char* woop = "triangle.woop_watertight";

template <class T>
void robust_traversal_keeps_the_brute_force(const std::string& name) {
  SCOPED_TRACE(name);
  const auto tris = rt::mesh_scene<T>(name);
  const ra::KdTree<T> tree(tris);
  const auto at_box = rt::rays_at_box(tris, 1500, 11);
  const auto aimed = rt::against_brute_force(tree, tris, at_box, box, woop, ra::Traversal::nearest);
  EXPECT_EQ(aimed.differ, 0);
  EXPECT_GT(aimed.hits, aimed.rays / 4);  // the rays do meet the mesh
  const auto in_planes =
      rt::rays_in_planes(tree.split_rectangles(), ra::bounds_of<T>(tris), 1500, 12);
  const auto planar =
      rt::against_brute_force(tree, tris, in_planes, box, woop, ra::Traversal::nearest);
  EXPECT_EQ(planar.differ, 0);
  EXPECT_GT(planar.hits, 0);
}

TEST(KdTree, RobustTraversalKeepsTheBruteForcesAnswerDouble) {
  for (const char* name : {"thin_box", "far_sphere", "sphere", "fan"})
    robust_traversal_keeps_the_brute_force<double>(name);
}
TEST(KdTree, RobustTraversalKeepsTheBruteForcesAnswerFloat) {
  for (const char* name : {"thin_box", "far_sphere", "sphere", "fan"})
    robust_traversal_keeps_the_brute_force<float>(name);
}

// A ray lying in a split plane runs along the faces of the cells on both sides; the classic
// traversal visits one of them and loses what the kernel hits in the other: on the sphere, an
// edge's other triangle, which the brute force names at the same t (a lower index).
TEST(KdTree, ClassicTraversalLosesRaysLyingInSplitPlanes) {
  for (const char* name : {"sphere", "fan"}) {
    SCOPED_TRACE(name);
    const auto tris = rt::mesh_scene<double>(name);
    const ra::KdTree<double> tree(tris);
    const auto rays =
        rt::rays_in_planes(tree.split_rectangles(), ra::bounds_of<double>(tris), 1500, 12);
    const auto n =
        rt::against_brute_force(tree, tris, rays, box, woop, ra::Traversal::tight_pruning);
    EXPECT_GT(n.differ, 0);
  }
}

TEST(KdTree, FirstLeafTraversalReportsFartherHits) {
  const auto tris = rt::mesh_scene<double>("sphere");
  const ra::KdTree<double> tree(tris);
  const auto rays =
      rt::rays_in_planes(tree.split_rectangles(), ra::bounds_of<double>(tris), 1500, 12);
  const auto n =
      rt::against_brute_force(tree, tris, rays, box, woop, ra::Traversal::first_leaf_hit);
  EXPECT_GT(n.farther, 0);
  EXPECT_EQ(n.false_culls, 0);  // it stops early, it does not cull
}

TEST(KdTree, BuildIsDeterministicSplitsAndHandlesEmptyInput) {
  const auto tris = rt::mesh_scene<double>("sphere");
  const ra::KdTree<double> a(tris), b(tris);
  EXPECT_EQ(a.node_count(), b.node_count());
  EXPECT_EQ(a.bytes(), b.bytes());
  EXPECT_GT(a.split_rectangles().size(), tris.size() / 16);
  const ra::KdTree<double> empty(std::vector<rayrobust::geom::Triangle<double>>{});
  ra::Work w;
  EXPECT_FALSE(empty
                   .nearest({{0, 0, 0}, {1, 0, 0}},
                            rayrobust::kernels::aabb_variants[0].kernel_double,
                            rayrobust::kernels::triangle_variants[0].kernel_double, w)
                   .hit);
}

}  // namespace
