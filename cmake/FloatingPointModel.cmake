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
