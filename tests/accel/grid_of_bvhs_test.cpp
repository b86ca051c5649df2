// The grid of BVHs (src/rayrobust/accel/grid_of_bvhs.hpp) against the brute force of the same
// triangle kernel, on the thin-walled box (walls on the coarse grid's bounds and inside its
// cells) and the sphere 2^20 from the origin, in float and double, with rays aimed at the
// scene's box and rays lying in its cells' face planes. The deliberately wrong first-leaf
// traversal is caught at the mesh level (tests/verify/mesh_level_test.cpp).
#include "rayrobust/accel/grid_of_bvhs.hpp"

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
  const ra::GridOfBvhs<T> composite(tris);
  std::vector<rayrobust::geom::Aabb<T>> cells;
  for (std::size_t c = 0; c < composite.grid().node_count(); ++c)
    cells.push_back(composite.grid().cell_box(c));
  rt::expect_brute_forces_answer(composite, tris,
                                 {rt::rays_at_box(tris, 1000, 41),
                                  rt::rays_in_planes(cells, ra::bounds_of<T>(tris), 1000, 42)});
}

TEST(GridOfBvhs, KeepsTheBruteForcesAnswer) {
  for (const char* name : {"thin_box", "far_sphere"}) {
    keeps_the_brute_force<float>(name);
    keeps_the_brute_force<double>(name);
  }
}

TEST(GridOfBvhs, IsACoarseGridOfCellBvhs) {
  const auto tris = rt::mesh_scene<double>("sphere");
  const ra::GridOfBvhs<double> composite(tris);
  const std::size_t cells = composite.grid().node_count();
  EXPECT_LT(cells, tris.size() / 8);
  EXPECT_GT(composite.node_count(), cells);  // the cells' BVHs have nodes of their own
}

}  // namespace
