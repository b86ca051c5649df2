// The mesh level (mesh_level.hpp).
#include "rayrobust/verify/mesh_level.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <variant>

#include "oracle/mesh_oracle.hpp"
#include "oracle/triangle_oracle.hpp"
#include "rayrobust/accel/bsp_tree.hpp"
#include "rayrobust/accel/bvh.hpp"
#include "rayrobust/accel/grid.hpp"
#include "rayrobust/accel/grid_of_bvhs.hpp"
#include "rayrobust/accel/kd_tree.hpp"
#include "rayrobust/accel/octree.hpp"
#include "rayrobust/kernels/aabb_variants.hpp"
#include "rayrobust/kernels/extra_variants.hpp"
#include "rayrobust/kernels/triangle_variants.hpp"
#include "rayrobust/verify/case_io.hpp"
#include "rayrobust/verify/counter_rng.hpp"
#include "rayrobust/verify/isolation.hpp"
#include "rayrobust/verify/json_util.hpp"
#include "rayrobust/verify/parallel.hpp"
#include "rayrobust/verify/progress.hpp"
#include "rayrobust/verify/sample/sample.hpp"
#include "rayrobust/verify/ulp_maps.hpp"

namespace rayrobust::verify {
namespace {

using geom::Ray;
using geom::Triangle;
using V = geom::Vec3<double>;
using Clock = std::chrono::steady_clock;

constexpr std::size_t class_count = std::size(mesh_classes);
constexpr std::size_t camera_class = class_count - 1;
constexpr std::uint64_t chunk_rays = 64;

// --- Generated scenes ----------------------------------------------------------------------
// An axis-aligned box [lo, hi] with each face an n x n grid of quads (two triangles each);
// a grid point's coordinate on an axis is a function of that axis and its index alone, so
// the faces share their edges exactly: closed. Outward, or inward with `inward`.
std::vector<Triangle<double>> box_mesh(const V& lo, const V& hi, int n, bool inward) {
  const auto at = [&](int axis, int i) { return lo[axis] + (hi[axis] - lo[axis]) * i / n; };
  std::vector<Triangle<double>> out;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      const auto point = [&](int i, int j) {
        V p;
        p[axis] = side ? hi[axis] : lo[axis];
        p[a] = at(a, i);
        p[b] = at(b, j);
        return p;
      };
      // (a, b, axis) is right-handed: a x b = axis, so (i, j) counter-clockwise faces +axis.
      const bool flip = (side == 0) != inward;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const V p00 = point(i, j), p10 = point(i + 1, j), p11 = point(i + 1, j + 1),
                  p01 = point(i, j + 1);
          if (flip) {
            out.push_back({p00, p11, p10});
            out.push_back({p00, p01, p11});
          } else {
            out.push_back({p00, p10, p11});
            out.push_back({p00, p11, p01});
          }
        }
    }
  return out;
}

// A long thin bipyramid: a ring of n points of radius rho about the z axis, joined to the
// apexes (0, 0, +-h): 2n triangles h long and about 2 pi rho / n wide.
std::vector<Triangle<double>> fan_mesh(int n, double rho, double h) {
  std::vector<V> ring;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    ring.push_back({rho * std::cos(a), rho * std::sin(a), 0});
  }
  const V top{0, 0, h}, bottom{0, 0, -h};
  std::vector<Triangle<double>> out;
  for (int i = 0; i < n; ++i) {
    const V& p = ring[std::size_t(i)];
    const V& q = ring[std::size_t((i + 1) % n)];
    out.push_back({p, q, top});
    out.push_back({q, p, bottom});
  }
  return out;
}

// --- What the generators ask of a scene ----------------------------------------------------
struct Edge {
  std::uint32_t a, b;   // vertex indices
  std::int32_t t0, t1;  // the triangles on either side (-1 where none)
};

// One scene's structures in T, in mesh_structures order.
template <class T>
using Structure = std::variant<accel::Bvh<T>, accel::Grid<T>, accel::KdTree<T>, accel::Octree<T>,
                               accel::BspTree<T>, accel::GridOfBvhs<T>>;

template <class T>
Structure<T> build_structure(std::string_view name, const std::vector<Triangle<T>>& tris) {
  if (name == "bvh.sah" || name == "bvh.median")
    return Structure<T>(std::in_place_type<accel::Bvh<T>>, tris,
                        name == "bvh.sah" ? accel::Split::sah_binned : accel::Split::median);
  if (name == "grid" || name == "grid.tight")
    return Structure<T>(std::in_place_type<accel::Grid<T>>, tris, name == "grid");
  if (name == "kd.sah") return Structure<T>(std::in_place_type<accel::KdTree<T>>, tris);
  if (name == "octree") return Structure<T>(std::in_place_type<accel::Octree<T>>, tris);
  if (name == "bsp") return Structure<T>(std::in_place_type<accel::BspTree<T>>, tris);
  if (name == "grid_of_bvhs") return Structure<T>(std::in_place_type<accel::GridOfBvhs<T>>, tris);
  throw std::logic_error("mesh level: no structure " + std::string(name));
}

std::size_t structure_index(std::string_view name) {
  return std::size_t(std::find(std::begin(mesh_structures), std::end(mesh_structures), name) -
                     std::begin(mesh_structures));
}

// The boxes whose edges, corners and face planes the node_box and in_plane rays are aimed at:
// the BVH's node boxes, the grid's and the octree's cells, the k-d tree's split rectangles,
// the grid of BVHs' cells and its BVHs' node boxes. The BSP tree's planes are not axis-aligned:
// its splitting triangles are aimed at apart (Prepared::splitters).
std::vector<geom::Aabb<double>> own_boxes(const Structure<double>& structure) {
  std::vector<geom::Aabb<double>> out;
  std::visit(
      [&](const auto& s) {
        using S = std::remove_cvref_t<decltype(s)>;
        const auto bvh = [&](const accel::Bvh<double>& b) {
          for (std::size_t i = 0; i < b.node_count(); ++i) out.push_back(b.node_box(i));
        };
        const auto grid = [&](const accel::Grid<double>& g) {
          for (std::size_t c = 0; c < g.node_count(); ++c) out.push_back(g.cell_box(c));
        };
        if constexpr (std::is_same_v<S, accel::Bvh<double>>) {
          bvh(s);
        } else if constexpr (std::is_same_v<S, accel::Grid<double>>) {
          grid(s);
        } else if constexpr (std::is_same_v<S, accel::KdTree<double>>) {
          out = s.split_rectangles();
        } else if constexpr (std::is_same_v<S, accel::Octree<double>>) {
          for (std::size_t n = 0; n < s.node_count(); ++n) out.push_back(s.cell_box(n));
        } else if constexpr (std::is_same_v<S, accel::GridOfBvhs<double>>) {
          grid(s.grid());
          for (std::size_t c = 0; c < s.grid().node_count(); ++c) bvh(s.cell_bvh(c));
        }
      },
      structure);
  return out;
}

struct Prepared {
  const Scene* scene = nullptr;
  std::vector<V> vertices;
  std::vector<std::array<std::uint32_t, 3>> faces;  // per triangle, its vertex indices
  std::vector<Edge> edges;
  std::vector<std::array<std::int32_t, 3>> across;  // per triangle, the one across each edge
  V lo, hi, centre;
  double radius = 0;
  // Per structure (but the tight grid, whose cells are the grid's), its own boxes in double.
  std::vector<std::vector<geom::Aabb<double>>> own_boxes;
  std::vector<std::uint32_t> splitters;  // the double BSP tree's splitting triangles
  std::array<V, 8> viewpoints;
  std::array<std::vector<std::uint32_t>, 8> silhouettes;  // edge indices per viewpoint
  // Per scalar (0 float, 1 double): the triangles as the kernels see them, the exact oracle
  // of those, and the structures.
  std::vector<Triangle<float>> tf;
  std::vector<Triangle<double>> td;
  std::unique_ptr<oracle::ExactMesh> exact[2];
  std::vector<Structure<float>> sf;
  std::vector<Structure<double>> sd;

  // Whether triangles a and b share a vertex.
  bool neighbours(int a, int b) const {
    for (const auto i : faces[std::size_t(a)])
      for (const auto j : faces[std::size_t(b)])
        if (i == j) return true;
    return false;
  }
};

V normal_of(const Triangle<double>& t) { return cross(t.v1 - t.v0, t.v2 - t.v0); }

