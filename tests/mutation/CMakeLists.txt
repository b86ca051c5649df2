# Mutation testing (issue 11): the CLI with the mutants that tests/mutation/mutate.py
# generates linked in beside the real kernels (kernels::extra_variants). Built only when
# mutate.py asks for it; until then each family's file holds no mutant.
set(mutants_dir ${CMAKE_BINARY_DIR}/mutation)
set(mutant_sources "")
foreach(f ${RAYROBUST_FAMILIES})
  set(file ${mutants_dir}/${f}_mutants.cpp)
  if(NOT EXISTS ${file})
    file(WRITE ${file} "// No mutants yet: tests/mutation/mutate.py writes them here.\n")
  endif()
  list(APPEND mutant_sources ${file})
endforeach()
add_executable(rayrobust-mutants EXCLUDE_FROM_ALL ${mutant_sources})
target_link_libraries(rayrobust-mutants PRIVATE rayrobust_cli)
target_include_directories(rayrobust-mutants PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# A sample within the test suite's budget: a few mutants per family, a small campaign. It
# fails if the harness does (a kernel it cannot read, a build whose errors point at no
# mutant, a campaign that fails) or if a family's sample kills nothing. The full run is
# one command (README, "Mutation testing"). Serial: it builds in this build tree.
add_test(NAME mutation_sample
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mutate.py --build ${CMAKE_BINARY_DIR}
                 --sample 8 --cases 300 --check --out ${CMAKE_BINARY_DIR}/mutation_sample)
set_tests_properties(mutation_sample PROPERTIES TIMEOUT 1500 RUN_SERIAL TRUE)
