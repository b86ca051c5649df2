// What the kernels of every family return, and the one rule they all apply to it.
#pragma once

#include <cmath>
#include <limits>

namespace rayrobust::kernels {

// The answer of a kernel whose hit is its parameter alone (sphere, plane, quadric, box).
// Families that report more (barycentrics, a face, a part) have hit types of their own,
// with the same `hit` and `t`.
template <class T>
struct ParameterHit {
  bool hit = false;
  T t{};
};

// +infinity in T: a scalar, or a type that names its scalar (error_bound::Running, which
// is exact there).
template <class T>
constexpr T infinity() {
  if constexpr (requires { typename T::scalar; }) {
    return T(std::numeric_limits<typename T::scalar>::infinity());
  } else {
    return std::numeric_limits<T>::infinity();
  }
}

// a, which a comparison chose over b as the larger or the smaller of the two: a itself. A
// kernel that keeps the largest (or smallest) of several values by comparing them says so
// with it, so that its evaluation on error_bound::Running (kernels/running_error.hpp) bounds
// the kept value against the exact largest one, whichever candidate that is.
template <class T>
constexpr T chosen_over(const T& a, const T&) {
  return a;
}

// Finite input can still overflow: a direction so short that t exceeds the largest T,
// coordinates whose squares or products do, 0 / 0 in a degenerate case. A hit whose t is
// not finite cannot be used by a renderer, so every kernel reports it as a miss. This is
// what makes the finite_output claim true. A family whose hit carries more floating-point
// fields overloads it to test them too (kernels/triangle.hpp).
template <class Hit>
constexpr Hit finite_or_miss(const Hit& h) {
  using std::isfinite;
  if (!isfinite(h.t)) return {};
  return h;
}

}  // namespace rayrobust::kernels
