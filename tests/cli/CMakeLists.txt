# The command line, end to end: one bash script of "ok - ..." / "not ok - ..." checks
# (usage errors, nothing half-written, determinism, replay, report).
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:rayrobust>
                               ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(cli PROPERTIES TIMEOUT 300)
