#include "rayrobust/fma/fma_twins.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace rayrobust::fma {

namespace {

bool fma_refused_by_environment() {
  const char* value = std::getenv("RAYROBUST_NO_FMA");
  return value && *value && std::string_view(value) != "0";
}

}  // namespace

bool built() { return !erased_variants.empty(); }

bool cpu_has_fma() {
  static const bool has = [] {
    if (fma_refused_by_environment()) return false;
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    // libgcc and compiler-rt report FMA only when the OS also saves the AVX registers.
    return __builtin_cpu_supports("fma") != 0;
#else
    return false;
#endif
  }();
  return has;
}

bool available() { return built() && cpu_has_fma(); }

std::string unavailable_reason() {
  if (!built())
    return "this build has no FMA variants (RAYROBUST_FMA_VARIANTS is off: not x86-64, or the "
           "compiler lacks -mfma)";
  if (!cpu_has_fma())
    return fma_refused_by_environment()
               ? "the FMA variants are refused here: RAYROBUST_NO_FMA is set"
               : "the FMA variants need a CPU with FMA instructions, and this one has none";
  return {};
}

const ErasedKernel& resolve(std::string_view name, std::string_view scalar,
                            std::span<const std::size_t> layout) {
  if (!available()) throw std::runtime_error(unavailable_reason());
  const auto v = std::find_if(erased_variants.begin(), erased_variants.end(),
                              [&](const ErasedVariant& e) { return e.name == name; });
  if (v == erased_variants.end())
    throw std::runtime_error("the FMA build has no variant " + std::string(name));
  const ErasedKernel& kernel = scalar == "float" ? v->kernel_float : v->kernel_double;
  if (!std::ranges::equal(kernel.layout, layout))
    throw std::runtime_error("the FMA build of " + std::string(name) + " (" + std::string(scalar) +
                             ") has another layout of arguments or result");
  return kernel;
}

}  // namespace rayrobust::fma