void prepare_geometry(Prepared& p) {
  const auto& tris = p.scene->triangles;
  std::map<std::tuple<double, double, double>, std::uint32_t> index;
  auto& faces = p.faces;
  for (const auto& t : tris) {
    std::array<std::uint32_t, 3> f{};
    int k = 0;
    for (const V* v : {&t.v0, &t.v1, &t.v2}) {
      const auto key = std::make_tuple(v->x, v->y, v->z);
      auto it = index.find(key);
      if (it == index.end()) {
        it = index.emplace(key, std::uint32_t(p.vertices.size())).first;
        p.vertices.push_back(*v);
      }
      f[std::size_t(k++)] = it->second;
    }
    faces.push_back(f);
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> edge_at;
  for (std::size_t i = 0; i < faces.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const auto key = std::minmax(faces[i][std::size_t(k)], faces[i][std::size_t((k + 1) % 3)]);
      const auto [it, fresh] = edge_at.emplace(key, p.edges.size());
      if (fresh)
        p.edges.push_back({key.first, key.second, std::int32_t(i), -1});
      else
        p.edges[it->second].t1 = std::int32_t(i);
    }
  p.across.assign(faces.size(), {-1, -1, -1});
  for (const Edge& e : p.edges) {
    if (e.t1 < 0) continue;
    for (const auto& [a, b] : {std::pair{e.t0, e.t1}, std::pair{e.t1, e.t0}})
      for (auto& slot : p.across[std::size_t(a)])
        if (slot < 0) {
          slot = b;
          break;
        }
  }
  p.lo = p.hi = p.vertices.at(0);
  for (const V& v : p.vertices)
    for (int a = 0; a < 3; ++a) {
      p.lo[a] = std::min(p.lo[a], v[a]);
      p.hi[a] = std::max(p.hi[a], v[a]);
    }
  p.centre = 0.5 * (p.lo + p.hi);
  p.radius = 0.5 * std::sqrt(dot(p.hi - p.lo, p.hi - p.lo));
  for (int k = 0; k < 8; ++k) {
    const V dir{k & 1 ? 1.0 : -1.0, k & 2 ? 0.8 : -0.8, k & 4 ? 0.6 : -0.6};
    p.viewpoints[std::size_t(k)] = p.centre + (3 * p.radius / std::sqrt(dot(dir, dir))) * dir;
    for (std::size_t e = 0; e < p.edges.size(); ++e) {
      const Edge& edge = p.edges[e];
      if (edge.t1 < 0) continue;
      const auto& t0 = tris[std::size_t(edge.t0)];
      const auto& t1 = tris[std::size_t(edge.t1)];
      const V& eye = p.viewpoints[std::size_t(k)];
      const bool f0 = dot(normal_of(t0), eye - t0.v0) > 0;
      const bool f1 = dot(normal_of(t1), eye - t1.v0) > 0;
      if (f0 != f1) p.silhouettes[std::size_t(k)].push_back(std::uint32_t(e));
    }
  }
}

// --- Rays ----------------------------------------------------------------------------------
// Which structure's boundaries a node_box or in_plane ray is aimed at: one of own_boxes, or
// (own_boxes.size()) the BSP tree's planes.
std::size_t pick_structure(CounterRng& rng, const Prepared& p) {
  return std::size_t(
      rng.integer(0, std::int64_t(p.own_boxes.size()) - (p.splitters.empty() ? 1 : 0)));
}
// A point of triangle i's plane near it: v0 + a (v1 - v0) + b (v2 - v0), a and b in [-1/2, 3/2].
V on_plane(CounterRng& rng, const Prepared& p, std::uint32_t i) {
  const auto& t = p.scene->triangles[i];
  const double a = rng.uniform(-0.5, 1.5);
  const double b = rng.uniform(-0.5, 1.5);
  return t.v0 + a * (t.v1 - t.v0) + b * (t.v2 - t.v0);
}
V on_sphere(CounterRng& rng, const Prepared& p, double lo, double hi) {
  return p.centre + (p.radius * rng.uniform(lo, hi)) * sample::unit_vector(rng);
}
V in_box(CounterRng& rng, const Prepared& p) {
  return {rng.uniform(p.lo.x, p.hi.x), rng.uniform(p.lo.y, p.hi.y), rng.uniform(p.lo.z, p.hi.z)};
}
template <class C>
std::size_t pick(CounterRng& rng, const C& c) {
  return std::size_t(rng.integer(0, std::int64_t(c.size()) - 1));
}
V on_edge(CounterRng& rng, const Prepared& p, const Edge& e) {
  const V& a = p.vertices[e.a];
  const V& b = p.vertices[e.b];
  return a + rng.uniform(0.0, 1.0) * (b - a);
}

// The camera: from 2.5 bounding radii away, the bounding sphere filling the image.
Ray<double> camera_ray(const Prepared& p, int size, std::uint64_t index) {
  const V toward = V{-0.7, -0.45, -0.55};
  const V forward = (1 / std::sqrt(dot(toward, toward))) * toward;
  const V eye = p.centre - (2.5 * p.radius) * forward;
  V right = cross(forward, V{0, 0, 1});
  right = (1 / std::sqrt(dot(right, right))) * right;
  const V up = cross(right, forward);
  const double half = std::tan(std::asin(1 / 2.5)) * 1.02;
  const int i = int(index % std::uint64_t(size)), j = int(index / std::uint64_t(size));
  const double x = (2 * (i + 0.5) / size - 1) * half, y = (2 * (j + 0.5) / size - 1) * half;
  return {eye, forward + x * right + y * up};
}

Ray<double> generate(const Prepared& p, std::uint64_t seed, std::size_t cls, std::uint64_t index,
                     int image) {
  CounterRng rng(seed, "mesh:" + p.scene->name, mesh_classes[cls], index);
  const auto toward = [](const V& origin, const V& target) {
    return Ray<double>{origin, target - origin};
  };
  switch (cls) {
    case 0: return toward(on_sphere(rng, p, 2, 4), in_box(rng, p));
    case 1: return toward(on_sphere(rng, p, 2, 4), p.vertices[pick(rng, p.vertices)]);
    case 2: return toward(on_sphere(rng, p, 2, 4), on_edge(rng, p, p.edges[pick(rng, p.edges)]));
    case 3: {  // a corner or a point of an edge of a structure's own box, or of a BSP plane
      const std::size_t s = pick_structure(rng, p);
      if (s == p.own_boxes.size())
        return toward(on_sphere(rng, p, 2, 4),
                      on_plane(rng, p, p.splitters[pick(rng, p.splitters)]));
      const auto& boxes = p.own_boxes[s];
      const auto& b = boxes[pick(rng, boxes)];
      V target;
      const int free_axis = int(rng.integer(-1, 2));  // -1: a corner
      for (int a = 0; a < 3; ++a)
        target[a] =
            a == free_axis ? rng.uniform(b.lo[a], b.hi[a]) : (rng.chance(0.5) ? b.lo[a] : b.hi[a]);
      return toward(on_sphere(rng, p, 2, 4), target);
    }
    case 4: {  // in a face plane of a structure's own box, along another axis, or in a BSP plane
      const std::size_t which = pick_structure(rng, p);
      if (which == p.own_boxes.size()) {
        const std::uint32_t i = p.splitters[pick(rng, p.splitters)];
        const V target = on_plane(rng, p, i);
        const V n = normal_of(p.scene->triangles[i]);
        V w = cross(n, sample::unit_vector(rng));
        w = (1 / std::sqrt(dot(w, w))) * w;
        return {target - (2 * p.radius) * w, w};
      }
      const auto& boxes = p.own_boxes[which];
      const auto& b = boxes[pick(rng, boxes)];
      const int a = int(rng.integer(0, 2));
      const int d = (a + 1 + int(rng.integer(0, 1))) % 3, e = 3 - a - d;
      const double s = rng.sign();
      V origin, direction{0, 0, 0};
      origin[a] = rng.chance(0.5) ? b.lo[a] : b.hi[a];
      origin[e] = rng.uniform(b.lo[e], b.hi[e]);
      origin[d] = s > 0 ? p.lo[d] - p.radius : p.hi[d] + p.radius;
      direction[d] = s;
      return {origin, direction};
    }
    case 5: {
      const std::size_t k = pick(rng, p.viewpoints);
      const auto& list = p.silhouettes[k];
      if (list.empty()) return toward(p.viewpoints[k], in_box(rng, p));
      return toward(p.viewpoints[k], on_edge(rng, p, p.edges[list[pick(rng, list)]]));
    }
    case 6:
      return toward(
          p.centre + (p.radius * std::exp2(rng.uniform(10, 20))) * sample::unit_vector(rng),
          p.vertices[pick(rng, p.vertices)]);
    default: return camera_ray(p, image, index);
  }
}

// --- Configurations ------------------------------------------------------------------------
using BoxVariant = std::remove_cvref_t<decltype(kernels::aabb_variants[0])>;
using TriangleVariant = std::remove_cvref_t<decltype(kernels::triangle_variants[0])>;
const BoxVariant* box_variant(std::string_view name) {
  for (const auto& v : kernels::aabb_variants)
    if (v.name == name) return &v;
  for (const auto& v : kernels::aabb_wrong_variants)
    if (v.name == name) return &v;
  return nullptr;
}
// A triangle kernel, correct or deliberately wrong. A wrong one is judged by its brute force
// alone (the kernel pass and its no_leak claim, which it must break); the structures are
// built and judged with the correct ones only (structure_configs).
const TriangleVariant* triangle_variant(std::string_view name) {
  for (const auto& v : kernels::triangle_variants)
    if (v.name == name) return &v;
  for (const auto& v : kernels::triangle_wrong_variants)
    if (v.name == name) return &v;
  return nullptr;
}
bool wrong_kernel(std::string_view name) { return triangle_variant(name)->deliberately_wrong(); }
// A plugin's scene kernel of the triangle family (MeshLevelConfig::library_kernels).
const TriangleVariant* library_variant(std::string_view name) {
  for (const auto& v : kernels::extra_variants<TriangleVariant>())
    if (v.name == name && (v.scene_float || v.scene_double)) return &v;
  return nullptr;
}
bool claims(std::span<const kernels::Claim> list, std::string_view name) {
  return std::any_of(list.begin(), list.end(), [&](const auto& c) { return c.name == name; });
}

accel::Traversal traversal_of(std::string_view name) {
  if (name == "nearest") return accel::Traversal::nearest;
  if (name == "tight_pruning") return accel::Traversal::tight_pruning;
  return accel::Traversal::first_leaf_hit;
}

// What one ray gave, per scalar.
struct RayResult {
  oracle::MeshVerdict exact;
  std::vector<accel::MeshHit<double>> brute;      // per kernel (float t widened)
  std::vector<accel::MeshHit<double>> structure;  // per config
};

template <class T>
accel::MeshHit<double> widened(const accel::MeshHit<T>& h) {
  return {h.hit, double(h.t), h.triangle};
}

// A kernel's answer b (a brute force's, or a library's) to a ray against the exact verdict
// ex, counted into n; returns the ray's image code (mesh_image_legend). The first leak and
// the first false hit are kept, made by `example`.
// Whether a ray that crosses triangle x exactly grazes a silhouette there: it passes within
// 2^(6 - digits) (64 units of the scalar's rounding) of x's boundary (x's exact margin, a
// scale-free distance) and lies as near the plane of a triangle across one of x's edges (the
// sine of the angle between the ray and that plane, in double: its error, about 2^-52, is far
// below the bound). The ray then runs along the surface within the kernel's rounding at an edge
// whose other face is edge-on, where no second triangle covers the edge's far side: a
// watertight kernel may see it pass on either side (measured: woop_watertight in double, a
// fandisk ray 2^-53 inside a triangle whose neighbour is 2^-58 from containing it, the next
// exact event far along the neighbour's plane).
bool grazes_silhouette(const Prepared& p, std::size_t scalar, const Ray<double>& ray, int x) {
  const int digits =
      scalar == 0 ? std::numeric_limits<float>::digits : std::numeric_limits<double>::digits;
  const int limit = 6 - digits;
  const auto triangle = [&](int i) {
    return scalar == 0 ? geom::convert<double>(p.tf[std::size_t(i)]) : p.td[std::size_t(i)];
  };
  oracle::Request request;
  request.t_double = request.t_float = false;
  const auto verdict = oracle::judge_triangle(ray, triangle(x), request);
  if (verdict.margin_bucket > limit) return false;
  const double u = std::sqrt(dot(ray.direction, ray.direction));
  for (const std::int32_t other : p.across[std::size_t(x)]) {
    if (other < 0) continue;
    const auto t = triangle(other);
    const V n = normal_of(t);
    const double sine = std::abs(dot(ray.direction, n)) / (u * std::sqrt(dot(n, n)));
    if (sine <= std::ldexp(1.0, limit)) return true;
  }
  return false;
}

template <class Example>
int judge_kernel(const Prepared& p, std::size_t scalar, const Ray<double>& ray,
                 const oracle::MeshVerdict& ex, const accel::MeshHit<double>& b, KernelCounts& n,
                 nlohmann::json& leak_example, nlohmann::json& false_hit_example,
                 Example&& example) {
  ++n.rays;
  // A crossing of the volume missed: a leak, or a sliver loss where the next event beyond is
  // on a neighbour of a crossed triangle (in and out across a fold) or the ray grazes a
  // silhouette of one.
  const auto lost = [&](int beyond, std::initializer_list<int> crossed) {
    for (const int x : crossed)
      if ((beyond >= 0 && p.neighbours(x, beyond)) || grazes_silhouette(p, scalar, ray, x)) {
        ++n.sliver_losses;
        return 7;
      }
    ++n.leaks;
    if (leak_example.is_null()) leak_example = example();
    return 3;
  };
  if (ex.decision == oracle::Decision::boundary) {
    ++n.boundaries;
    if (ex.edge_partner < 0) return 2;
    ++n.edge_crossings;  // through a shared edge: judged as a crossing
    if (b.hit || !p.scene->closed) return 1;
    return lost(ex.beyond_triangle, {ex.triangle, ex.edge_partner});
  }
  if (ex.decision == oracle::Decision::hit) {
    ++n.exact_hits;
    if (b.hit || !p.scene->closed) return 1;
    return lost(ex.next_triangle, {ex.triangle});
  }
  if (!b.hit) return 0;
  ++n.false_hits;
  if (false_hit_example.is_null()) false_hit_example = example();
  return 4;
}

// A library's answers to rays [lo, hi) of `rays` over one scene of `triangles` (the variant's
// scene kernel in T), asked in worker processes: the range at once, and where that fails,
// its halves, down to the single rays that fail, whose failure is kept (their answer a
// miss). `seconds`: the workers' own time in the kernel, its scene builds included.
struct LibraryAnswers {
  std::vector<accel::MeshHit<double>> hits;
  std::map<std::size_t, std::string> failures;
  double seconds = 0;
};
template <class T>
void library_answers(const TriangleVariant& v, const std::vector<Triangle<T>>& triangles,
                     const std::vector<Ray<T>>& rays, std::size_t lo, std::size_t hi,
                     LibraryAnswers& out) {
  if (lo >= hi) return;
  constexpr std::size_t record = 1 + sizeof(T) + sizeof(std::int32_t);
  const auto scene = v.template scene<T>();
  // A hang is found within 10 s and 0.1 ms per ray (a scene of the largest default mesh is
  // built and asked 10^4 rays in well under a second).
  const ChildOutcome child = run_in_child(
      [&] {
        const std::size_t n = hi - lo;
        std::vector<kernels::TriangleHit<T>> hits(n);
        std::vector<int> index(n, -1);
        const auto t0 = Clock::now();
        try {
          scene(std::span<const Ray<T>>(rays).subspan(lo, n),
                std::span<const Triangle<T>>(triangles), kernels::Bounds<T>{}, hits.data(),
                index.data());
        } catch (const progress::KernelFailure& e) {  // a crash or an error status, its words
          return std::string("F") + e.what();
        }
        const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
        std::string bytes(1 + sizeof seconds + n * record, 'A');
        std::memcpy(bytes.data() + 1, &seconds, sizeof seconds);
        for (std::size_t i = 0; i < n; ++i) {
          char* at = bytes.data() + 1 + sizeof seconds + i * record;
          const T t = hits[i].t;
          const std::int32_t tri = index[i];
          at[0] = hits[i].hit ? 1 : 0;
          std::memcpy(at + 1, &t, sizeof t);
          std::memcpy(at + 1 + sizeof t, &tri, sizeof tri);
        }
        return bytes;
      },
      10.0 + 1e-4 * double(hi - lo));
  const std::string* o = child.output ? &*child.output : nullptr;
  if (o && o->size() == 1 + sizeof(double) + (hi - lo) * record && (*o)[0] == 'A') {
    double seconds;
    std::memcpy(&seconds, o->data() + 1, sizeof seconds);
    out.seconds += seconds;
    for (std::size_t i = lo; i < hi; ++i) {
      const char* at = o->data() + 1 + sizeof seconds + (i - lo) * record;
      T t;
      std::int32_t tri;
      std::memcpy(&t, at + 1, sizeof t);
      std::memcpy(&tri, at + 1 + sizeof t, sizeof tri);
      out.hits[i] = at[0] ? accel::MeshHit<double>{true, double(t), tri} : accel::MeshHit<double>{};
    }
    return;
  }
  if (hi - lo == 1) {
    out.failures[lo] =
        !o ? child.failure : (!o->empty() && (*o)[0] == 'F' ? o->substr(1) : "a malformed answer");
    return;
  }
  const std::size_t mid = lo + (hi - lo) / 2;
  library_answers(v, triangles, rays, lo, mid, out);
  library_answers(v, triangles, rays, mid, hi, out);
}

// A ray as results.json keeps it (replay_mesh_ray reads it back), in the scalar's own digits.
nlohmann::json ray_json(const Ray<double>& r, const Scene& scene, std::string_view cls,
                        std::uint64_t index, std::string_view scalar) {
  const auto vec = [&](const V& v) {
    if (scalar == "float") return nlohmann::json{hex(float(v.x)), hex(float(v.y)), hex(float(v.z))};
    return nlohmann::json{hex(v.x), hex(v.y), hex(v.z)};
  };
  return {{"family", "mesh"},        {"scene", scene.name},
          {"source", scene.source},  {"class", cls},
          {"index", index},          {"scalar", scalar},
          {"origin", vec(r.origin)}, {"direction", vec(r.direction)}};
}

// One unit of work: a chunk of a (scene, scalar, class).
struct Unit {
  std::size_t scene, scalar, cls;
  std::uint64_t first, count;
};

struct UnitOutcome {
  std::vector<KernelCounts> kernels;        // per kernel
  std::vector<StructureCounts> structures;  // per config
  std::vector<nlohmann::json> leak_example, false_hit_example, structure_example;
  std::vector<double> kernel_seconds, structure_seconds;
  double exact_seconds = 0;
  std::vector<std::string> image_codes;  // per image config: this chunk's pixels
  // With library kernels: the rays (as the kernels see them) and their exact verdicts, for
  // the libraries' pass after the units.
  std::vector<Ray<double>> rays;
  std::vector<oracle::MeshVerdict> exact;
};

}  // namespace

