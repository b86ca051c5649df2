#pragma once

#include <array>
#include <cstddef>

#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::geom {

// The closed convex polyhedron {x : x . normal[i] <= offset[i], i < count}: an
// intersection of at most 16 half-spaces. It may be unbounded (too few faces to
// enclose a volume) or empty; the normals need not be unit length, and a zero normal
// is the whole space (offset >= 0) or nothing (offset < 0). Entries at count and beyond
// are ignored.
template <class T>
struct ConvexPolyhedron {
  static constexpr std::size_t max_faces = 16;
  std::array<Vec3<T>, max_faces> normal{};
  std::array<T, max_faces> offset{};
  std::size_t count = 0;
};

template <class U, class T>
constexpr ConvexPolyhedron<U> convert(const ConvexPolyhedron<T>& p) {
  ConvexPolyhedron<U> out;
  out.count = p.count;
  for (std::size_t i = 0; i < ConvexPolyhedron<T>::max_faces; ++i) {
    out.normal[i] = convert<U>(p.normal[i]);
    out.offset[i] = static_cast<U>(p.offset[i]);
  }
  return out;
}

}  // namespace rayrobust::geom
