// The one translation of a policy into what float code obeys: the kernel's Bounds for
// the ray, and, for the policies that move a secondary ray's origin, the moved origin.
// Every family and the secondary-ray driver call these; none translates on its own.
#pragma once

#include "rayrobust/kernels/bounds.hpp"
#include "rayrobust/policy/offset.hpp"
#include "rayrobust/policy/policy.hpp"

namespace rayrobust::policy {

// The Bounds a policy asks of a kernel. `magnitude()` is the case's magnitude (the
// largest |coordinate| of the primitive and the ray's origin, or the family's
// analogue), read only by tmin_rel. Kinds that move origins ask nothing of the kernel.
template <fp::Scalar T, class Magnitude>
kernels::Bounds<T> bounds_for(const Policy& p, Magnitude&& magnitude) {
  kernels::Bounds<T> b;
  switch (p.kind) {
    case Kind::tmin_abs: b.t_min = T(p.param); break;
    case Kind::tmin_rel: b.t_min = T(p.param) * magnitude(); break;
    case Kind::edge_tolerance: b.edge = T(p.param); break;
    case Kind::conservative: b.conservative = true; break;
    default: break;
  }
  return b;
}

// The origin of a secondary ray spawned at `p` (with rounding-error box `err`, pbrt-v4's
// Point3fi) on a surface with normal `n` pointing to the side the ray leaves for, as the
// policy moves it; unchanged for policies that do not offset origins.
template <fp::Scalar T>
geom::Vec3<T> spawn_origin(const Policy& p, const geom::Vec3<T>& origin, const geom::Vec3<T>& err,
                           const geom::Vec3<T>& n) {
  switch (p.kind) {
    case Kind::offset_ulp: return offset_ulp(origin, n, p.param);
    case Kind::offset_error_bound: return offset_error_bound(origin, err, n);
    case Kind::wrong_offset_side: return offset_error_bound(origin, err, -n);
    default: return origin;
  }
}

}  // namespace rayrobust::policy
