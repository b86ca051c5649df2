// Variants from outside the families' lists (kernels/<family>_variants.hpp), added at run
// time before the first campaign, by a translation unit's static initialiser: the mutants
// of tests/mutation/ are built so. One list per variant type, which every family of that
// type reads, each taking the entries named after it (FamilyImpl). Empty in the rayrobust
// binary. Not part of the kernels' own headers, which the FMA build includes in a
// namespace of its own (fma/fma_kernels.cpp).
#pragma once

#include <span>
#include <vector>

namespace rayrobust::kernels {

template <class VariantT>
std::vector<VariantT>& extra_variants() {
  static std::vector<VariantT> list;
  return list;
}
template <class VariantT>
struct AddVariants {
  explicit AddVariants(std::span<const VariantT> vs) {
    extra_variants<VariantT>().insert(extra_variants<VariantT>().end(), vs.begin(), vs.end());
  }
};

}  // namespace rayrobust::kernels
