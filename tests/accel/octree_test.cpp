// The octree (src/rayrobust/accel/octree.hpp) against the brute force of the same triangle
// kernel, on the mesh level's scenes where rounding matters (the thin-walled box, whose walls
// 2^-12 apart fall inside and on cell boundaries; the sphere 2^20 from the origin), in float
// and double, with rays aimed at the scene's box and rays lying in the cells' face planes. The
// deliberately wrong first-leaf traversal is caught at the mesh level
// (tests/verify/mesh_level_test.cpp).
#include "rayrobust/accel/octree.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/structure_support.hpp"

namespace {

namespace ra = rayrobust::accel;
namespace rt = rayrobust::test;

template <class T>
void keeps_the_brute_force(const std::string& name) {
  SCOPED_TRACE(name);
  const auto tris = rt::mesh_scene<T>(name);
  const ra::Octree<T> tree(tris);
  std::vector<rayrobust::geom::Aabb<T>> cells;
  for (std::size_t n = 0; n < tree.node_count(); ++n) cells.push_back(tree.cell_box(n));
  rt::expect_brute_forces_answer(tree, tris,
                                 {rt::rays_at_box(tris, 1000, 21),
                                  rt::rays_in_planes(cells, ra::bounds_of<T>(tris), 1000, 22)});
}

TEST(Octree, KeepsTheBruteForcesAnswer) {
  for (const char* name : {"thin_box", "far_sphere"}) {
    keeps_the_brute_force<float>(name);
    keeps_the_brute_force<double>(name);
  }
}

TEST(Octree, SubdividesDeterministicallyAndHandlesEmptyInput) {
  const auto tris = rt::mesh_scene<double>("sphere");
  const ra::Octree<double> a(tris), b(tris);
  EXPECT_EQ(a.node_count(), b.node_count());
  EXPECT_EQ(a.bytes(), b.bytes());
  EXPECT_GT(a.node_count(), tris.size() / ra::Octree<double>::leaf_size);
  const ra::Octree<double> empty(std::vector<rayrobust::geom::Triangle<double>>{});
  ra::Work w;
  EXPECT_FALSE(empty
                   .nearest({{0, 0, 0}, {1, 0, 0}},
                            rayrobust::kernels::aabb_variants[0].kernel_double,
                            rayrobust::kernels::triangle_variants[0].kernel_double, w)
                   .hit);
}

}  // namespace
