// The mesh level (issue 14): a ray meets a whole triangle mesh through an acceleration
// structure (src/rayrobust/accel/), and three answers are kept apart:
//   - the exact nearest event over all triangles (oracle/mesh_oracle.hpp);
//   - the brute force: the triangle kernel over every triangle (accel::brute_force);
//   - the structure's: built over the same triangles, traversed with a box test and the
//     same triangle kernel.
// The kernel's error is the brute force against the exact answer; the structure's is the
// structure against the brute force, whatever the exact answer says:
//   leak          the exact ray crosses a triangle of a closed mesh strictly inside it (it
//                 enters or leaves the volume there) and the brute force hits nothing,
//                 where the next exact event along the ray is not on a triangle sharing a
//                 vertex with it (the ray goes through the volume); also where the exact
//                 ray goes through the inside of an edge two triangles share, crossing both
//                 planes from the same side (through the surface, not along a fold), and
//                 the brute force hits neither (an edge_crossing: a watertight kernel hits
//                 one of the two, so a strict edge test's hole at shared edges is a leak);
//   sliver_loss   the same where the next event is on such a neighbour: the ray nicks the
//                 volume in and out across a silhouette's fold. A watertight kernel keeps
//                 the winding number of the projected surface, so it may lose both
//                 crossings of such a pair (a ray nearly in both triangles' planes, their
//                 edge functions ill-conditioned) but never one alone. Also where the ray
//                 grazes a silhouette: it crosses within 64 units of the scalar's rounding of
//                 the triangle's boundary and lies as near the plane of a triangle across one
//                 of its edges (that face edge-on), running along the surface within the
//                 kernel's rounding where no second triangle covers the edge's far side;
//   false_hit     the exact ray meets nothing and the brute force hits;
//   false_cull    the brute force hits and the structure misses;
//   wrong_nearest the structure's hit is farther than the brute force's (or another
//                 triangle at the same t).
// A ray whose nearest exact event is a contact (an edge, a vertex, a ray in a triangle's
// plane) is a `boundary`: a watertight kernel hits one of the triangles there, or none where
// the contact is a graze of a silhouette, so it is counted, not judged.
//
// Scenes are generated (a tessellated sphere, the same 2^20 from the origin, a thin-walled
// box, a long thin fan) or read from OFF files (CGAL's demo meshes by default, where Debian's
// libcgal-demo is installed; load_closed_mesh checks them). In float, the scene and the ray
// are the double ones rounded once, and the exact oracle judges what the kernels see.
//
// Rays come in classes, each a pure function of (seed, scene, class, index), so that the
// results do not depend on the thread count:
//   generic     from 2 to 4 bounding radii away, aimed at a random point of the scene's box;
//   vertex      aimed at a vertex, edge at a point of an edge (the direction, target minus
//               origin, is rounded: the ray passes within about an ulp of it);
//   node_box    aimed at an edge or corner of a box a structure (built in double) gives as its
//               own boundaries, the structure drawn first: the BVHs' node boxes, the grids' and
//               the octree's cells, the k-d tree's split rectangles (its cells cut by their
//               planes), the grid of BVHs' cells and node boxes; or, for the BSP tree, at a point
//               of a splitting triangle's plane near it;
//   in_plane    axis-aligned rays lying in a face plane of such a box (for the k-d tree, in its
//               split planes: exactly, in float too where the float tree splits there), or rays
//               lying in a BSP splitting plane (to within the rounding of their direction);
//   silhouette  from one of 8 fixed viewpoints, aimed at a point of an edge whose two
//               triangles face it on opposite sides;
//   far_origin  from 2^10 .. 2^20 bounding radii away, aimed at a vertex;
//   camera      a pinhole camera's pixels (image_size^2 rays), drawn as the outcome images.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "rayrobust/geom/triangle.hpp"

