# The header-only layers: fp, geom, kernels. They depend on nothing but the
# standard library, so a renderer can copy or include them as they are.
add_library(rayrobust_kernels INTERFACE)
add_library(rayrobust::kernels ALIAS rayrobust_kernels)
target_include_directories(rayrobust_kernels INTERFACE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(rayrobust_kernels INTERFACE rayrobust::fp_model)
