// What an epsilon policy asks of a kernel, in the kernel's own terms: the smallest t
// a hit may have, and how far outside its edges (in barycentric units, or the
// analogue of the family) a hit is still accepted. The default is the exact contract:
// t > 0, closed primitive, no tolerance. Policies (src/rayrobust/policy) choose the
// values; kernels only obey them, so a renderer can use them without the policy layer.
#pragma once

namespace rayrobust::kernels {

template <class T>
struct Bounds {
  T t_min = T(0);  // a hit needs t > t_min
  T edge = T(0);   // a hit may lie up to `edge` outside the primitive's edges
};

}  // namespace rayrobust::kernels
