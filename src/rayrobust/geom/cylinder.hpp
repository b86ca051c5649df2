#pragma once

#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::geom {

// The closed solid finite cylinder with caps: the points x with
//   0 <= (x - base).axis <= axis.axis            (the slab between the two cap planes)
//   |(x - base) x axis|^2 <= radius^2 axis.axis  (the infinite solid cylinder)
// The caps are the discs of the given radius centred at `base` and `base + axis`, so
// the axis need not be unit length: it is the cylinder's height vector. Giving the base
// and the axis (rather than the two cap centres) means the slab is read exactly as
// given, with no rounding of b - a.
template <class T>
struct Cylinder {
  Vec3<T> base, axis;
  T radius{};
};

template <class U, class T>
constexpr Cylinder<U> convert(const Cylinder<T>& c) {
  return {convert<U>(c.base), convert<U>(c.axis), static_cast<U>(c.radius)};
}

}  // namespace rayrobust::geom