std::string StructureConfig::label() const {
  return structure + " / " + box + " / " + kernel + " / " + traversal;
}

std::vector<geom::Triangle<double>> tessellated_sphere(int levels, double r, const V& c) {
  std::vector<V> vertices = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<std::array<int, 3>> faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                           {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> middle;
    const auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      if (const auto it = middle.find(key); it != middle.end()) return it->second;
      V m = vertices[std::size_t(a)] + vertices[std::size_t(b)];
      m = (1 / std::sqrt(dot(m, m))) * m;
      vertices.push_back(m);
      return middle[key] = int(vertices.size() - 1);
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& f : faces) {
      const int a = mid(f[0], f[1]), b = mid(f[1], f[2]), d = mid(f[2], f[0]);
      next.insert(next.end(), {{f[0], a, d}, {a, f[1], b}, {d, b, f[2]}, {a, b, d}});
    }
    faces = next;
  }
  for (auto& v : vertices) v = c + r * v;
  std::vector<Triangle<double>> out;
  for (const auto& f : faces)
    out.push_back(
        {vertices[std::size_t(f[0])], vertices[std::size_t(f[1])], vertices[std::size_t(f[2])]});
  return out;
}

std::string mesh_directory() {
#ifdef RAYROBUST_MESH_DIR
  if (std::filesystem::is_directory(RAYROBUST_MESH_DIR)) return RAYROBUST_MESH_DIR;
#endif
  return {};
}

