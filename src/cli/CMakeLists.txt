add_executable(rayrobust main.cpp)
target_link_libraries(rayrobust PRIVATE rayrobust_verify CLI11::CLI11 rayrobust::warnings)
