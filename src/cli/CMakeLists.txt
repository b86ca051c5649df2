# The command line, as objects that the rayrobust binary and the mutants' binary
# (tests/mutation/) both link.
add_library(rayrobust_cli OBJECT main.cpp output.cpp)
target_include_directories(rayrobust_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rayrobust_cli PUBLIC rayrobust_report rayrobust_verify rayrobust_plugin CLI11::CLI11
                      PRIVATE rayrobust::warnings)
# The plotter the report step runs (Debian's interpreter sees Debian's matplotlib).
target_compile_definitions(rayrobust_cli PRIVATE RAYROBUST_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/reports/plot.py"
                           RAYROBUST_PYTHON="/usr/bin/python3")

add_executable(rayrobust)
target_link_libraries(rayrobust PRIVATE rayrobust_cli)
