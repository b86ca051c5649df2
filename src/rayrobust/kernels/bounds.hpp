// What an epsilon policy asks of a kernel, in the kernel's own terms: the smallest t
// a hit may have, how far outside its edges (in barycentric units, or the analogue of
// the family, defined beside each kernel) a hit is still accepted, and whether slab
// tests compare conservatively. The default is the exact contract: t > 0, closed
// primitive, no tolerance, exact comparisons; with it every kernel takes the code path
// and gives the results it has without Bounds, bit for bit. Policies
// (src/rayrobust/policy) choose the values; kernels only obey them, so a renderer can
// use them without the policy layer.
#pragma once

#include "rayrobust/fp/fp.hpp"

namespace rayrobust::kernels {

template <class T>
struct Bounds {
  T t_min = T(0);  // a hit needs t > t_min
  T edge = T(0);   // a hit may lie up to `edge` outside the primitive's edges
  // Slab tests (the polyhedron's and the cylinder's) scale the far parameter by
  // 1 + 2 gamma(3) before comparing it with the near one (T. Ize, "Robust BVH Ray
  // Traversal", JCGT 2(2), 2013); the reported t is not scaled.
  bool conservative = false;
};

// The factor the far parameter of a slab test is multiplied by: 1, or Ize's
// 1 + 2 gamma(3). His argument: a box's slab parameter (b - o) * (1 / d) carries three
// roundings, so near and far each err by at most gamma(3) relatively, and the scaled
// far parameter is at least the exact near one whenever the exact far one is (for far
// >= 0; a negative far is rejected as behind the ray before it is scaled).
template <fp::Scalar T>
constexpr T ize_factor() {
  return T(1) + T(2) * fp::gamma<T>(3);
}
template <fp::Scalar T>
constexpr T far_scale(const Bounds<T>& bounds) {
  return bounds.conservative ? ize_factor<T>() : T(1);
}

}  // namespace rayrobust::kernels
