# Fuzz targets. Each target builds two ways:
#  - <name>_replay (any compiler): a small main that feeds the committed corpus to the
#    target; ctest runs it on every test run;
#  - <name> (the `fuzz` preset, clang-14 with -fsanitize=fuzzer): the real libFuzzer
#    binary, e.g. build/fuzz/fuzz/triangle_fuzz -max_total_time=600 fuzz/corpus/triangle
function(rayrobust_fuzz_target name corpus)
  add_library(${name}_body OBJECT ${name}.cpp)
  target_include_directories(${name}_body PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name}_body PRIVATE rayrobust_verify rayrobust_oracle_mp rayrobust::warnings)
  if(RAYROBUST_LIBFUZZER)
    add_executable(${name} $<TARGET_OBJECTS:${name}_body>)
    target_link_libraries(${name} PRIVATE rayrobust_verify rayrobust_oracle_mp)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endif()
  add_executable(${name}_replay replay_main.cpp $<TARGET_OBJECTS:${name}_body>)
  target_include_directories(${name}_replay PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name}_replay PRIVATE rayrobust_verify rayrobust_oracle_mp rayrobust::warnings)
  if(RAYROBUST_TESTS)
    add_test(NAME fuzz_corpus_${name}
             COMMAND ${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
    set_tests_properties(fuzz_corpus_${name} PROPERTIES TIMEOUT 300)
  endif()
endfunction()

# One target per family (cmake/Families.cmake), replaying fuzz/corpus/<family>/.
foreach(f ${RAYROBUST_FAMILIES})
  rayrobust_fuzz_target(${f}_fuzz ${f})
endforeach()

# The readers of user input themselves (case files and results files): JSON bytes in.
rayrobust_fuzz_target(readers_fuzz readers)
target_link_libraries(readers_fuzz_body PRIVATE rayrobust_report PkgConfig::MPFR)
target_link_libraries(readers_fuzz_replay PRIVATE rayrobust_report PkgConfig::MPFR)
if(RAYROBUST_LIBFUZZER)
  target_link_libraries(readers_fuzz PRIVATE rayrobust_report PkgConfig::MPFR)
endif()
