#pragma once

#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::geom {

// The ray {origin + t * direction : t > 0}. The direction need not be unit
// length; nothing downstream assumes it is.
template <class T>
struct Ray {
  Vec3<T> origin, direction;
  friend constexpr bool operator==(const Ray&, const Ray&) = default;
};

template <class U, class T>
constexpr Ray<U> convert(const Ray<T>& r) {
  return {convert<U>(r.origin), convert<U>(r.direction)};
}

}  // namespace rayrobust::geom
