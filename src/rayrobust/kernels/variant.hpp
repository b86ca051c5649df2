// Variants: a kernel of some family for float and double, with its claims; and the
// family-neutral view of one. Each family lists its variants in
// kernels/<family>_variants.hpp; registry.hpp includes them all.
#pragma once

#include <span>
#include <string_view>
#include <type_traits>

#include "rayrobust/kernels/claim.hpp"

namespace rayrobust::kernels {

// What every variant states about itself, whatever its family.
struct VariantInfo {
  std::string_view name;
  std::span<const Claim> claims;
  // For deliberately wrong variants: the correct variant it imitates, its
  // defect, and the claim (of the imitated variant) the verifier must find broken.
  std::string_view imitates{};
  std::string_view defect{};
  std::string_view breaks{};
  // The build the kernels come from: "" for the normal one (the kernels' floating-point
  // model, cmake/FloatingPointModel.cmake), "fma" for the FMA build (`name` ends in "@fma").
  std::string_view build{};

  constexpr bool deliberately_wrong() const { return !imitates.empty(); }
  constexpr std::string_view family() const { return name.substr(0, name.find('.')); }
};

// A variant of one family: its kernel for float and for double, and its info.
template <template <class> class KernelPtr>
struct Variant {
  std::string_view name;
  KernelPtr<float> kernel_float;
  KernelPtr<double> kernel_double;
  std::span<const Claim> claims;
  std::string_view imitates{};
  std::string_view defect{};
  std::string_view breaks{};
  std::string_view build{};  // as in VariantInfo

  template <class T>
  constexpr KernelPtr<T> kernel() const {
    if constexpr (std::is_same_v<T, float>) {
      return kernel_float;
    } else {
      return kernel_double;
    }
  }
  constexpr bool deliberately_wrong() const { return !imitates.empty(); }
  constexpr VariantInfo info() const { return {name, claims, imitates, defect, breaks, build}; }
};

}  // namespace rayrobust::kernels

// &f<float>, &f<double>: the two instantiations a Variant holds.
#define RAYROBUST_BOTH(f) &f<float>, &f<double>
