# The command line, end to end: one bash script of "ok - ..." / "not ok - ..." checks
# (usage errors, nothing half-written, determinism, replay, report).
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:rayrobust>
                               ${CMAKE_CURRENT_BINARY_DIR}/work)
# About 70 s in the default build; under the asan preset it passed 600 s on a loaded
# machine once the triangle family had its two scaled classes (oracle in double at extreme
# exponents) and directions 2^-40 .. 2^40. A time limit, not a bound of any check.
set_tests_properties(cli PROPERTIES TIMEOUT 1500)
# The bad-input corpus (issue 10): flags, case files and results files that must be
# refused with a message naming the problem, concurrent runs into one -o, output that is
# whole or absent.
add_test(NAME cli_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_test.sh
                                         $<TARGET_FILE:rayrobust> ${CMAKE_CURRENT_BINARY_DIR}/bad_input)
set_tests_properties(cli_bad_input PROPERTIES TIMEOUT 300)
# Resume after kill -9 at several points, and after SIGINT (issue 10).
add_test(NAME cli_resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resume_test.sh
                                      $<TARGET_FILE:rayrobust> ${CMAKE_CURRENT_BINARY_DIR}/resume)
set_tests_properties(cli_resume PROPERTIES TIMEOUT 300)
# Shards and merge (issue 16): sharded-then-merged equals unsharded for N = 1, 2, 7, 64;
# merge refuses shards that do not belong together.
add_test(NAME cli_shards COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shard_test.sh $<TARGET_FILE:rayrobust>
                                      ${CMAKE_CURRENT_BINARY_DIR}/shards)
set_tests_properties(cli_shards PROPERTIES TIMEOUT 600)
