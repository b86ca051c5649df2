// The ray-convex polyhedron variants (see registry.hpp).
#pragma once

#include "rayrobust/kernels/convex.hpp"
#include "rayrobust/kernels/convex_wrong.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

template <class T>
using ConvexKernel = ConvexHit<T> (*)(const geom::Ray<T>&, const geom::ConvexPolyhedron<T>&);
using ConvexVariant = Variant<ConvexKernel>;
template <class T>
using ConvexBoundedKernel = ConvexHit<T> (*)(const geom::Ray<T>&, const geom::ConvexPolyhedron<T>&,
                                             const Bounds<T>&);

inline constexpr ConvexVariant convex_variants[] = {
    {"convex.kay_kajiya", RAYROBUST_BOTH(convex_kay_kajiya), convex_kay_kajiya_claims},
};

// The same kernel taking Bounds (t_min, edge tolerance, conservative slabs): what
// epsilon policies run. The wrong variants have no bounded form.
inline constexpr Variant<ConvexBoundedKernel> convex_bounded_variants[] = {
    {"convex.kay_kajiya", RAYROBUST_BOTH(convex_kay_kajiya), {}},
};

inline constexpr ConvexVariant convex_wrong_variants[] = {
    {"convex.wrong.seed_printed", RAYROBUST_BOTH(wrong::convex_seed_printed),
     convex_kay_kajiya_claims, "convex.kay_kajiya",
     "the back-face test as printed (alpha > bmin inside alpha < bmin)", "generic_decisions"},
    {"convex.wrong.parallel_as_front", RAYROBUST_BOTH(wrong::convex_parallel_as_front),
     convex_kay_kajiya_claims, "convex.kay_kajiya",
     "s <= 0 taken as a front face: parallel faces divide by zero", "parallel_decisions"},
    {"convex.wrong.outside_only", RAYROBUST_BOTH(wrong::convex_outside_only),
     convex_kay_kajiya_claims, "convex.kay_kajiya",
     "only the entering alpha: a ray starting inside misses", "inside_origin"},
};

}  // namespace rayrobust::kernels
