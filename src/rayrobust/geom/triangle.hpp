#pragma once

#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::geom {

// The closed triangle with vertices v0, v1, v2 (a set: both sides, edges and
// vertices included).
template <class T>
struct Triangle {
  Vec3<T> v0, v1, v2;
  constexpr const Vec3<T>& vertex(int i) const { return i == 0 ? v0 : (i == 1 ? v1 : v2); }
  friend constexpr bool operator==(const Triangle&, const Triangle&) = default;
};

template <class U, class T>
constexpr Triangle<U> convert(const Triangle<T>& t) {
  return {convert<U>(t.v0), convert<U>(t.v1), convert<U>(t.v2)};
}

}  // namespace rayrobust::geom
