// What the structures' tests (tests/accel/) share: the mesh level's scenes, rays aimed at a
// scene's box and rays lying in given axis-aligned planes, and the comparison of a structure's
// answers with the brute force of the same triangle kernel, ray by ray (and the expectation
// that the robust configuration keeps it).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "rayrobust/accel/structure.hpp"
#include "rayrobust/kernels/aabb_variants.hpp"
#include "rayrobust/kernels/triangle_variants.hpp"
#include "rayrobust/verify/mesh_level.hpp"
#include "support/test_support.hpp"

namespace rayrobust::test {

// A default scene of the mesh level (verify/mesh_level.hpp) by name, in T (rounded once).
template <class T>
std::vector<geom::Triangle<T>> mesh_scene(const std::string& name) {
  for (auto& s : verify::default_scenes())
    if (s.name == name) {
      std::vector<geom::Triangle<T>> out;
      for (const auto& t : s.triangles) out.push_back(geom::convert<T>(t));
      return out;
    }
  throw std::runtime_error("no scene " + name);
}

// Rays from 2 to 4 half-diagonals about the centre of the triangles' box, aimed at random
// points of the box.
template <class T>
std::vector<geom::Ray<T>> rays_at_box(const std::vector<geom::Triangle<T>>& tris, int count,
                                      std::uint64_t seed) {
  const auto b = geom::convert<double>(accel::bounds_of<T>(tris));
  const geom::Vec3<double> centre = 0.5 * (b.lo + b.hi);
  const double radius = 0.5 * std::sqrt(dot(b.hi - b.lo, b.hi - b.lo));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
  std::vector<geom::Ray<T>> out;
  while (int(out.size()) < count) {
    const geom::Vec3<double> w{u(rng), u(rng), u(rng)};
    if (dot(w, w) > 1 || dot(w, w) < 0.01) continue;
    const geom::Vec3<double> o = centre + (radius * (2 + 2 * unit(rng)) / std::sqrt(dot(w, w))) * w;
    geom::Vec3<double> aim;
    for (std::size_t k = 0; k < 3; ++k) aim[k] = b.lo[k] + unit(rng) * (b.hi[k] - b.lo[k]);
    out.push_back({geom::convert<T>(o), geom::convert<T>(aim - o)});
  }
  return out;
}

// Axis-aligned rays lying in a face plane of one of the boxes (exactly: the coordinate is the
// box's, in T), from outside the scene's box, along one of the plane's other two axes.
template <class T>
std::vector<geom::Ray<T>> rays_in_planes(const std::vector<geom::Aabb<T>>& boxes,
                                         const geom::Aabb<T>& scene, int count,
                                         std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<geom::Ray<T>> out;
  for (int i = 0; i < count && !boxes.empty(); ++i) {
    const auto& b = boxes[rng() % boxes.size()];
    const std::size_t a = rng() % 3, d = (a + 1 + rng() % 2) % 3, e = 3 - a - d;
    geom::Ray<T> r{};
    r.origin[a] = rng() % 2 ? b.lo[a] : b.hi[a];
    r.origin[e] = T(double(b.lo[e]) + unit(rng) * (double(b.hi[e]) - double(b.lo[e])));
    const bool up = rng() % 2;
    const double span = double(scene.hi[d]) - double(scene.lo[d]);
    r.origin[d] = T(up ? double(scene.lo[d]) - span : double(scene.hi[d]) + span);
    r.direction[d] = up ? T(1) : T(-1);
    out.push_back(r);
  }
  return out;
}

struct StructureCounts {
  int rays = 0, hits = 0, differ = 0, false_culls = 0, farther = 0;
};

// The structure's answer against the brute force's, ray by ray, with the named box test and
// triangle kernel.
template <class T, class Structure>
StructureCounts against_brute_force(const Structure& s, const std::vector<geom::Triangle<T>>& tris,
                                    const std::vector<geom::Ray<T>>& rays, std::string_view box,
                                    std::string_view kernel, accel::Traversal traversal) {
  const auto& bv = variant_named(kernels::aabb_variants, box);
  const auto& tv = variant_named(kernels::triangle_variants, kernel);
  accel::BoxTest<T> box_test;
  accel::TriangleTest<T> triangle_test;
  if constexpr (std::is_same_v<T, float>) {
    box_test = bv.kernel_float, triangle_test = tv.kernel_float;
  } else {
    box_test = bv.kernel_double, triangle_test = tv.kernel_double;
  }
  StructureCounts n;
  for (const auto& ray : rays) {
    accel::Work w;
    const auto brute = accel::brute_force<T>(ray, tris, triangle_test, w);
    const auto h = s.nearest(ray, box_test, triangle_test, w, traversal);
    ++n.rays;
    n.hits += brute.hit;
    if (h.hit != brute.hit || h.t != brute.t || h.triangle != brute.triangle) ++n.differ;
    if (brute.hit && !h.hit) ++n.false_culls;
    if (brute.hit && h.hit && h.t > brute.t) ++n.farther;
  }
  return n;
}

// The robust box test and woop_watertight through `s`, nearest traversal: the brute force's
// answer on every ray of each set, and each set does meet the mesh (a quarter of its rays).
template <class T, class Structure>
void expect_brute_forces_answer(const Structure& s, const std::vector<geom::Triangle<T>>& tris,
                                const std::vector<std::vector<geom::Ray<T>>>& ray_sets) {
  for (const auto& rays : ray_sets) {
    const auto n = against_brute_force(s, tris, rays, "aabb.robust", "triangle.woop_watertight",
                                       accel::Traversal::nearest);
    EXPECT_EQ(n.differ, 0);
    EXPECT_GT(n.hits, n.rays / 4);  // the rays do meet the mesh
  }
}

}  // namespace rayrobust::test
