#pragma once

#include <cstddef>

#include "rayrobust/geom/vec3.hpp"

namespace rayrobust::geom {

// The quadric surface {x : f(x) = 0} (a closed set), with
//   f(x, y, z) = A x^2 + B y^2 + C z^2 + D xy + E xz + F yz + G x + H y + J z + K
// (the seed's slide 24; the letter I is skipped as there). Any ten coefficients are
// allowed: ellipsoids, hyperboloids, cones, paraboloids, cylinders, planes (A..F = 0),
// and degenerate ones (f constant, or f vanishing on a whole line).
template <class T>
struct Quadric {
  T A{}, B{}, C{}, D{}, E{}, F{}, G{}, H{}, J{}, K{};

  static constexpr std::size_t size = 10;
  // The coefficients in the order A, B, C, D, E, F, G, H, J, K.
  constexpr T& operator[](std::size_t i) { return at(*this, i); }
  constexpr const T& operator[](std::size_t i) const { return at(*this, i); }
  friend bool operator==(const Quadric&, const Quadric&) = default;

 private:
  template <class Self>
  static constexpr auto& at(Self& q, std::size_t i) {
    switch (i) {
      case 0: return q.A;
      case 1: return q.B;
      case 2: return q.C;
      case 3: return q.D;
      case 4: return q.E;
      case 5: return q.F;
      case 6: return q.G;
      case 7: return q.H;
      case 8: return q.J;
      default: return q.K;
    }
  }
};

template <class U, class T>
constexpr Quadric<U> convert(const Quadric<T>& q) {
  Quadric<U> out;
  for (std::size_t i = 0; i < Quadric<T>::size; ++i) out[i] = static_cast<U>(q[i]);
  return out;
}

}  // namespace rayrobust::geom
