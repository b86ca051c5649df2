# Benchmarks (Google Benchmark), never run by the test suite: oracle_bench times every
# family's exact oracles beside CGAL's kernels, the independent oracles and the float
# kernels on the same generated cases (oracle_bench.cpp):
#   ninja -C build/default oracle_bench && build/default/bench/oracle_bench
# (README, "Benchmarks", says which options and what the table means).
find_package(benchmark REQUIRED)

# The primary oracles as they were before issue 13 (its "before" columns), taken from git
# at configure time: the files of that commit's oracle/ with their namespace renamed to
# rayrobust::before and their includes to before/oracle/, so that both versions link into
# one benchmark and are timed in one run on the same cases. Without the history (a source
# tarball) the before columns are left out.
set(RAYROBUST_BEFORE_COMMIT cb50e481ff413638a493288b1cda8c14981b990b)
set(before_dir ${CMAKE_CURRENT_BINARY_DIR}/before/oracle)
set(before_sources verdict.cpp exact_rounding.cpp)
set(before_headers verdict.hpp exact_rounding.hpp filter.hpp)
foreach(f triangle sphere plane quadric convex cylinder aabb)
  list(APPEND before_sources ${f}_oracle.cpp)
endforeach()
foreach(f sphere plane quadric convex cylinder aabb)
  list(APPEND before_headers ${f}_verdict.hpp)
endforeach()
foreach(f triangle sphere plane quadric convex cylinder)
  list(APPEND before_headers ${f}_oracle.hpp)
endforeach()
find_package(Git QUIET)
set(before_ok FALSE)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} cat-file -e
                          ${RAYROBUST_BEFORE_COMMIT}^{commit}
                  RESULT_VARIABLE have_commit OUTPUT_QUIET ERROR_QUIET)
  if(have_commit EQUAL 0)
    set(before_ok TRUE)
    file(MAKE_DIRECTORY ${before_dir} ${CMAKE_CURRENT_BINARY_DIR}/before.new)
    foreach(file ${before_sources} ${before_headers})
      execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} show
                              ${RAYROBUST_BEFORE_COMMIT}:oracle/${file}
                      OUTPUT_VARIABLE text RESULT_VARIABLE shown ERROR_QUIET)
      if(NOT shown EQUAL 0)
        set(before_ok FALSE)
        break()
      endif()
      string(REPLACE "rayrobust::oracle" "rayrobust::before" text "${text}")
      string(REPLACE "#include \"oracle/" "#include \"before/oracle/" text "${text}")
      file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/before.new/${file} "${text}")
      file(COPY_FILE ${CMAKE_CURRENT_BINARY_DIR}/before.new/${file} ${before_dir}/${file}
           ONLY_IF_DIFFERENT)
    endforeach()
  endif()
endif()

add_executable(oracle_bench oracle_bench.cpp)
target_link_libraries(oracle_bench PRIVATE rayrobust_verify rayrobust_oracle_mp benchmark::benchmark
                                           rayrobust::warnings)
if(before_ok)
  list(TRANSFORM before_sources PREPEND ${before_dir}/)
  add_library(rayrobust_oracle_before STATIC ${before_sources})
  target_include_directories(rayrobust_oracle_before PUBLIC ${CMAKE_CURRENT_BINARY_DIR}
                                                            ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(rayrobust_oracle_before PUBLIC CGAL::CGAL PkgConfig::MPFR PkgConfig::GMPXX
                                                       PkgConfig::GMP)
  target_link_libraries(oracle_bench PRIVATE rayrobust_oracle_before)
  target_compile_definitions(oracle_bench PRIVATE RAYROBUST_BENCH_BEFORE=1)
else()
  message(STATUS "oracle_bench: no git history of ${RAYROBUST_BEFORE_COMMIT}: the before "
                 "columns are left out")
endif()
