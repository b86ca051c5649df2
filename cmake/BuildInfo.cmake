# Generates rayrobust_build_info.hpp: what every results file records about its build.
execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE RAYROBUST_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT RAYROBUST_GIT_COMMIT)
  set(RAYROBUST_GIT_COMMIT "unknown")
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" _rr_bt)
set(RAYROBUST_CXX_FLAGS_STRING "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_rr_bt}}")
string(STRIP "${RAYROBUST_CXX_FLAGS_STRING}" RAYROBUST_CXX_FLAGS_STRING)
configure_file(${CMAKE_CURRENT_LIST_DIR}/rayrobust_build_info.hpp.in
               ${CMAKE_BINARY_DIR}/generated/rayrobust_build_info.hpp @ONLY)