Scene scene_from_file(const std::string& path) {
  oracle::LoadedMesh m = oracle::load_closed_mesh(path);
  // The mesh level rounds the scene to float and shoots rays from 2^20 of its radius away:
  // coordinates beyond 2^64 would overflow there (in float at 2^128), so they are refused.
  for (const auto& t : m.triangles)
    for (const V* v : {&t.v0, &t.v1, &t.v2})
      for (int a = 0; a < 3; ++a)
        if (!(std::abs((*v)[a]) <= 0x1p64))
          throw oracle::MeshError(path + ": a coordinate beyond 2^64 (" + hex((*v)[a]) +
                                  "), which the mesh level cannot scale to float and far origins");
  return {m.name, path, std::move(m.triangles), true};
}

std::vector<Scene> default_scenes() {
  std::vector<Scene> out;
  out.push_back(
      {std::string(generated_scenes[0]), "generated", tessellated_sphere(4, 1, {0, 0, 0}), true});
  out.push_back({std::string(generated_scenes[1]), "generated",
                 tessellated_sphere(4, 16, {0x1p20, 0x1p20, 0x1p20}), true});
  {
    auto outer = box_mesh({-1, -1, -1}, {1, 1, 1}, 8, false);
    const double w = 0x1p-12;
    const auto inner = box_mesh({-1 + w, -1 + w, -1 + w}, {1 - w, 1 - w, 1 - w}, 8, true);
    outer.insert(outer.end(), inner.begin(), inner.end());
    out.push_back({std::string(generated_scenes[2]), "generated", std::move(outer), true});
  }
  out.push_back({std::string(generated_scenes[3]), "generated", fan_mesh(256, 0x1p-5, 4), true});
  const std::string dir = mesh_directory();
  if (!dir.empty())
    for (const auto name : cgal_scenes) {
      const std::string path = dir + "/" + std::string(name) + ".off";
      if (std::filesystem::exists(path)) out.push_back(scene_from_file(path));
    }
  return out;
}

std::vector<StructureConfig> structure_configs(const MeshLevelConfig& c) {
  std::vector<StructureConfig> out;
  std::string conservative, watertight;
  for (const auto& b : c.box_tests)
    if (const auto* v = box_variant(b);
        v && !v->deliberately_wrong() && claims(v->claims, "conservative") && conservative.empty())
      conservative = b;
  std::vector<std::string> kernels;  // the correct ones: a wrong kernel judges no structure
  for (const auto& k : c.triangle_kernels)
    if (const auto* v = triangle_variant(k); v && !v->deliberately_wrong()) kernels.push_back(k);
  for (const auto& k : kernels)
    if (claims(triangle_variant(k)->claims, "watertight") && watertight.empty()) watertight = k;
  // Every box test on the BVHs and the grids, whose boxes are nodes or the walk's entry (the
  // report's per-class table shows what each box test loses there); on the other structures
  // (the k-d and BSP trees test a box at the root only; the octree, the grid of BVHs) the first
  // conservative box test (else the first) and the deliberately wrong ones. Measured on the
  // default campaign, every box test on every structure made the mesh level 87 s of a 404 s
  // run and 1.44 MB of a 5.3 MB results.json.
  const auto every_box = [](std::string_view s) {
    return s == "bvh.sah" || s == "bvh.median" || s == "grid" || s == "grid.tight";
  };
  const std::string first_box =
      !conservative.empty() ? conservative : (c.box_tests.empty() ? "" : c.box_tests.front());
  for (const auto structure : mesh_structures)
    for (const auto& b : c.box_tests) {
      const auto* v = box_variant(b);
      if (!every_box(structure) && b != first_box && !(v && v->deliberately_wrong())) continue;
      for (const auto& k : kernels) out.push_back({std::string(structure), b, k, "nearest"});
    }
  if (!conservative.empty() && !watertight.empty())
    for (const char* structure : {"bvh.sah", "grid", "kd.sah", "octree", "bsp", "grid_of_bvhs"}) {
      out.push_back({structure, conservative, watertight, "tight_pruning"});
      if (c.include_wrong)
        out.push_back({structure, conservative, watertight, "wrong.first_leaf_hit"});
    }
  return out;
}

