# Fuzz targets. Each target builds two ways:
#  - <name>_replay (any compiler): a small main that feeds the committed corpus to the
#    target; ctest runs it on every test run. `<name>_replay --describe DIR NAME` writes
#    the target's libFuzzer dictionary and options (DIR/NAME.dict, DIR/NAME.options);
#  - <name> (RAYROBUST_LIBFUZZER: the `fuzz` preset, or .clusterfuzzlite/build.sh), the
#    real libFuzzer binary, linked with RAYROBUST_FUZZING_ENGINE, e.g.
#    build/fuzz/fuzz/triangle_fuzz -max_total_time=600 fuzz/corpus/triangle; beside it the
#    build writes its <name>.dict and <name>.options, and fuzz_targets.tsv lists every
#    target (name, binary, corpus, dictionary, options) for build.sh and fuzz-all.sh.
set(RAYROBUST_FUZZ_MANIFEST "")
function(rayrobust_fuzz_target name corpus)
  add_library(${name}_body OBJECT ${name}.cpp)
  target_include_directories(${name}_body PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name}_body PRIVATE rayrobust_verify rayrobust_oracle_mp rayrobust::warnings)
  add_executable(${name}_replay replay_main.cpp $<TARGET_OBJECTS:${name}_body>)
  target_include_directories(${name}_replay PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name}_replay PRIVATE rayrobust_verify rayrobust_oracle_mp rayrobust::warnings)
  if(RAYROBUST_LIBFUZZER)
    add_executable(${name} $<TARGET_OBJECTS:${name}_body>)
    target_link_libraries(${name} PRIVATE rayrobust_verify rayrobust_oracle_mp)
    separate_arguments(engine UNIX_COMMAND "${RAYROBUST_FUZZING_ENGINE}")
    target_link_options(${name} PRIVATE ${engine})
    set(out ${CMAKE_CURRENT_BINARY_DIR})
    add_custom_command(OUTPUT ${out}/${name}.dict ${out}/${name}.options
                       COMMAND ${name}_replay --describe ${out} ${name}
                       DEPENDS ${name}_replay VERBATIM
                       COMMENT "Writing ${name}.dict and ${name}.options")
    add_custom_target(${name}_describe ALL DEPENDS ${out}/${name}.dict ${out}/${name}.options)
    add_dependencies(${name} ${name}_describe)
    set(RAYROBUST_FUZZ_MANIFEST
        "${RAYROBUST_FUZZ_MANIFEST}${name}\t$<TARGET_FILE:${name}>\t${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus}\t${out}/${name}.dict\t${out}/${name}.options\n"
        PARENT_SCOPE)
  endif()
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
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fuzz_targets.tsv
       CONTENT "${RAYROBUST_FUZZ_MANIFEST}")
endif()
