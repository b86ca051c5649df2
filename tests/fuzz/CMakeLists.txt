# The OSS-Fuzz build (.clusterfuzzlite/build.sh) in OSS-Fuzz's environment with clang-14,
# then each target it produced run for 5 s from its seed corpus (oss_fuzz_build_test.sh).
# Skipped when clang-14 is absent. Its build takes both cores (PROCESSORS 2).
add_test(NAME oss_fuzz_build
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/oss_fuzz_build_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/oss_fuzz 5)
# Labelled slow: its clang ASan build of every target took 711 s on the 2-core machine (load 5
# to 7), more than the rest of the suite; the test presets leave it out, and
# `ctest --test-dir build/default -L slow` runs it.
set_tests_properties(oss_fuzz_build PROPERTIES TIMEOUT 1500 SKIP_RETURN_CODE 77 PROCESSORS 2
                                               LABELS slow)