namespace rayrobust::verify {

inline constexpr std::uint64_t default_mesh_rays = 1000;  // per scene, class and scalar
inline constexpr int default_mesh_image = 96;             // camera pixels per side

inline constexpr std::string_view mesh_classes[] = {
    "generic", "vertex", "edge", "node_box", "in_plane", "silhouette", "far_origin", "camera"};

// The structures (src/rayrobust/accel/): the BVH by binned SAH and by median split, the
// uniform grid walked by 3D-DDA with a cell of margin round each triangle's cells, and the
// same grid without it; the k-d tree by SAH, the octree, the BSP tree by auto-partition, and
// a composite, a coarse grid of BVHs.
inline constexpr std::string_view mesh_structures[] = {
    "bvh.sah", "bvh.median", "grid", "grid.tight", "kd.sah", "octree", "bsp", "grid_of_bvhs"};

struct Scene {
  std::string name;
  std::string source;  // "generated", or the OFF file it was read from
  std::vector<geom::Triangle<double>> triangles;
  bool closed = true;  // every scene here is closed; leaks are judged on closed ones only
};

// The default scenes' names: generated, then CGAL's demo meshes (where installed).
inline constexpr std::string_view generated_scenes[] = {"sphere", "far_sphere", "thin_box", "fan"};
inline constexpr std::string_view cgal_scenes[] = {"elephant", "knot1", "fandisk"};

// The generated scenes, then the CGAL demo meshes that are installed (mesh_directory).
std::vector<Scene> default_scenes();
// Where the CGAL demo meshes were unpacked at build time; empty if they were not found.
std::string mesh_directory();
// A closed mesh from an OFF file (oracle::load_closed_mesh); throws oracle::MeshError
// naming the file and the problem.
Scene scene_from_file(const std::string& path);

// The triangle octahedron subdivided `levels` times, its vertices pushed onto the sphere of
// radius r about c (each vertex computed once: shared edges are exactly shared, closed).
std::vector<geom::Triangle<double>> tessellated_sphere(int levels, double r,
                                                       const geom::Vec3<double>& c);

struct MeshLevelConfig {
  std::uint64_t seed = 1;
  std::uint64_t rays = default_mesh_rays;  // per scene, class (but camera) and scalar
  int image = default_mesh_image;          // the camera class: image x image rays
  std::vector<std::string> box_tests;      // aabb variant names (correct and wrong)
  // Triangle kernels, correct or deliberately wrong (at least one correct): a wrong one is
  // judged by its brute force alone (its leaks and its no_leak claim, which it must break);
  // the structures are built and traversed with the correct ones.
  std::vector<std::string> triangle_kernels;
  std::vector<std::string> scalars = {"float", "double"};
  bool include_wrong = false;  // the deliberately wrong traversal too
  unsigned threads = 0;
  // Plugins' scene kernels of the triangle family (kernels::VariantInfo::scene): a library's
  // own structure over the whole mesh, built once per scene and scalar and asked every ray
  // in a worker process (verify/isolation.hpp), judged against the exact answer as a brute
  // force is (its kernel and its structure together: the library keeps them as one).
  std::vector<std::string> library_kernels;
};

// A structure configuration: the structure and its build rule, the box test, the triangle
// kernel and the traversal (accel::Traversal by name; "wrong.first_leaf_hit" is wrong).
struct StructureConfig {
  std::string structure, box, kernel, traversal;
  std::string label() const;  // "bvh.sah / aabb.robust / triangle.woop_watertight / nearest"
};

// Counts per class, in mesh_classes order.
struct KernelCounts {
  std::uint64_t rays = 0, exact_hits = 0, boundaries = 0, leaks = 0, false_hits = 0;
  std::uint64_t sliver_losses = 0;
  // Rays with no answer: the library crashed, hung or returned an error on them (only a
  // library's scene kernel can fail; the built-in kernels are called in process).
  std::uint64_t failures = 0;
  // Of the boundaries, the rays through an edge two triangles share, crossing both planes
  // from the same side (oracle::MeshVerdict::edge_partner): judged as crossings, a miss a leak.
  std::uint64_t edge_crossings = 0;
  KernelCounts& operator+=(const KernelCounts& o) {
    rays += o.rays, exact_hits += o.exact_hits, boundaries += o.boundaries;
    leaks += o.leaks, false_hits += o.false_hits, sliver_losses += o.sliver_losses;
    failures += o.failures, edge_crossings += o.edge_crossings;
    return *this;
  }
};
struct KernelTally {
  std::string scene, scalar, kernel;
  bool closed = true;
  std::vector<KernelCounts> by_class;  // one per mesh class
  nlohmann::json leak_example;         // the first ray (in class, then index order) that leaked
  nlohmann::json false_hit_example;
  bool library = false;            // a plugin's scene kernel (MeshLevelConfig::library_kernels)
  nlohmann::json failure_example;  // the first ray without an answer, with "failure"
};

struct StructureCounts {
  std::uint64_t rays = 0, false_culls = 0, wrong_nearest = 0;
  std::uint64_t nodes = 0, triangle_tests = 0;  // summed over the rays
  StructureCounts& operator+=(const StructureCounts& o) {
    rays += o.rays, false_culls += o.false_culls, wrong_nearest += o.wrong_nearest;
    nodes += o.nodes, triangle_tests += o.triangle_tests;
    return *this;
  }
};
struct StructureTally {
  std::string scene, scalar;
  StructureConfig config;
  std::vector<StructureCounts> by_class;  // one per mesh class
  nlohmann::json example;                 // the first ray culled or misnamed, else null
};

// Per scene, scalar and structure: how it was built.
struct BuildInfo {
  std::string scene, scalar, structure;
  std::size_t triangles = 0, nodes = 0, bytes = 0;
  double seconds = 0;  // a timing
};

// One camera image: per pixel a digit, the outcome's index in mesh_image_legend.
inline constexpr std::string_view mesh_image_legend[] = {
    "miss", "hit", "boundary", "leak", "false_hit", "false_cull", "wrong_nearest", "sliver_loss"};
struct MeshImage {
  std::string scene, scalar;
  StructureConfig config;
  int size = 0;
  std::string codes;  // size^2 digits, row-major, row 0 the image's bottom
};

struct MeshClaim {
  std::string subject, scalar, claim, statement;
  std::uint64_t tried = 0, broken = 0;
  nlohmann::json counterexample;
};

struct MeshTiming {
  std::string scene, scalar, what;  // "exact", a kernel's brute force, or a config's label
  double seconds = 0;
  std::uint64_t rays = 0;
};

struct MeshLevelResult {
  std::vector<nlohmann::json> scene_info;  // per scene, in order: name, source, sizes
  std::vector<KernelTally> kernels;
  std::vector<StructureTally> structures;
  std::vector<BuildInfo> builds;
  std::vector<MeshImage> images;
  std::vector<MeshClaim> claims;
  std::vector<MeshTiming> timings;
  double seconds = 0;
};

// Every structure configuration the level runs for these selections: with the nearest
// traversal, the BVHs and the grids with every box test x triangle kernel, the k-d tree, the
// octree, the BSP tree and the grid of BVHs with the first conservative box test (else the
// first) and the deliberately wrong ones x every kernel; and, for the SAH BVH, the grid and the
// four others with the first conservative box and the first watertight kernel, the
// tight-pruning traversal (the split-plane trees' classic one) and (with include_wrong) the
// first-leaf (first-cell) one.
std::vector<StructureConfig> structure_configs(const MeshLevelConfig& config);

// Whether a campaign's mesh level takes this triangle kernel: every correct one, and the
// deliberately wrong ones that claim watertight (what the mesh level checks of a kernel is
// no_leak; a wrong kernel's brute force costs as much as a correct one's, about 50 s of CPU
// on the default scenes, so those whose claim it cannot break are left out).
bool mesh_level_judges(std::string_view triangle_kernel);

MeshLevelResult run_mesh_level(const MeshLevelConfig& config, const std::vector<Scene>& scenes);

// One mesh-level ray again (an example of results.json's "meshes": {"family": "mesh",
// "scene", "source", "class", "index", "scalar", "origin", "direction"}, coordinates in hex):
// the exact nearest and next events, each triangle kernel's brute force and every structure
// configuration that a campaign with every box test and kernel and the wrong traversal
// judges (structure_configs), as text. The scene is found among default_scenes() by
// name, else read from "source". Throws CaseFormatError (malformed case, unknown scene) or
// oracle::MeshError (the source cannot be read).
void replay_mesh_ray(const nlohmann::json& example, std::ostream& out);

// results.json's "meshes" (schema in reports/results.schema.json) and its timings part.
nlohmann::json mesh_level_json(const MeshLevelResult& r);
nlohmann::json mesh_level_timings_json(const MeshLevelResult& r);

}  // namespace rayrobust::verify
