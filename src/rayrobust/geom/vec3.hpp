// rayrobust/geom: Vec3<T>, the only vector type, templated on the scalar so that
// float, double, interval and exact instantiations live in one binary.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace rayrobust::geom {

template <class T>
struct Vec3 {
  T x{}, y{}, z{};

  constexpr T& operator[](std::size_t i) { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr const T& operator[](std::size_t i) const { return i == 0 ? x : (i == 1 ? y : z); }

  friend constexpr Vec3 operator+(const Vec3& a, const Vec3& b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
  }
  friend constexpr Vec3 operator-(const Vec3& a, const Vec3& b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
  }
  friend constexpr Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
  friend constexpr Vec3 operator*(const T& s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
  friend bool operator==(const Vec3&, const Vec3&) = default;
};

template <class T>
constexpr T dot(const Vec3<T>& a, const Vec3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

template <class T>
constexpr Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

template <class T>
constexpr Vec3<T> abs(const Vec3<T>& a) {
  using std::abs;
  return {abs(a.x), abs(a.y), abs(a.z)};
}

// Index of the component of largest magnitude (first one on ties).
template <class T>
constexpr std::size_t max_dimension(const Vec3<T>& a) {
  using std::abs;
  const T ax = abs(a.x), ay = abs(a.y), az = abs(a.z);
  return (ax > ay) ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2);
}

template <class T>
constexpr Vec3<T> permute(const Vec3<T>& a, std::size_t i, std::size_t j, std::size_t k) {
  return {a[i], a[j], a[k]};
}

// Widening or narrowing conversion, component by component.
template <class U, class T>
constexpr Vec3<U> convert(const Vec3<T>& a) {
  return {static_cast<U>(a.x), static_cast<U>(a.y), static_cast<U>(a.z)};
}

template <class T>
constexpr bool all_finite(const Vec3<T>& a) {
  using std::isfinite;
  return isfinite(a.x) && isfinite(a.y) && isfinite(a.z);
}

}  // namespace rayrobust::geom
