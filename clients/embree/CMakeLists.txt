# The Embree 3 plugin (embree_plugin.cpp): embree_plugin.so, with the scene kernels unless
# RAYROBUST_EMBREE_SCENE_KERNELS is OFF; embree_plugin_noscene.so, always without them, for a
# rayrobust that refuses scene kernels (those before it ran them); and embree_scene_test
# (scene_test.cpp), which loads both and checks the kernels, the scene ones included.
# Standalone (cmake -S clients/embree -B DIR) or from the top level (add_subdirectory).
cmake_minimum_required(VERSION 3.16)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(rayrobust_embree_plugin LANGUAGES CXX)
  set(_rayrobust_embree_standalone ON)
  find_package(embree 3 REQUIRED)
else()
  set(_rayrobust_embree_standalone OFF)
  # From the top level the plugin is optional: a machine without Embree builds the rest.
  find_package(embree 3 QUIET)
  if(NOT embree_FOUND)
    message(STATUS "Embree 3 not found: clients/embree (embree_plugin) not built")
    return()
  endif()
endif()
find_package(Threads REQUIRED)

option(RAYROBUST_EMBREE_SCENE_KERNELS "embree_plugin.so offers the scene kernels (mesh, mesh_robust)"
       ON)

# The Debian package's version beside the headers' (RTC_VERSION_STRING): the same 3.13.5 can
# carry different Debian patches. Read at configure time; the package's file list is a
# configure dependency, so an upgrade of the package reconfigures.
execute_process(
  COMMAND dpkg-query -W -f=\${Version} libembree-dev
  OUTPUT_VARIABLE RAYROBUST_EMBREE_DEBIAN_VERSION
  RESULT_VARIABLE _rayrobust_embree_dpkg
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT _rayrobust_embree_dpkg EQUAL 0 OR RAYROBUST_EMBREE_DEBIAN_VERSION STREQUAL "")
  set(RAYROBUST_EMBREE_DEBIAN_VERSION "unknown")
endif()
file(GLOB _rayrobust_embree_dpkg_list /var/lib/dpkg/info/libembree-dev*.list)
if(_rayrobust_embree_dpkg_list)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_rayrobust_embree_dpkg_list})
endif()

# One plugin module. rayrobust's floating-point model for code it judges (no contraction into
# FMA, no fast-math; cmake/FloatingPointModel.cmake): the adapter computes 1 - u - v and the
# subdivision kernels' basis change (bspline_from_bezier.hpp), whose rounding is judged with
# Embree's; only the entry point is exported.
function(rayrobust_embree_plugin name scene_kernels)
  add_library(${name} MODULE embree_plugin.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../include)
  target_compile_definitions(
    ${name} PRIVATE RAYROBUST_EMBREE_SCENE_KERNELS=${scene_kernels}
                    RAYROBUST_EMBREE_DEBIAN_VERSION="${RAYROBUST_EMBREE_DEBIAN_VERSION}")
  target_compile_features(${name} PRIVATE cxx_std_20)
  target_compile_options(${name} PRIVATE -ffp-contract=off -fno-fast-math -Wall -Wextra -Wpedantic)
  target_link_libraries(${name} PRIVATE embree)
  if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
    target_link_options(${name} PRIVATE -Wl,--no-undefined)  # a missing symbol fails the link
  endif()
  set_target_properties(${name} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                                           VISIBILITY_INLINES_HIDDEN ON)
endfunction()
if(RAYROBUST_EMBREE_SCENE_KERNELS)
  rayrobust_embree_plugin(embree_plugin 1)
else()
  rayrobust_embree_plugin(embree_plugin 0)
endif()
rayrobust_embree_plugin(embree_plugin_noscene 0)

# The test driver dlopens the modules as rayrobust does, so it needs no Embree of its own.
add_executable(embree_scene_test scene_test.cpp)
target_include_directories(embree_scene_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../include)
target_compile_features(embree_scene_test PRIVATE cxx_std_20)
target_compile_options(embree_scene_test PRIVATE -ffp-contract=off -fno-fast-math -Wall -Wextra
                                                 -Wpedantic)
target_link_libraries(embree_scene_test PRIVATE ${CMAKE_DL_LIBS} Threads::Threads)
add_dependencies(embree_scene_test embree_plugin embree_plugin_noscene)
# add_test takes effect only where testing is enabled: in a top level that enabled it, or here
# when standalone (ctest in the build directory).
if(_rayrobust_embree_standalone)
  enable_testing()
endif()
set(_rayrobust_embree_test_args $<TARGET_FILE:embree_plugin> $<TARGET_FILE:embree_plugin_noscene>)
if(NOT RAYROBUST_EMBREE_SCENE_KERNELS)
  list(APPEND _rayrobust_embree_test_args noscene)
endif()
add_test(NAME embree_scene_test COMMAND embree_scene_test ${_rayrobust_embree_test_args})
