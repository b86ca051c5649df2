// The exact mesh oracle and the OFF loader (oracle/mesh_oracle.hpp).
#include "oracle/mesh_oracle.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/OFF.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <iterator>

#include "oracle/triangle_oracle.hpp"

namespace rayrobust::oracle {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

K::Point_3 point(const geom::Vec3<double>& v) { return {v.x, v.y, v.z}; }

}  // namespace

struct ExactMesh::Impl {
  Triangles triangles;
  Tree tree;
};

ExactMesh::ExactMesh(std::span<const geom::Triangle<double>> triangles)
    : impl_(std::make_unique<Impl>()) {
  impl_->triangles.reserve(triangles.size());
  for (const auto& t : triangles)
    impl_->triangles.emplace_back(point(t.v0), point(t.v1), point(t.v2));
  impl_->tree.insert(impl_->triangles.cbegin(), impl_->triangles.cend());
  impl_->tree.build();
}

ExactMesh::~ExactMesh() = default;

MeshVerdict ExactMesh::nearest(const geom::Ray<double>& ray) const {
  MeshVerdict out;
  const auto& u = ray.direction;
  if (u.x == 0 && u.y == 0 && u.z == 0) return out;
  std::vector<Primitive::Id> ids;
  impl_->tree.all_intersected_primitives(K::Ray_3(point(ray.origin), K::Vector_3(u.x, u.y, u.z)),
                                         std::back_inserter(ids));
  out.candidates = ids.size();
  // In index order, so that a tie keeps the smallest index.
  std::vector<int> order;
  order.reserve(ids.size());
  for (const auto id : ids) order.push_back(int(id - impl_->triangles.cbegin()));
  std::sort(order.begin(), order.end());
  Request request;  // t in double and float, correctly rounded
  // Every event, for the edge crossing and the event beyond (after the loop).
  struct Event {
    double t;
    int triangle;
    bool edge;   // an edge contact (one barycentric exactly zero)
    int facing;  // sign of u . n
    int zero;    // the vertex opposite the edge (its barycentric is 0), or -1
  };
  std::vector<Event> events;
  for (const int i : order) {
    const K::Triangle_3& k = impl_->triangles[std::size_t(i)];
    const geom::Triangle<double> tri{{k[0].x(), k[0].y(), k[0].z()},
                                     {k[1].x(), k[1].y(), k[1].z()},
                                     {k[2].x(), k[2].y(), k[2].z()}};
    const TriangleVerdict v = judge_triangle(ray, tri, request);
    const bool contact = v.decision == Decision::boundary &&
                         (v.boundary == BoundaryKind::edge || v.boundary == BoundaryKind::vertex ||
                          v.boundary == BoundaryKind::coplanar) &&
                         v.t_double > 0;
    if (v.decision != Decision::hit && !contact) continue;
    // A coplanar ray's contact has no single t: it is taken at its rounded t when it has
    // one, else as an event at t = 0+ (before every crossing).
    const double t = std::isnan(v.t_double) ? 0.0 : v.t_double;
    {
      int zero = -1, zeros = 0;
      for (int j = 0; j < 3; ++j)
        if (v.b_double[std::size_t(j)] == 0) zero = j, ++zeros;
      const bool edge = contact && v.boundary == BoundaryKind::edge && zeros == 1;
      events.push_back({t, i, edge, v.facing, edge ? zero : -1});
    }
    const bool nearer = out.triangle < 0 || t < out.t_double ||
                        (t == out.t_double && contact && out.decision == Decision::hit);
    const auto next = [&](double t_other, int triangle) {
      if (t_other < out.t_next) out.t_next = t_other, out.next_triangle = triangle;
    };
    if (!nearer) {
      next(t, i);
      continue;
    }
    if (out.triangle >= 0) next(out.t_double, out.triangle);
    out.decision = contact ? Decision::boundary : Decision::hit;
    out.t_double = t;
    out.t_float = std::isnan(v.t_double) ? 0.0f : v.t_float;
    out.triangle = i;
  }
  if (out.triangle < 0) return out;
  const Event* at[2] = {};
  int tied = 0;
  for (const Event& e : events) {
    if (e.t == out.t_double) {
      if (tied < 2) at[tied] = &e;
      ++tied;
    } else if (e.t > out.t_double && e.t < out.t_beyond) {
      out.t_beyond = e.t, out.beyond_triangle = e.triangle;
    }
  }
  // Two edge contacts at one rounded t on an edge both triangles have: the ray is not in
  // the edge's line (that would be a coplanar contact), so it meets the line once, and the
  // two contacts are one point. The edge of each is the two vertices but the zero one's.
  if (out.decision == Decision::boundary && tied == 2 && at[0]->edge && at[1]->edge &&
      at[0]->facing != 0 && at[0]->facing == at[1]->facing) {
    const auto edge_of = [&](const Event& e) {
      const K::Triangle_3& k = impl_->triangles[std::size_t(e.triangle)];
      std::array<K::Point_3, 2> ends{k[(e.zero + 1) % 3], k[(e.zero + 2) % 3]};
      if (ends[1] < ends[0]) std::swap(ends[0], ends[1]);
      return ends;
    };
    if (edge_of(*at[0]) == edge_of(*at[1]))
      out.edge_partner = at[0]->triangle == out.triangle ? at[1]->triangle : at[0]->triangle;
  }
  return out;
}

LoadedMesh load_closed_mesh(const std::string& path) {
  namespace PMP = CGAL::Polygon_mesh_processing;
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  const auto fail = [&](const std::string& problem) { throw MeshError(path + ": " + problem); };
  if (!std::filesystem::is_regular_file(path)) fail("no such file");
  Mesh mesh;
  if (!CGAL::IO::read_OFF(path, mesh) || mesh.is_empty())
    fail("not a valid OFF polygon mesh (unreadable, bad indices, or non-manifold)");
  for (const auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      fail("a vertex has a non-finite coordinate");
  }
  if (!CGAL::is_triangle_mesh(mesh) && !PMP::triangulate_faces(mesh))
    fail("a polygon could not be triangulated");
  if (!CGAL::is_closed(mesh)) {
    std::size_t border = 0;
    for (const auto h : mesh.halfedges()) border += mesh.is_border(h) ? 1 : 0;
    fail("open: " + std::to_string(border) + " border edges (a closed mesh has none)");
  }
  if (PMP::does_self_intersect(mesh)) fail("self-intersecting: it bounds no volume");
  LoadedMesh out;
  out.name = std::filesystem::path(path).stem().string();
  out.vertices = mesh.number_of_vertices();
  if (!PMP::is_outward_oriented(mesh)) {
    PMP::reverse_face_orientations(mesh);
    out.reoriented = true;
  }
  out.triangles.reserve(mesh.number_of_faces());
  for (const auto f : mesh.faces()) {
    geom::Vec3<double> v[3];
    int i = 0;
    for (const auto x : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      const auto& p = mesh.point(x);
      v[i++] = {p.x(), p.y(), p.z()};
    }
    out.triangles.push_back({v[0], v[1], v[2]});
  }
  return out;
}

}  // namespace rayrobust::oracle
