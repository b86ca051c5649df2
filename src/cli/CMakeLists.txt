add_executable(rayrobust main.cpp output.cpp)
target_include_directories(rayrobust PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rayrobust PRIVATE rayrobust_report rayrobust_verify CLI11::CLI11 rayrobust::warnings)
# The plotter the report step runs (Debian's interpreter sees Debian's matplotlib).
target_compile_definitions(rayrobust PRIVATE RAYROBUST_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/reports/plot.py"
                           RAYROBUST_PYTHON="/usr/bin/python3")
