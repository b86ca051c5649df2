# The command line, end to end: one bash script of "ok - ..." / "not ok - ..." checks
# (usage errors, nothing half-written, determinism, replay, report).
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:rayrobust>
                               ${CMAKE_CURRENT_BINARY_DIR}/work)
# 40 s here; about 200 s under the asan preset alone, more beside the other CLI tests.
set_tests_properties(cli PROPERTIES TIMEOUT 600)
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
