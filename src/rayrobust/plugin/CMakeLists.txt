# Plugins: kernels from outside the source tree through the C ABI of
# include/rayrobust/plugin.h (plugin.hpp).
add_library(rayrobust_plugin STATIC plugin.cpp)
target_include_directories(rayrobust_plugin PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rayrobust_plugin PUBLIC rayrobust_verify PRIVATE ${CMAKE_DL_LIBS} rayrobust::warnings)
