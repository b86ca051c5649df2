// The exact nearest hit of a ray on a whole triangle mesh, and meshes read from OFF files:
// the truth of the mesh level (issue 14), which shares no code with the structures it
// judges (src/rayrobust/accel/).
//
// ExactMesh culls with CGAL's AABB_tree over the triangles in Epick: its ray-box and
// ray-triangle tests are CGAL's filtered exact predicates, and a triangle's box is exact
// (the min and max of doubles), so a triangle the ray meets is never culled. Each
// remaining triangle is judged by the primary triangle oracle (oracle/triangle_oracle.hpp),
// and the nearest event along the ray is kept:
//   hit:      the nearest triangle the ray crosses strictly inside (its t correctly
//             rounded), when no edge, vertex or coplanar contact comes before or at it;
//   boundary: the nearest event is such a contact (a ray through a mesh edge or vertex,
//             or lying in a triangle's plane), where a watertight kernel must hit one of
//             the triangles but which one, and whether a silhouette counts, is the
//             kernel's convention; the t of that contact is given;
//   miss:     the ray meets no triangle at t > 0.
// An origin on the mesh (a contact at t = 0) is not an event: the ray is t > 0.
#pragma once

#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "oracle/verdict.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/triangle.hpp"

namespace rayrobust::oracle {

struct MeshVerdict {
  Decision decision = Decision::miss;
  double t_double = std::numeric_limits<double>::quiet_NaN();  // the event's t, rounded
  float t_float = std::numeric_limits<float>::quiet_NaN();
  int triangle = -1;  // the nearest event's triangle (the smallest index at a tie)
  // The t (rounded to double) of the next event after it, on another triangle (equal to
  // t_double where two events tie); infinity where there is none. A ray through a
  // silhouette's fold crosses in and out within an ulp or so of t.
  double t_next = std::numeric_limits<double>::infinity();
  int next_triangle = -1;  // its triangle (the first in index order at a tie)
  // Where the nearest event is a ray through the inside of an edge that exactly two
  // triangles have (no other event at its t), crossing both their planes from the same side
  // (u . n of the same sign, n outward on a closed mesh): the ray goes through the surface
  // there, as through a triangle's inside, and a watertight kernel hits one of the two. The
  // other of the two (`triangle` is the first); -1 otherwise (a vertex, a coplanar contact,
  // a silhouette's fold: the kernel's convention, not judged).
  int edge_partner = -1;
  // The nearest event strictly after t (after both triangles of an edge crossing): its t
  // rounded to double and its triangle; infinity and -1 where there is none.
  double t_beyond = std::numeric_limits<double>::infinity();
  int beyond_triangle = -1;
  std::size_t candidates = 0;  // triangles the exact culling left to judge
};

class ExactMesh {
 public:
  // Precondition: every coordinate is finite.
  explicit ExactMesh(std::span<const geom::Triangle<double>> triangles);
  ~ExactMesh();
  ExactMesh(const ExactMesh&) = delete;
  ExactMesh& operator=(const ExactMesh&) = delete;

  MeshVerdict nearest(const geom::Ray<double>& ray) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A mesh read from a file: its triangles (polygons are triangulated), outward oriented.
struct LoadedMesh {
  std::string name;  // the file's name without directories and extension
  std::vector<geom::Triangle<double>> triangles;
  std::size_t vertices = 0;
  bool reoriented = false;  // the file's faces were inward and were reversed
};

// The error for a file that is not a closed, valid triangle mesh: what() names the file and
// the problem.
struct MeshError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads an OFF file with CGAL's reader and checks, with CGAL, that it is a valid polygon
// mesh (manifold, sane indices), closed (no border edge) and bounds a volume (triangulated,
// not self-intersecting), then orients it outward. Throws MeshError otherwise.
LoadedMesh load_closed_mesh(const std::string& path);

}  // namespace rayrobust::oracle
