// The mesh level (src/rayrobust/verify/mesh_level.hpp) on its generated scenes, with few
// rays: its results do not depend on the thread count, the robust box test with
// woop_watertight and the nearest traversal keeps the brute force's answer, and the
// deliberately wrong box test and traversal are each caught by the claim they break.
#include "rayrobust/verify/mesh_level.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

namespace rv = rayrobust::verify;

std::vector<rv::Scene> generated_scenes() {
  std::vector<rv::Scene> out;
  for (auto& s : rv::default_scenes())
    if (s.source == "generated") out.push_back(std::move(s));
  return out;
}

rv::MeshLevelConfig small_config(unsigned threads) {
  rv::MeshLevelConfig c;
  c.rays = 192;
  c.image = 12;
  c.box_tests = {"aabb.robust", "aabb.wrong.uncorrected_far"};
  c.triangle_kernels = {"triangle.woop_watertight"};
  c.include_wrong = true;
  c.threads = threads;
  return c;
}

const rv::MeshClaim& claim(const rv::MeshLevelResult& r, const std::string& subject,
                           const std::string& scalar) {
  for (const auto& c : r.claims)
    if (c.subject == subject && c.scalar == scalar) return c;
  throw std::runtime_error("no claim for " + subject + " " + scalar);
}

TEST(MeshLevel, ResultsDoNotDependOnTheThreadCount) {
  const auto scenes = generated_scenes();
  ASSERT_EQ(scenes.size(), 4u);
  const auto one = rv::mesh_level_json(rv::run_mesh_level(small_config(1), scenes));
  const auto two = rv::mesh_level_json(rv::run_mesh_level(small_config(2), scenes));
  EXPECT_EQ(one.dump(), two.dump());
  // The rays do meet the meshes.
  std::uint64_t crossings = 0;
  for (const auto& k : one.at("kernels"))
    for (const auto& row : k.at("by_class")) crossings += row[1].get<std::uint64_t>();
  EXPECT_GT(crossings, 2000u);
}

TEST(MeshLevel, WrongBoxTestAndWrongTraversalBreakTheirClaim) {
  const auto r = rv::run_mesh_level(small_config(0), generated_scenes());
  for (const char* scalar : {"float", "double"}) {
    SCOPED_TRACE(scalar);
    const auto& good =
        claim(r, "bvh.sah / aabb.robust / triangle.woop_watertight / nearest", scalar);
    EXPECT_GT(good.tried, 0u);
    EXPECT_EQ(good.broken, 0u) << good.counterexample.dump();
    const auto& median =
        claim(r, "bvh.median / aabb.robust / triangle.woop_watertight / nearest", scalar);
    EXPECT_EQ(median.broken, 0u) << median.counterexample.dump();
    const auto& wrong_traversal =
        claim(r, "bvh.sah / aabb.robust / triangle.woop_watertight / wrong.first_leaf_hit", scalar);
    EXPECT_GT(wrong_traversal.broken, 0u);
    EXPECT_FALSE(wrong_traversal.counterexample.is_null());
    // The grid with its cell of margin keeps the brute force's answer (outside far_origin);
    // stopping at the first cell with a hit does not.
    const auto& grid = claim(r, "grid / aabb.robust / triangle.woop_watertight / nearest", scalar);
    EXPECT_GT(grid.tried, 0u);
    EXPECT_EQ(grid.broken, 0u) << grid.counterexample.dump();
    EXPECT_GT(
        claim(r, "grid / aabb.robust / triangle.woop_watertight / wrong.first_leaf_hit", scalar)
            .broken,
        0u);
  }
  // The k-d tree, the octree, the BSP tree and the grid of BVHs: the robust traversal keeps the
  // brute force's answer (the grid of BVHs outside far_origin, as the grid), stopping at the
  // first leaf with a hit does not.
  for (const char* structure : {"kd.sah", "octree", "bsp", "grid_of_bvhs"})
    for (const char* scalar : {"float", "double"}) {
      SCOPED_TRACE(std::string(structure) + " " + scalar);
      const std::string config =
          std::string(structure) + " / aabb.robust / triangle.woop_watertight / ";
      const auto& good = claim(r, config + "nearest", scalar);
      EXPECT_GT(good.tried, 0u);
      EXPECT_EQ(good.broken, 0u) << good.counterexample.dump();
      EXPECT_GT(claim(r, config + "wrong.first_leaf_hit", scalar).broken, 0u);
    }
  // Ize's correction left out: rays touching node boxes' edges are lost in float.
  const auto& wrong_box = claim(
      r, "bvh.sah / aabb.wrong.uncorrected_far / triangle.woop_watertight / nearest", "float");
  EXPECT_GT(wrong_box.broken, 0u);
}

// woop_watertight leaks nothing outside far_origin: every ray the exact oracle finds going
// through a closed scene's volume is hit (a regression of the kernel, of the oracle or of the
// sliver rule would show here).
TEST(MeshLevel, WoopWatertightLeaksNothingOutsideFarOrigins) {
  const auto r = rv::run_mesh_level(small_config(0), generated_scenes());
  for (const char* scalar : {"float", "double"}) {
    SCOPED_TRACE(scalar);
    const auto& woop = claim(r, "triangle.woop_watertight", scalar);
    EXPECT_GT(woop.tried, 1000u);
    EXPECT_EQ(woop.broken, 0u) << woop.counterexample.dump();
  }
}

