// The one list of kernel variants, named `family.variant`, family by family. The
// CLI, campaigns, fuzz targets, tests and the report all read these lists, so a
// variant is added in one line of its family's kernels/<family>_variants.hpp.
// Deliberately wrong variants sit in lists of their own: they never enter the
// default campaign, and each names the claim the verifier must find broken.
// Every correct variant also has an FMA twin, `family.name@fma`: the same kernel from a
// second build with contraction and FMA instructions (src/rayrobust/fma/), offered by the
// families when the CPU has FMA and run only when asked for. A family added here is also
// added to the table in src/rayrobust/fma/fma_kernels.cpp.
#pragma once

#include "rayrobust/kernels/sphere_variants.hpp"
#include "rayrobust/kernels/triangle_variants.hpp"
#include "rayrobust/kernels/plane_variants.hpp"
#include "rayrobust/kernels/convex_variants.hpp"
#include "rayrobust/kernels/quadric_variants.hpp"
#include "rayrobust/kernels/cylinder_variants.hpp"
#include "rayrobust/kernels/aabb_variants.hpp"
