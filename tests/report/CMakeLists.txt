# The HTML report in headless Chromium (skipped, exit 77, where Chromium or matplotlib is absent).
add_test(NAME report_html
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/html_test.sh $<TARGET_FILE:rayrobust>
                 ${PROJECT_SOURCE_DIR}/tests/data/small_results.json ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(report_html PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
