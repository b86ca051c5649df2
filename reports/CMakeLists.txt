# `cmake --build --preset report` (the README's first command): run the default
# campaign and write reports/out/results.json and reports/out/report.md.
set(RAYROBUST_REPORT_DIR ${PROJECT_SOURCE_DIR}/reports/out)
add_custom_target(default_report
  COMMAND $<TARGET_FILE:rayrobust> run -o ${RAYROBUST_REPORT_DIR}
  COMMAND $<TARGET_FILE:rayrobust> report ${RAYROBUST_REPORT_DIR}
  DEPENDS rayrobust
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  USES_TERMINAL
  COMMENT "Running the default campaign")
