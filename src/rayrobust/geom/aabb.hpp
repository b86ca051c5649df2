#pragma once

#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::geom {

// The closed axis-aligned box {x : lo <= x <= hi componentwise}. It is non-empty when
// lo <= hi in every coordinate, and may be flat (lo == hi in some coordinate: a
// rectangle, a segment or a point); lo > hi in any coordinate is the empty box.
template <class T>
struct Aabb {
  Vec3<T> lo, hi;
};

template <class U, class T>
constexpr Aabb<U> convert(const Aabb<T>& b) {
  return {convert<U>(b.lo), convert<U>(b.hi)};
}

}  // namespace rayrobust::geom
