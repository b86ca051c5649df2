#pragma once

#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::geom {

// The sphere surface {x : |x - centre| = radius} (a closed set; the ball's interior
// is not part of it).
template <class T>
struct Sphere {
  Vec3<T> centre;
  T radius{};
};

template <class U, class T>
constexpr Sphere<U> convert(const Sphere<T>& s) {
  return {convert<U>(s.centre), static_cast<U>(s.radius)};
}

}  // namespace rayrobust::geom