// A ray grazing a silhouette within rounding is a sliver loss, not a leak: fandisk's in_plane
// ray 224 in double crosses a triangle 2^-53 inside its edge, whose neighbour across it is 2^-58
// from containing the ray (edge-on), and runs along that face to an exact exit far away;
// woop_watertight misses it (measured; grazes_silhouette in mesh_level.cpp). Without the graze
// rule it is a leak and breaks no_leak. Skipped where CGAL's demo meshes are not installed.
TEST(MeshLevel, AGrazeOfAnEdgeOnFaceIsNoLeak) {
  const std::string dir = rv::mesh_directory();
  if (dir.empty()) GTEST_SKIP() << "CGAL's demo meshes (libcgal-demo) are not installed";
  std::vector<rv::Scene> fandisk;
  for (auto& s : rv::default_scenes())
    if (s.name == "fandisk") fandisk.push_back(std::move(s));
  if (fandisk.empty()) GTEST_SKIP() << "fandisk is not among the default scenes";
  rv::MeshLevelConfig c;
  c.rays = 225;  // in_plane ray 224 is the graze
  c.image = 1;
  c.scalars = {"double"};
  c.box_tests = {"aabb.robust"};
  c.triangle_kernels = {"triangle.woop_watertight"};
  const auto r = rv::run_mesh_level(c, fandisk);
  const auto& woop = claim(r, "triangle.woop_watertight", "double");
  EXPECT_EQ(woop.broken, 0u) << woop.counterexample.dump();
  std::uint64_t slivers = 0;
  for (const auto& t : r.kernels)
    if (t.kernel == "triangle.woop_watertight") slivers += t.by_class[4].sliver_losses;  // in_plane
  EXPECT_GE(slivers, 1u);
}

// The no_leak check can fail: woop_strict_edge (the edge opposite v2 rejected at 0, in both
// triangles of a shared edge where it is that edge in both) leaks on the closed generated
// meshes through the rays aimed exactly at their edges (edge crossings: a boundary for the
// exact oracle, judged as crossings) and breaks no_leak in both scalars, while
// woop_watertight, judged on the same rays, holds it. A wrong kernel judges no structure.
// (woop_strict_edge_v0 and woop_edge_from_vertex, which break watertight on the triangle
// family's shared-edge classes, leak on none of these rays: measured, not claimed.)
TEST(MeshLevel, AWrongWatertightKernelBreaksNoLeak) {
  auto c = small_config(0);
  c.box_tests = {"aabb.robust"};
  c.include_wrong = false;
  c.triangle_kernels = {"triangle.woop_watertight", "triangle.wrong.woop_strict_edge"};
  const auto r = rv::run_mesh_level(c, generated_scenes());
  for (const char* scalar : {"float", "double"}) {
    SCOPED_TRACE(scalar);
    const auto& wrong = claim(r, "triangle.wrong.woop_strict_edge", scalar);
    EXPECT_GT(wrong.broken, 0u);
    EXPECT_FALSE(wrong.counterexample.is_null());
    const auto& woop = claim(r, "triangle.woop_watertight", scalar);
    EXPECT_EQ(woop.tried, wrong.tried);
    EXPECT_EQ(woop.broken, 0u) << woop.counterexample.dump();
  }
  // The edge crossings are judged: both kernels see the same ones, and there are some.
  std::uint64_t edge_crossings = 0;
  for (const auto& t : r.kernels)
    if (t.kernel == "triangle.woop_watertight")
      for (const auto& n : t.by_class) edge_crossings += n.edge_crossings;
  EXPECT_GT(edge_crossings, 20u);
  for (const auto& cfg : rv::structure_configs(c))
    EXPECT_EQ(cfg.kernel, "triangle.woop_watertight");
  EXPECT_TRUE(rv::mesh_level_judges("triangle.wrong.woop_strict_edge"));
  EXPECT_FALSE(rv::mesh_level_judges("triangle.wrong.moller_trumbore_no_t_check"));
}

TEST(MeshLevel, RefusesWhatItCannotRun) {
  auto c = small_config(1);
  c.box_tests = {"aabb.nosuch"};
  EXPECT_THROW(rv::run_mesh_level(c, generated_scenes()), std::invalid_argument);
  c = small_config(1);
  c.image = 0;
  EXPECT_THROW(rv::run_mesh_level(c, generated_scenes()), std::invalid_argument);
  c = small_config(1);
  c.triangle_kernels = {"triangle.wrong.woop_strict_edge"};  // no correct kernel for structures
  EXPECT_THROW(rv::run_mesh_level(c, generated_scenes()), std::invalid_argument);
  rv::Scene empty{"empty", "generated", {}, true};
  EXPECT_THROW(rv::run_mesh_level(small_config(1), {empty}), std::invalid_argument);
}

}  // namespace
