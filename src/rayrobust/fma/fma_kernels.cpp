// The FMA build: every correct variant of the registry compiled a second time, in this
// one translation unit, under RAYROBUST_FMA_FP_FLAGS (-ffp-contract=fast -mfma, at -O2;
// cmake/FloatingPointModel.cmake), and exported as the table `erased_variants`.
//
// Isolation. The kernels are templates, and a template instantiated here under its own
// name would have the mangled name of the plain build's instantiation: the linker would
// keep one of the two copies for the whole program (an ODR violation that silently picks
// a build). So the project's headers are included below inside the namespace
// rayrobust_fma_build, and every kernel, type and claim compiled here has a name of its
// own. The standard headers they use are included first, outside it, so that their
// include guards keep them out of the namespace; a kernel, geom or fp header that needs
// a standard header missing from this list fails to compile here, loudly.
//
// Nothing else is shared. Code compiled with -mfma may use AVX instructions anywhere, so
// no function of this file may run on a CPU without FMA, and none may be one that the
// linker could choose for the rest of the program (a standard library function emitted
// here out of line would be one). The helpers below have internal linkage; the only
// exported symbol is `erased_variants`, constant data (constinit: no dynamic
// initialisation runs at start-up); its kernels are called only once the CPU is known to
// have FMA (fma_twins.cpp). The ctest fma_symbols checks the object file for this.
#include <algorithm>
#include <array>
#include <bit>
#include <climits>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <span>
#include <string_view>
#include <type_traits>
#include <utility>

#include "rayrobust/fma/erased_kernel.hpp"

namespace rayrobust_fma_build {
#include "rayrobust/kernels/registry.hpp"
}  // namespace rayrobust_fma_build

namespace rayrobust_fma_build {
namespace {

namespace kernels = rayrobust_fma_build::rayrobust::kernels;
using ::rayrobust::fma::ErasedKernel;
using ::rayrobust::fma::ErasedVariant;

// Arguments and results cross the boundary as bytes: the types on the two sides are
// distinct but come from the same headers, so their layouts are identical (checked at
// run time against layout_of, computed on both sides).
template <class V>
V load(const void* bytes) {
  V value;
  std::memcpy(&value, bytes, sizeof value);
  return value;
}

template <auto kernel, class Kernel = decltype(kernel)>
struct Erase;

template <auto kernel, class R, class... Args>
struct Erase<kernel, R (*)(Args...)> {
  static_assert(std::is_trivially_copyable_v<R> &&
                    (std::is_trivially_copyable_v<std::remove_cvref_t<Args>> && ...),
                "kernel arguments and results cross the FMA boundary as bytes");

  static void call(void* result, const void* const* arguments) {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      const R r = kernel(load<std::remove_cvref_t<Args>>(arguments[I])...);
      std::memcpy(result, &r, sizeof r);
    }
    (std::index_sequence_for<Args...>{});
  }

  static constexpr ErasedKernel erased{
      &call, ::rayrobust::fma::layout_of<R, std::remove_cvref_t<Args>...>};
};

template <auto& list>
constexpr void append(std::span<ErasedVariant> out, std::size_t& n) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    ((out[n++] = {list[I].name, Erase<list[I].kernel_float>::erased,
                  Erase<list[I].kernel_double>::erased}),
     ...);
  }
  (std::make_index_sequence<std::size(list)>{});
}

// The correct variants of every family (cmake/Families.cmake; the test
// FmaTwins.EveryCorrectVariantHasAnFmaTwinWithItsClaims checks that none is missing).
template <auto&... lists>
constexpr auto erase_all() {
  std::array<ErasedVariant, (std::size(lists) + ...)> out{};
  std::size_t n = 0;
  (append<lists>(out, n), ...);
  return out;
}

constinit const auto table = erase_all<RAYROBUST_CORRECT_VARIANT_LISTS>();

}  // namespace
}  // namespace rayrobust_fma_build

namespace rayrobust::fma {

constinit const std::span<const ErasedVariant> erased_variants{rayrobust_fma_build::table};

}  // namespace rayrobust::fma
