# The floating-point model every kernel is compiled under, stated once.
# - no contraction of a*b+c into FMA: results must not depend on the compiler's choice;
# - no fast-math: IEEE semantics for NaN, infinities, signed zero and subnormals;
# - SSE2 arithmetic (the x86-64 default), never x87 extended precision.
add_library(rayrobust_fp_model INTERFACE)
add_library(rayrobust::fp_model ALIAS rayrobust_fp_model)
set(RAYROBUST_FP_FLAGS -ffp-contract=off -fno-fast-math)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|i.86")
  list(APPEND RAYROBUST_FP_FLAGS -mfpmath=sse -msse2)
endif()
target_compile_options(rayrobust_fp_model INTERFACE ${RAYROBUST_FP_FLAGS})
list(JOIN RAYROBUST_FP_FLAGS " " RAYROBUST_FP_FLAGS_STRING)

# The FMA build (issue 4): every kernel compiled a second time, in one translation unit
# (src/rayrobust/fma/fma_kernels.cpp), under the same model with contraction on and FMA
# instructions, as a renderer built with -ffp-contract=fast -mfma would run them; the
# results appear as the variants `<name>@fma`. x86-64 only. GCC contracts only when it
# optimises at -O2 or more (at -O0 and -O1 no FMA is formed), so that unit is always
# compiled at -O2, whatever the build type.
# -ffp-contract=fast comes after -fno-fast-math, which clang reads as -ffp-contract=on.
set(RAYROBUST_FMA_FP_FLAGS ${RAYROBUST_FP_FLAGS})
list(REMOVE_ITEM RAYROBUST_FMA_FP_FLAGS -ffp-contract=off)
list(APPEND RAYROBUST_FMA_FP_FLAGS -ffp-contract=fast -mfma -O2)
set(_rayrobust_fma_supported OFF)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-mfma RAYROBUST_COMPILER_HAS_MFMA)
  if(RAYROBUST_COMPILER_HAS_MFMA)
    set(_rayrobust_fma_supported ON)
  endif()
endif()
option(RAYROBUST_FMA_VARIANTS "Also build every kernel with -ffp-contract=fast -mfma (the @fma variants)"
       ${_rayrobust_fma_supported})
if(RAYROBUST_FMA_VARIANTS AND NOT _rayrobust_fma_supported)
  message(WARNING "RAYROBUST_FMA_VARIANTS needs x86-64 and a compiler that takes -mfma: "
                  "the @fma variants are left out of this build")
  set(RAYROBUST_FMA_VARIANTS OFF)
endif()
if(RAYROBUST_FMA_VARIANTS)
  list(JOIN RAYROBUST_FMA_FP_FLAGS " " RAYROBUST_FMA_FP_FLAGS_STRING)
else()
  set(RAYROBUST_FMA_FP_FLAGS_STRING "")
endif()
