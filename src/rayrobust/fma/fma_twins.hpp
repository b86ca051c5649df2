// The FMA twins: for each correct variant `family.name`, the variant `family.name@fma`,
// the same kernel from the FMA build (fma_kernels.cpp: -ffp-contract=fast -mfma), with
// the same claims and the build tag "fma". The twins are ordinary Variant entries whose
// kernels are ordinary function pointers of the family's KernelPtr types: each forwards
// its arguments, as bytes, to the FMA-built kernel. The adapter is generic over the
// kernel's signature, so a family with more arguments needs nothing here.
//
// They may run only where available(): the build has them (RAYROBUST_FMA_VARIANTS) and
// the CPU executes FMA instructions. Families offer them only then; a twin called anyway
// throws instead of running an illegal instruction.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "rayrobust/fma/erased_kernel.hpp"
#include "rayrobust/fp/fp.hpp"
#include "rayrobust/kernels/variant.hpp"

namespace rayrobust::fma {

inline constexpr std::string_view build_tag = "fma";
inline constexpr std::string_view name_suffix = "@fma";

// True when this binary holds the FMA build of the kernels.
bool built();
// True when the CPU executes FMA (and AVX) instructions and the OS saves their registers,
// as __builtin_cpu_supports("fma") reports; false when the environment variable
// RAYROBUST_NO_FMA is set to anything but "" or "0" (to try the refusal on any machine).
bool cpu_has_fma();
// built() && cpu_has_fma(): the twins may run.
bool available();
// Why the twins cannot run here, in one sentence; empty when available().
std::string unavailable_reason();

// The FMA-built kernel of the plain variant `name` in `scalar`, after checking that it may
// run here and that its layout is `layout`; throws std::runtime_error otherwise.
const ErasedKernel& resolve(std::string_view name, std::string_view scalar,
                            std::span<const std::size_t> layout);

// Twin<Kernel>::call<list, I, T>, the twin of list[I] in scalar T: a function of exactly
// the plain kernel's type, Kernel.
template <class Kernel>
struct Twin;

template <class R, class... Args>
struct Twin<R (*)(Args...)> {
  template <auto& list, std::size_t I, class T>
  static R call(Args... args) {
    static const ErasedKernel& kernel =
        resolve(list[I].name, fp::scalar_name<T>, layout_of<R, std::remove_cvref_t<Args>...>);
    const void* const arguments[] = {std::addressof(args)...};
    R result;
    kernel.call(&result, arguments);
    return result;
  }
};

template <auto& list, std::size_t I, class T>
inline constexpr auto twin_kernel =
    &Twin<decltype(list[I].template kernel<T>())>::template call<list, I, T>;

// `family.name@fma`, stored for the program's lifetime.
template <auto& list, std::size_t I>
inline constexpr auto twin_name = [] {
  std::array<char, list[I].name.size() + name_suffix.size()> name{};
  std::ranges::copy(name_suffix, std::ranges::copy(list[I].name, name.begin()).out);
  return name;
}();

// The twins of a family's list of correct variants, in its order.
template <auto& list>
inline constexpr auto twins = []<std::size_t... I>(std::index_sequence<I...>) {
  using V = std::remove_cvref_t<decltype(list[0])>;
  return std::array<V, sizeof...(I)>{
      V{.name = std::string_view(twin_name<list, I>.data(), twin_name<list, I>.size()),
        .kernel_float = twin_kernel<list, I, float>,
        .kernel_double = twin_kernel<list, I, double>,
        .claims = list[I].claims,
        .build = build_tag}...};
}
(std::make_index_sequence<std::size(list)>{});

}  // namespace rayrobust::fma
