// Ray-triangle cases: one ray and one triangle, or one ray and a small mesh (two
// triangles sharing an edge, a fan sharing a vertex) for the leak classes.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "rayrobust/fp/fp.hpp"
#include "rayrobust/geom/ray.hpp"
#include "rayrobust/geom/triangle.hpp"

namespace rayrobust::verify {

inline constexpr std::size_t max_mesh_triangles = 8;

template <fp::Scalar T>
struct TriangleCase {
  geom::Ray<T> ray;
  std::array<geom::Triangle<T>, max_mesh_triangles> triangles{};
  std::size_t count = 1;

  std::span<const geom::Triangle<T>> mesh() const { return {triangles.data(), count}; }
};

// The classes of generated ray-triangle cases, in the order they are listed.
inline constexpr std::string_view triangle_classes[] = {
    "generic",        // origin within a few sizes of a random triangle, aim in or near it
    "near_edge",      // aim a point exactly on an edge, moved off it by 2^-60 .. 2^0
    "near_vertex",    // the same at a vertex
    "parallel_plane", // direction within 2^-60 .. 2^0 of the plane; exactly parallel too
    "far_origin",     // a generic case translated by 10^1 .. 10^8 times its size (strata)
    "shared_edge",    // two triangles sharing an edge, the ray at or near it
    "shared_vertex",  // a closed fan of 3 to 8 triangles, the ray at or near its centre
};

bool is_triangle_class(std::string_view name);

// Case `index` of class `cls` for campaign seed `seed`: a pure function of the four.
template <fp::Scalar T>
TriangleCase<T> generate_triangle_case(std::uint64_t seed, std::string_view cls,
                                       std::uint64_t index);

}  // namespace rayrobust::verify
