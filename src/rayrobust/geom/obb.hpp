#pragma once

#include <array>

#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::geom {

// The closed oriented box {x : |axis_i . (x - centre)| <= half_i, i < 3}. The axes are
// taken as given: a rotation rounded to T is not exactly orthonormal, and the box is the
// parallelepiped its rounded axes define (exactly what the oracle judges). Half extents
// may be 0 (a flat box: a rectangle, a segment, a point); a negative one makes the box
// empty, linearly dependent axes make it degenerate.
template <class T>
struct Obb {
  Vec3<T> centre;
  std::array<Vec3<T>, 3> axis;
  Vec3<T> half;
};

template <class U, class T>
constexpr Obb<U> convert(const Obb<T>& b) {
  return {convert<U>(b.centre),
          {convert<U>(b.axis[0]), convert<U>(b.axis[1]), convert<U>(b.axis[2])},
          convert<U>(b.half)};
}

}  // namespace rayrobust::geom
