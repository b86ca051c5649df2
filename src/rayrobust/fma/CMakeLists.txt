# The FMA build of the kernels: the header-only kernels compiled a second time, in
# fma_kernels.cpp alone, under RAYROBUST_FMA_FP_FLAGS (cmake/FloatingPointModel.cmake),
# and offered as the variants `<name>@fma` (fma_twins.hpp). Without RAYROBUST_FMA_VARIANTS
# the table of FMA kernels is empty and no @fma variant exists.
add_library(rayrobust_fma STATIC fma_twins.cpp)
target_link_libraries(rayrobust_fma PUBLIC rayrobust::kernels PRIVATE rayrobust::warnings)
if(RAYROBUST_FMA_VARIANTS)
  # Not linked to rayrobust::kernels, whose -ffp-contract=off it must not get.
  add_library(rayrobust_fma_kernels OBJECT fma_kernels.cpp)
  target_include_directories(rayrobust_fma_kernels PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
  target_compile_options(rayrobust_fma_kernels PRIVATE ${RAYROBUST_FMA_FP_FLAGS})
  target_link_libraries(rayrobust_fma_kernels PRIVATE rayrobust::warnings)
  target_sources(rayrobust_fma PRIVATE $<TARGET_OBJECTS:rayrobust_fma_kernels>)
else()
  target_sources(rayrobust_fma PRIVATE no_fma_kernels.cpp)
endif()
