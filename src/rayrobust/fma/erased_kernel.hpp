// The boundary between the FMA build of the kernels (fma_kernels.cpp, compiled with
// -ffp-contract=fast -mfma) and the rest of the program. Nothing of the kernels' own
// types crosses it: on the FMA side they live in another namespace (see fma_kernels.cpp),
// so a kernel is called through an erased signature, its arguments and result copied as
// bytes between types of identical layout. This header holds declarations and types only:
// code defined here would be compiled on both sides of the boundary under one name.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>

namespace rayrobust::fma {

// A kernel R f(A0, A1, ...) called as call(&result, {&a0, &a1, ...}). `layout` is
// layout_of<R, A0, A1, ...>: each side computes it from its own types, and the two must
// agree.
struct ErasedKernel {
  void (*call)(void* result, const void* const* arguments) = nullptr;
  std::span<const std::size_t> layout;
};

// A registered variant as built by the FMA build: its plain name and both kernels.
struct ErasedVariant {
  std::string_view name;
  ErasedKernel kernel_float, kernel_double;
};

// sizeof and alignof of the result, then sizeof of each argument, then alignof of each.
template <class R, class... A>
inline constexpr std::size_t layout_of[] = {sizeof(R), alignof(R), sizeof(A)..., alignof(A)...};

// Every correct variant of the registry, from the FMA build; empty when the build has none
// (RAYROBUST_FMA_VARIANTS off). Constant data: reading it runs no FMA-built code.
extern const std::span<const ErasedVariant> erased_variants;

}  // namespace rayrobust::fma
