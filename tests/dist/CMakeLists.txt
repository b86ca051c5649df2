# dist/slurm on a real single-node Slurm cluster the test starts itself (issue 16); skipped
# (exit 77, with the reason) where slurm-wlm and munge are missing or the cluster cannot start.
add_test(NAME slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:rayrobust>
                                 ${CMAKE_CURRENT_BINARY_DIR}/slurm ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
