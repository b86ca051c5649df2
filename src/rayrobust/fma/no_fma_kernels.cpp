// This build has no FMA build of the kernels (RAYROBUST_FMA_VARIANTS is off: not x86-64,
// or a compiler without -mfma), so it offers no @fma variant.
#include "rayrobust/fma/erased_kernel.hpp"

namespace rayrobust::fma {

constinit const std::span<const ErasedVariant> erased_variants{};

}  // namespace rayrobust::fma
