#pragma once

#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::geom {

// The plane {x : x . normal = offset}. The normal need not be unit length; a zero
// normal is a degenerate input (the "plane" is empty or all of space), which the
// oracle answers as a degenerate boundary (oracle/plane_verdict.hpp).
template <class T>
struct Plane {
  Vec3<T> normal;
  T offset{};
};

template <class U, class T>
constexpr Plane<U> convert(const Plane<T>& p) {
  return {convert<U>(p.normal), static_cast<U>(p.offset)};
}

}  // namespace rayrobust::geom
