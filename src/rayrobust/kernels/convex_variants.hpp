// The ray-convex polyhedron variants (see registry.hpp).
#pragma once

#include "rayrobust/kernels/convex.hpp"
#include "rayrobust/kernels/convex_wrong.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::kernels {

using ConvexKernels = KernelTypes<ConvexHit, geom::ConvexPolyhedron>;
template <class T>
using ConvexKernel = ConvexKernels::Plain<T>;
using ConvexVariant = Variant<ConvexKernels::Plain, ConvexKernels::Bounded>;

inline constexpr ConvexVariant convex_variants[] = {
    {"convex.kay_kajiya", RAYROBUST_KERNEL(convex_kay_kajiya), convex_kay_kajiya_claims},
};

inline constexpr ConvexVariant convex_wrong_variants[] = {
    {"convex.wrong.seed_printed", RAYROBUST_PLAIN(wrong::convex_seed_printed),
     convex_kay_kajiya_claims, "convex.kay_kajiya",
     "the back-face test as printed (alpha > bmin inside alpha < bmin)", "generic_decisions"},
    {"convex.wrong.parallel_as_front", RAYROBUST_PLAIN(wrong::convex_parallel_as_front),
     convex_kay_kajiya_claims, "convex.kay_kajiya",
     "s <= 0 taken as a front face: parallel faces divide by zero", "parallel_decisions"},
    {"convex.wrong.outside_only", RAYROBUST_PLAIN(wrong::convex_outside_only),
     convex_kay_kajiya_claims, "convex.kay_kajiya",
     "only the entering alpha: a ray starting inside misses", "inside_origin"},
};

}  // namespace rayrobust::kernels
