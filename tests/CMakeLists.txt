find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
include(GoogleTest)

# rayrobust_add_test(NAME SOURCES... [LIBS ...] [RC_PARAMS "max_success=N"]): one
# GoogleTest executable, its tests discovered into ctest; RC_PARAMS sets RapidCheck's
# parameters for its properties. tests/ mirrors src/ and oracle/ file for file.
function(rayrobust_add_test name)
  cmake_parse_arguments(ARG "" "RC_PARAMS" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} rapidcheck_gtest rapidcheck GTest::gtest
                        GTest::gtest_main rayrobust::warnings rayrobust::kernels)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  set(env "")
  if(ARG_RC_PARAMS)
    set(env ENVIRONMENT "RC_PARAMS=${ARG_RC_PARAMS}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ${env})
endfunction()

add_subdirectory(fp)
add_subdirectory(fma)
add_subdirectory(kernels)
add_subdirectory(accel)
add_subdirectory(oracle)
add_subdirectory(policy)
add_subdirectory(verify)
add_subdirectory(cli)
add_subdirectory(report)
add_subdirectory(mutation)
add_subdirectory(plugin)
add_subdirectory(dist)

# The tracked C++ sources match .clang-format (the habit CI enforces).
add_test(NAME format COMMAND ${PROJECT_SOURCE_DIR}/.ci/format-check)
add_subdirectory(examples)
add_subdirectory(fuzz)