bool mesh_level_judges(std::string_view triangle_kernel) {
  const auto* v = triangle_variant(triangle_kernel);
  return v && (!v->deliberately_wrong() || claims(v->claims, "watertight"));
}

MeshLevelResult run_mesh_level(const MeshLevelConfig& config, const std::vector<Scene>& scenes) {
  const auto start = Clock::now();
  MeshLevelResult result;
  for (const auto& b : config.box_tests)
    if (!box_variant(b)) throw std::invalid_argument("mesh level: no box test " + b);
  for (const auto& k : config.triangle_kernels)
    if (!triangle_variant(k)) throw std::invalid_argument("mesh level: no triangle kernel " + k);
  if (!config.triangle_kernels.empty() &&
      std::all_of(config.triangle_kernels.begin(), config.triangle_kernels.end(), wrong_kernel))
    throw std::invalid_argument(
        "mesh level: the structures need a correct triangle kernel beside the wrong ones");
  for (const auto& k : config.library_kernels)
    if (!library_variant(k))
      throw std::invalid_argument("mesh level: no plugin scene kernel " + k +
                                  " of the triangle family");
  if (config.image < 1 || config.image > 4096)
    throw std::invalid_argument("mesh level: the image is 1 to 4096 pixels a side");
  const std::vector<StructureConfig> configs = structure_configs(config);
  const std::size_t nk = config.triangle_kernels.size(), nc = configs.size();
  const std::size_t nl = config.library_kernels.size();
  if (scenes.empty() || nk == 0 || config.box_tests.empty()) return result;
  std::vector<std::size_t> scalars;  // 0 float, 1 double
  for (const auto& s : config.scalars) scalars.push_back(s == "float" ? 0 : 1);
  const auto kernel_index = [&](const std::string& name) {
    return std::size_t(
        std::find(config.triangle_kernels.begin(), config.triangle_kernels.end(), name) -
        config.triangle_kernels.begin());
  };
  // The images: per kernel, the SAH BVH with the first correct conservative box test (else the
  // first box test) and the nearest traversal; then every deliberately wrong box test and the
  // wrong traversal, with the first watertight kernel (else the first kernel).
  std::vector<std::size_t> image_configs;
  {
    std::string image_box = config.box_tests.front(), image_kernel;
    for (const auto& k : config.triangle_kernels)
      if (!wrong_kernel(k) && image_kernel.empty()) image_kernel = k;
    for (const auto& b : config.box_tests)
      if (const auto* v = box_variant(b);
          !v->deliberately_wrong() && claims(v->claims, "conservative")) {
        image_box = b;
        break;
      }
    for (const auto& k : config.triangle_kernels)
      if (!wrong_kernel(k) && claims(triangle_variant(k)->claims, "watertight")) {
        image_kernel = k;
        break;
      }
    for (std::size_t i = 0; i < nc; ++i) {
      const auto& c = configs[i];
      if (c.structure != "bvh.sah") continue;
      const bool wrong_box = box_variant(c.box)->deliberately_wrong();
      if ((c.traversal == "nearest" && c.box == image_box) ||
          (c.traversal == "nearest" && wrong_box && c.kernel == image_kernel) ||
          c.traversal == "wrong.first_leaf_hit")
        image_configs.push_back(i);
    }
  }

  // Scenes prepared once: geometry, the exact oracles and the structures per scalar.
  std::vector<Prepared> prepared(scenes.size());
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    Prepared& p = prepared[s];
    p.scene = &scenes[s];
    if (scenes[s].triangles.empty())
      throw std::invalid_argument("mesh level: scene " + scenes[s].name + " is empty");
    prepare_geometry(p);
    p.td = scenes[s].triangles;
    for (const auto& t : p.td) p.tf.push_back(geom::convert<float>(t));
    {
      std::vector<Triangle<double>> widened_f;
      for (const auto& t : p.tf) widened_f.push_back(geom::convert<double>(t));
      p.exact[0] = std::make_unique<oracle::ExactMesh>(widened_f);
      p.exact[1] = std::make_unique<oracle::ExactMesh>(p.td);
    }
    for (const auto name : mesh_structures) {
      auto t0 = Clock::now();
      p.sf.push_back(build_structure<float>(name, p.tf));
      const double sf = std::chrono::duration<double>(Clock::now() - t0).count();
      t0 = Clock::now();
      p.sd.push_back(build_structure<double>(name, p.td));
      const double sd = std::chrono::duration<double>(Clock::now() - t0).count();
      const auto size = [](const auto& structure) {
        return std::visit([](const auto& x) { return std::make_pair(x.node_count(), x.bytes()); },
                          structure);
      };
      const auto [nf, bf] = size(p.sf.back());
      const auto [nd, bd] = size(p.sd.back());
      result.builds.push_back(
          {scenes[s].name, "float", std::string(name), p.tf.size(), nf, bf, sf});
      result.builds.push_back(
          {scenes[s].name, "double", std::string(name), p.td.size(), nd, bd, sd});
      if (name != "grid.tight")
        if (auto boxes = own_boxes(p.sd.back()); !boxes.empty())
          p.own_boxes.push_back(std::move(boxes));
      if (const auto* bsp = std::get_if<accel::BspTree<double>>(&p.sd.back()))
        p.splitters = bsp->splitting_triangles();
    }
    result.scene_info.push_back({{"name", scenes[s].name},
                                 {"source", scenes[s].source},
                                 {"triangles", scenes[s].triangles.size()},
                                 {"vertices", p.vertices.size()},
                                 {"closed", scenes[s].closed},
                                 {"radius", p.radius},
                                 {"centre", {p.centre.x, p.centre.y, p.centre.z}}});
  }

  std::vector<Unit> units;
  const std::uint64_t pixels = std::uint64_t(config.image) * std::uint64_t(config.image);
  for (std::size_t s = 0; s < scenes.size(); ++s)
    for (const std::size_t sc : scalars)
      for (std::size_t cls = 0; cls < class_count; ++cls) {
        const std::uint64_t n = cls == camera_class ? pixels : config.rays;
        for (std::uint64_t first = 0; first < n; first += chunk_rays)
          units.push_back({s, sc, cls, first, std::min(chunk_rays, n - first)});
      }

  std::vector<UnitOutcome> done(units.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  const auto work = [&](unsigned) {
    for (std::size_t u; !stop && (u = next++) < units.size();) {
      const Unit& unit = units[u];
      const Prepared& p = prepared[unit.scene];
      UnitOutcome& out = done[u];
      out.kernels.assign(nk, {});
      out.structures.assign(nc, {});
      out.leak_example.assign(nk, nullptr);
      out.false_hit_example.assign(nk, nullptr);
      out.structure_example.assign(nc, nullptr);
      out.kernel_seconds.assign(nk, 0);
      out.structure_seconds.assign(nc, 0);
      const std::string scalar = unit.scalar == 0 ? "float" : "double";
      std::vector<Ray<double>> rays;  // as the kernels see them, read exactly
      for (std::uint64_t i = 0; i < unit.count; ++i) {
        const Ray<double> r = generate(p, config.seed, unit.cls, unit.first + i, config.image);
        rays.push_back(unit.scalar == 0 ? geom::convert<double>(geom::convert<float>(r)) : r);
      }
      std::vector<RayResult> rr(rays.size());
      auto t0 = Clock::now();
      for (std::size_t i = 0; i < rays.size(); ++i) {
        const auto& o = rays[i].origin;
        const auto& d = rays[i].direction;
        const bool finite = std::isfinite(o.x) && std::isfinite(o.y) && std::isfinite(o.z) &&
                            std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.z);
        if (!finite) throw std::logic_error("mesh level: a generated ray is not finite");
        rr[i].exact = p.exact[unit.scalar]->nearest(rays[i]);
        rr[i].brute.resize(nk);
        rr[i].structure.resize(nc);
      }
      out.exact_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      if (nl > 0) {
        out.rays = rays;
        for (const auto& r : rr) out.exact.push_back(r.exact);
      }
      const auto run = [&]<class T>(const std::vector<Triangle<T>>& tris,
                                    const std::vector<Structure<T>>& structures) {
        std::vector<Ray<T>> rt;
        for (const auto& r : rays) rt.push_back(geom::convert<T>(r));
        for (std::size_t k = 0; k < nk; ++k) {
          const auto test = triangle_variant(config.triangle_kernels[k])->template kernel<T>();
          accel::Work w;
          const auto k0 = Clock::now();
          for (std::size_t i = 0; i < rt.size(); ++i)
            rr[i].brute[k] = widened(accel::brute_force<T>(rt[i], tris, test, w));
          out.kernel_seconds[k] = std::chrono::duration<double>(Clock::now() - k0).count();
        }
        for (std::size_t c = 0; c < nc; ++c) {
          const auto& cfg = configs[c];
          const auto box = box_variant(cfg.box)->template kernel<T>();
          const auto test = triangle_variant(cfg.kernel)->template kernel<T>();
          const auto traversal = traversal_of(cfg.traversal);
          accel::Work w;
          const auto c0 = Clock::now();
          const auto over = [&](const auto& structure) {
            for (std::size_t i = 0; i < rt.size(); ++i)
              rr[i].structure[c] = widened(structure.nearest(rt[i], box, test, w, traversal));
          };
          std::visit(over, structures[structure_index(cfg.structure)]);
          out.structure_seconds[c] = std::chrono::duration<double>(Clock::now() - c0).count();
          out.structures[c].nodes = w.nodes;
          out.structures[c].triangle_tests = w.triangle_tests;
        }
      };
      if (unit.scalar == 0)
        run(p.tf, p.sf);
      else
        run(p.td, p.sd);
      // Judged, in index order (the first example is the one with the smallest index).
      out.image_codes.assign(image_configs.size(), std::string());
      for (std::size_t i = 0; i < rays.size(); ++i) {
        const auto& ex = rr[i].exact;
        const auto example = [&] {
          return ray_json(rays[i], *p.scene, mesh_classes[unit.cls], unit.first + i, scalar);
        };
        std::vector<int> kernel_code(nk, 0);
        for (std::size_t k = 0; k < nk; ++k)
          kernel_code[k] = judge_kernel(p, unit.scalar, rays[i], ex, rr[i].brute[k], out.kernels[k],
                                        out.leak_example[k], out.false_hit_example[k], example);
        std::vector<int> structure_code(nc, -1);
        for (std::size_t c = 0; c < nc; ++c) {
          auto& n = out.structures[c];
          const auto& s = rr[i].structure[c];
          const auto& b = rr[i].brute[kernel_index(configs[c].kernel)];
          ++n.rays;
          const bool culled = b.hit && !s.hit;
          const bool misnamed = s.hit && (!b.hit || s.t != b.t || s.triangle != b.triangle);
          if (culled) ++n.false_culls, structure_code[c] = 5;
          if (misnamed) ++n.wrong_nearest, structure_code[c] = 6;
          if ((culled || misnamed) && out.structure_example[c].is_null())
            out.structure_example[c] = example();
        }
        if (unit.cls == camera_class)
          for (std::size_t m = 0; m < image_configs.size(); ++m) {
            const std::size_t c = image_configs[m];
            const int code = structure_code[c] >= 0 ? structure_code[c]
                                                    : kernel_code[kernel_index(configs[c].kernel)];
            out.image_codes[m] += char('0' + code);
          }
      }
    }
  };
  run_on_threads(config.threads ? std::min(config.threads, max_threads)
                                : std::max(1u, std::thread::hardware_concurrency()),
                 work, [&] { stop = true; });

  // The libraries' scene kernels: per scene, scalar and kernel (in that order), one scene
  // built and asked every ray the units generated for them, in unit order (library_answers),
  // judged against the units' exact verdicts.
  struct LibraryJob {
    std::size_t scene, scalar, kernel;
    std::vector<KernelCounts> by_class;
    nlohmann::json leak_example, false_hit_example, failure_example;
    double seconds = 0;
    std::uint64_t rays = 0;
  };
  std::vector<LibraryJob> library_jobs;
  for (std::size_t s = 0; s < scenes.size(); ++s)
    for (const std::size_t sc : scalars)
      for (std::size_t l = 0; l < nl; ++l) {
        const TriangleVariant& v = *library_variant(config.library_kernels[l]);
        if (sc == 0 ? v.scene_float != nullptr : v.scene_double != nullptr)
          library_jobs.push_back(
              {s, sc, l, std::vector<KernelCounts>(class_count), nullptr, nullptr, nullptr, 0, 0});
      }
  std::atomic<std::size_t> next_job{0};
  const auto library_work = [&](unsigned) {
    for (std::size_t j; !stop && (j = next_job++) < library_jobs.size();) {
      LibraryJob& job = library_jobs[j];
      const Prepared& p = prepared[job.scene];
      const TriangleVariant& v = *library_variant(config.library_kernels[job.kernel]);
      std::vector<std::size_t> of;  // the job's units, in order
      std::vector<Ray<double>> rays;
      for (std::size_t u = 0; u < units.size(); ++u)
        if (units[u].scene == job.scene && units[u].scalar == job.scalar) {
          of.push_back(u);
          rays.insert(rays.end(), done[u].rays.begin(), done[u].rays.end());
        }
      LibraryAnswers answers;
      answers.hits.resize(rays.size());
      const auto ask = [&]<class T>(const std::vector<Triangle<T>>& triangles) {
        std::vector<Ray<T>> rt;
        for (const auto& r : rays) rt.push_back(geom::convert<T>(r));
        library_answers(v, triangles, rt, 0, rt.size(), answers);
      };
      if (job.scalar == 0)
        ask(p.tf);
      else
        ask(p.td);
      job.seconds = answers.seconds;
      job.rays = rays.size();
      const std::string scalar = job.scalar == 0 ? "float" : "double";
      std::size_t i = 0;
      for (const std::size_t u : of)
        for (std::size_t r = 0; r < done[u].rays.size(); ++r, ++i) {
          const Unit& unit = units[u];
          const auto example = [&] {
            return ray_json(rays[i], *p.scene, mesh_classes[unit.cls], unit.first + r, scalar);
          };
          KernelCounts& n = job.by_class[unit.cls];
          if (const auto f = answers.failures.find(i); f != answers.failures.end()) {
            ++n.rays;
            ++n.failures;
            if (job.failure_example.is_null()) {
              job.failure_example = example();
              job.failure_example["failure"] = f->second;
            }
            continue;
          }
          judge_kernel(p, job.scalar, rays[i], done[u].exact[r], answers.hits[i], n,
                       job.leak_example, job.false_hit_example, example);
        }
    }
  };
  if (!library_jobs.empty())
    run_on_threads(config.threads ? std::min(config.threads, max_threads)
                                  : std::max(1u, std::thread::hardware_concurrency()),
                   library_work, [&] { stop = true; });

  // Merged in unit order.
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> kernel_at, structure_at;
  std::map<std::tuple<std::size_t, std::size_t, std::string>, MeshTiming> timing;
  std::map<std::pair<std::size_t, std::size_t>, std::vector<std::string>> images;
  // The tally of (scene and scalar, kernel or configuration), made on first use, in the
  // order units first name them.
  const auto tally = [&](auto& at, auto& list, std::size_t key, std::size_t i,
                         auto&& make) -> auto& {
    const auto [it, fresh] = at.emplace(std::make_pair(key, i), list.size());
    if (fresh) list.push_back(make());
    return list[it->second];
  };
  for (std::size_t u = 0; u < units.size(); ++u) {
    const Unit& unit = units[u];
    const UnitOutcome& r = done[u];
    const std::string scalar = unit.scalar == 0 ? "float" : "double";
    const std::string& scene = scenes[unit.scene].name;
    const std::size_t at = unit.scene * 2 + unit.scalar;
    for (std::size_t k = 0; k < nk; ++k) {
      KernelTally& t = tally(kernel_at, result.kernels, at, k, [&] {
        return KernelTally{scene,
                           scalar,
                           config.triangle_kernels[k],
                           scenes[unit.scene].closed,
                           std::vector<KernelCounts>(class_count),
                           nullptr,
                           nullptr,
                           false,
                           nullptr};
      });
      t.by_class[unit.cls] += r.kernels[k];
      if (t.leak_example.is_null()) t.leak_example = r.leak_example[k];
      if (t.false_hit_example.is_null()) t.false_hit_example = r.false_hit_example[k];
      auto& tm = timing[{at, 0, "brute force " + t.kernel}];
      tm.seconds += r.kernel_seconds[k];
      tm.rays += unit.count;
    }
    for (std::size_t c = 0; c < nc; ++c) {
      StructureTally& t = tally(structure_at, result.structures, at, c, [&] {
        return StructureTally{scene, scalar, configs[c], std::vector<StructureCounts>(class_count),
                              nullptr};
      });
      t.by_class[unit.cls] += r.structures[c];
      if (t.example.is_null()) t.example = r.structure_example[c];
      auto& tm = timing[{at, 1 + c, configs[c].label()}];
      tm.seconds += r.structure_seconds[c];
      tm.rays += unit.count;
    }
    auto& te = timing[{at, nc + 1, "exact"}];
    te.seconds += r.exact_seconds;
    te.rays += unit.count;
    if (unit.cls == camera_class) {
      auto& codes = images[{unit.scene, unit.scalar}];
      codes.resize(image_configs.size());
      for (std::size_t m = 0; m < image_configs.size(); ++m) codes[m] += r.image_codes[m];
    }
  }
  for (const LibraryJob& job : library_jobs) {
    const std::string& name = config.library_kernels[job.kernel];
    KernelTally t{scenes[job.scene].name,
                  job.scalar == 0 ? "float" : "double",
                  name,
                  scenes[job.scene].closed,
                  job.by_class,
                  job.leak_example,
                  job.false_hit_example,
                  true,
                  job.failure_example};
    result.kernels.push_back(std::move(t));
    auto& tm = timing[{job.scene * 2 + job.scalar, 0, "library " + name}];
    tm.seconds += job.seconds;
    tm.rays += job.rays;
  }
  for (auto& [key, t] : timing) {
    const std::size_t s = std::get<0>(key) / 2;
    t.scene = scenes[s].name;
    t.scalar = std::get<0>(key) % 2 == 0 ? "float" : "double";
    t.what = std::get<2>(key);
    result.timings.push_back(t);
  }
  for (auto& [key, codes] : images)
    for (std::size_t m = 0; m < image_configs.size(); ++m)
      result.images.push_back({scenes[key.first].name, key.second == 0 ? "float" : "double",
                               configs[image_configs[m]], config.image, codes[m]});

  // Claims, per scalar: the structure's with a conservative box and the nearest traversal
  // (the wrong traversal claims what it imitates); no leak for a watertight kernel.
  for (const auto& scalar : config.scalars) {
    for (std::size_t c = 0; c < nc; ++c) {
      const auto& cfg = configs[c];
      // Only a watertight kernel's: the others' t can be so far off (a ray nearly in a
      // triangle's plane) that pruning by it loses the nearest hit, and their false hits
      // outside a node's box are culled: measured, not claimed.
      // Nor the grid without its cell margin, whose losses are what it is there to show.
      if (!claims(box_variant(cfg.box)->claims, "conservative") ||
          !claims(triangle_variant(cfg.kernel)->claims, "watertight") ||
          cfg.traversal == "tight_pruning" || cfg.structure == "grid.tight")
        continue;
      // The grid's walk starts from the rounded entry point o + t0 d, off by about |o| u: from
      // a far origin that is cells away, beyond its one cell of margin (measured in float,
      // not claimed there).
      const bool grid = cfg.structure == "grid" || cfg.structure == "grid_of_bvhs";
      MeshClaim claim{cfg.label(),
                      scalar,
                      "no_false_cull",
                      std::string("with a conservative box test and a watertight kernel, the "
                                  "nearest-hit traversal returns the brute force's nearest hit: "
                                  "no false cull, no wrong nearest hit") +
                          (grid ? ", in every class but far_origin" : ""),
                      0,
                      0,
                      nullptr};
      for (const auto& t : result.structures)
        if (t.scalar == scalar && t.config.label() == cfg.label()) {
          for (std::size_t c = 0; c < class_count; ++c) {
            if (grid && mesh_classes[c] == "far_origin") continue;
            claim.tried += t.by_class[c].rays;
            claim.broken += t.by_class[c].false_culls + t.by_class[c].wrong_nearest;
          }
          if (claim.counterexample.is_null() && !t.example.is_null() &&
              !(grid && t.example.at("class") == "far_origin"))
            claim.counterexample = t.example;
        }
      result.claims.push_back(std::move(claim));
    }
    std::vector<std::pair<std::string, const TriangleVariant*>> watertight;
    for (const auto& k : config.triangle_kernels) watertight.emplace_back(k, triangle_variant(k));
    for (const auto& k : config.library_kernels) watertight.emplace_back(k, library_variant(k));
    for (const auto& [k, v] : watertight) {
      if (!claims(v->claims, "watertight") || !v->info().has_scalar(scalar)) continue;
      const bool library = !v->plugin.empty();
      // Not from far origins: there the kernel translates the vertices by the origin and
      // rounds them onto a coarse grid (2^-3 at 2^20 in float), another closed surface than
      // the exact one; what that loses is measured (far_origin's leaks), not claimed. A
      // library's ray without an answer (a crash) breaks it too.
      MeshClaim claim{
          k,
          scalar,
          "no_leak",
          std::string("on a closed mesh, every ray the exact oracle finds going through "
                      "the volume (crossing a triangle, or a shared edge from the same side of "
                      "both, the next event not on a neighbour) is hit by ") +
              (library ? "the library's query of the whole mesh" : "the brute force") +
              ", in every class but far_origin",
          0,
          0,
          nullptr};
      for (const auto& t : result.kernels)
        if (t.scalar == scalar && t.kernel == k && t.closed) {
          for (std::size_t c = 0; c < class_count; ++c) {
            if (mesh_classes[c] == "far_origin") continue;
            claim.tried +=
                t.by_class[c].exact_hits + t.by_class[c].edge_crossings + t.by_class[c].failures;
            claim.broken += t.by_class[c].leaks + t.by_class[c].failures;
          }
          if (claim.counterexample.is_null() && !t.failure_example.is_null() &&
              t.failure_example.at("class") != "far_origin")
            claim.counterexample = t.failure_example;
          if (claim.counterexample.is_null() && !t.leak_example.is_null() &&
              t.leak_example.at("class") != "far_origin")
            claim.counterexample = t.leak_example;
        }
      result.claims.push_back(std::move(claim));
    }
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

void replay_mesh_ray(const nlohmann::json& c, std::ostream& out) {
  const auto text = [&](const char* key) {
    if (!c.contains(key) || !c[key].is_string())
      throw CaseFormatError(std::string("a mesh ray needs the string \"") + key + "\"");
    return c[key].get<std::string>();
  };
  const std::string scalar = text("scalar"), name = text("scene");
  if (scalar != "float" && scalar != "double")
    throw CaseFormatError("scalar must be \"float\" or \"double\"");
  const auto vec = [&](const char* key) {
    if (!c.contains(key) || !c[key].is_array() || c[key].size() != 3)
      throw CaseFormatError(std::string(key) + " must be an array of 3 numbers");
    V v;
    for (int a = 0; a < 3; ++a) {
      const auto& x = c[key][std::size_t(a)];
      if (!x.is_string()) throw CaseFormatError(std::string(key) + ": coordinates in hex strings");
      v[a] = scalar == "float" ? double(parse_scalar<float>(x.get<std::string>()))
                               : parse_scalar<double>(x.get<std::string>());
    }
    return v;
  };
  const Ray<double> ray{vec("origin"), vec("direction")};
  for (const double x : {ray.origin.x, ray.origin.y, ray.origin.z, ray.direction.x, ray.direction.y,
                         ray.direction.z})
    if (!std::isfinite(x)) throw CaseFormatError("a mesh ray's coordinates must be finite");
  std::optional<Scene> scene;
  for (auto& s : default_scenes())
    if (s.name == name) scene = std::move(s);
  if (!scene) {
    const std::string source = c.value("source", std::string());
    if (source.empty() || source == "generated")
      throw CaseFormatError("no scene \"" + name + "\" here (and no \"source\" file to read)");
    scene = scene_from_file(source);
  }
  std::vector<Triangle<double>> tris;  // as the kernels see them, read exactly
  for (const auto& t : scene->triangles)
    tris.push_back(scalar == "float" ? geom::convert<double>(geom::convert<float>(t)) : t);
  const oracle::ExactMesh exact(tris);
  const oracle::MeshVerdict v = exact.nearest(ray);
  char line[512];
  const auto print = [&](const char* format, auto... args) {
    std::snprintf(line, sizeof line, format, args...);
    out << line;
  };
  print("mesh %s (%zu triangles, %s), %s, class %s, index %llu\n", scene->name.c_str(), tris.size(),
        scene->source.c_str(), scalar.c_str(), c.value("class", "-").c_str(),
        static_cast<unsigned long long>(c.value("index", std::uint64_t(0))));
  print("ray origin (%a, %a, %a) direction (%a, %a, %a)\n", ray.origin.x, ray.origin.y,
        ray.origin.z, ray.direction.x, ray.direction.y, ray.direction.z);
  print("exact: %s", oracle::to_string(v.decision));
  if (v.triangle >= 0) print(" at t %.17g (%a), triangle %d", v.t_double, v.t_double, v.triangle);
  if (v.next_triangle >= 0) print("; next event t %.17g, triangle %d", v.t_next, v.next_triangle);
  print(" (%zu candidates)\n", v.candidates);
  const auto run = [&]<class T>() {
    std::vector<Triangle<T>> tt;
    for (const auto& t : tris) tt.push_back(geom::convert<T>(t));
    const Ray<T> rt = geom::convert<T>(ray);
    const auto hit_text = [](const auto& h) {
      char b[96];
      if (!h.hit) return std::string("miss");
      std::snprintf(b, sizeof b, "hit t %.9g (%a), triangle %d", double(h.t), double(h.t),
                    int(h.triangle));
      return std::string(b);
    };
    const auto brute = [&](const auto& list) {
      for (const auto& k : list) {
        if (!mesh_level_judges(k.name)) continue;
        accel::Work w;
        const auto b = accel::brute_force<T>(rt, tt, k.template kernel<T>(), w);
        print("brute force %-26s %s\n", std::string(k.name).c_str(), hit_text(b).c_str());
      }
    };
    brute(kernels::triangle_variants);
    brute(kernels::triangle_wrong_variants);
    // Every structure configuration a campaign with every box test, every kernel and the
    // wrong traversal judges (structure_configs), each structure built once.
    MeshLevelConfig all;
    for (const auto& box : kernels::aabb_variants) all.box_tests.emplace_back(box.name);
    for (const auto& k : kernels::triangle_variants) all.triangle_kernels.emplace_back(k.name);
    all.include_wrong = true;
    std::vector<std::optional<Structure<T>>> built(std::size(mesh_structures));
    for (const auto& cfg : structure_configs(all)) {
      auto& structure = built[structure_index(cfg.structure)];
      if (!structure) structure.emplace(build_structure<T>(cfg.structure, tt));
      const auto box = box_variant(cfg.box)->template kernel<T>();
      const auto test = triangle_variant(cfg.kernel)->template kernel<T>();
      accel::Work w;
      const auto h = std::visit(
          [&](const auto& s) { return s.nearest(rt, box, test, w, traversal_of(cfg.traversal)); },
          *structure);
      print("%-12s %-22s %-26s %s%s%s (%llu nodes, %llu triangles)\n", cfg.structure.c_str(),
            cfg.box.c_str(), cfg.kernel.c_str(), cfg.traversal == "nearest" ? "" : "[",
            cfg.traversal == "nearest" ? "" : (cfg.traversal + "] ").c_str(), hit_text(h).c_str(),
            static_cast<unsigned long long>(w.nodes),
            static_cast<unsigned long long>(w.triangle_tests));
    }
  };
  if (scalar == "float")
    run.template operator()<float>();
  else
    run.template operator()<double>();
}

namespace {
// j with the fields that name a structure configuration in results.json.
nlohmann::json with_config(nlohmann::json j, const StructureConfig& c) {
  j["structure"] = c.structure;
  j["box"] = c.box;
  j["kernel"] = c.kernel;
  j["traversal"] = c.traversal;
  return j;
}
}  // namespace

namespace {
// The example rays of the mesh level, each written once (JSON "examples") and named by its
// index where it is an example: the same ray is the first loss of many configurations of a
// scene (every structure over a kernel that leaks it), and written in each of them the
// examples were a fifth of the default campaign's mesh level in results.json.
class ExampleTable {
 public:
  nlohmann::json ref(const nlohmann::json& example) {
    if (example.is_null()) return nullptr;
    const auto [it, added] = index_.emplace(example.dump(), examples_.size());
    if (added) examples_.push_back(example);
    return it->second;
  }
  nlohmann::json take() { return std::move(examples_); }

 private:
  std::map<std::string, std::size_t> index_;
  nlohmann::json examples_ = nlohmann::json::array();
};
}  // namespace

nlohmann::json mesh_level_json(const MeshLevelResult& r) {
  ExampleTable examples;
  nlohmann::json classes = nlohmann::json::array();
  for (const auto c : mesh_classes) classes.push_back(c);
  nlohmann::json kernels = nlohmann::json::array();
  for (const auto& t : r.kernels) {
    nlohmann::json by = nlohmann::json::array();
    for (const auto& n : t.by_class)
      by.push_back({n.rays, n.exact_hits, n.boundaries, n.leaks, n.false_hits, n.sliver_losses,
                    n.failures, n.edge_crossings});
    nlohmann::json k = {{"scene", t.scene},
                        {"scalar", t.scalar},
                        {"kernel", t.kernel},
                        {"closed", t.closed},
                        {"by_class", by},
                        {"leak_example", examples.ref(t.leak_example)},
                        {"false_hit_example", examples.ref(t.false_hit_example)}};
    if (t.library) {
      k["library"] = true;
      k["failure_example"] = examples.ref(t.failure_example);
    }
    kernels.push_back(std::move(k));
  }
  nlohmann::json structures = nlohmann::json::array();
  for (const auto& t : r.structures) {
    nlohmann::json by = nlohmann::json::array();
    for (const auto& n : t.by_class)
      by.push_back({n.rays, n.false_culls, n.wrong_nearest, n.nodes, n.triangle_tests});
    structures.push_back(with_config({{"scene", t.scene},
                                      {"scalar", t.scalar},
                                      {"by_class", by},
                                      {"example", examples.ref(t.example)}},
                                     t.config));
  }
  nlohmann::json builds = nlohmann::json::array();
  for (const auto& b : r.builds)
    builds.push_back({{"scene", b.scene},
                      {"scalar", b.scalar},
                      {"structure", b.structure},
                      {"triangles", b.triangles},
                      {"nodes", b.nodes},
                      {"bytes", b.bytes}});
  nlohmann::json legend = nlohmann::json::array();
  for (const auto l : mesh_image_legend) legend.push_back(l);
  nlohmann::json images = nlohmann::json::array();
  for (const auto& m : r.images)
    images.push_back(with_config({{"scene", m.scene},
                                  {"scalar", m.scalar},
                                  {"size", m.size},
                                  {"runs", ulp_map_runs(m.codes)}},
                                 m.config));
  nlohmann::json claims_out = nlohmann::json::array();
  for (const auto& c : r.claims)
    claims_out.push_back(claim_json({{"subject", c.subject}}, c.scalar, c.claim, c.statement,
                                    c.tried, c.broken, c.counterexample));
  return {
      {"classes", classes},
      {"kernel_columns",
       {"rays", "exact_hits", "boundaries", "leaks", "false_hits", "sliver_losses", "failures",
        "edge_crossings"}},
      {"structure_columns", {"rays", "false_culls", "wrong_nearest", "nodes", "triangle_tests"}},
      {"scenes", r.scene_info},
      {"kernels", kernels},
      {"structures", structures},
      {"builds", builds},
      {"image_legend", legend},
      {"images", images},
      {"claims", claims_out},
      {"examples", examples.take()}};
}

nlohmann::json mesh_level_timings_json(const MeshLevelResult& r) {
  nlohmann::json per = nlohmann::json::array();
  for (const auto& t : r.timings)
    per.push_back({{"scene", t.scene},
                   {"scalar", t.scalar},
                   {"what", t.what},
                   {"ns_per_ray", timing_digits(t.rays ? 1e9 * t.seconds / double(t.rays) : 0.0)}});
  nlohmann::json builds = nlohmann::json::array();
  for (const auto& b : r.builds)
    builds.push_back({{"scene", b.scene},
                      {"scalar", b.scalar},
                      {"structure", b.structure},
                      {"seconds", timing_digits(b.seconds)}});
  return {{"seconds", r.seconds}, {"per_ray", per}, {"builds", builds}};
}

}  // namespace rayrobust::verify
