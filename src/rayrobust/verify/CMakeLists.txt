# The verifier: family specs, generators, campaigns, replay. Links the oracle (the
# judge) and the header-only kernels (the judged).
add_library(rayrobust_verify STATIC family.cpp tally.cpp case_io.cpp campaign.cpp ulp_maps.cpp
                                     files.cpp checkpoint.cpp isolation.cpp gate.cpp oracle_stats.cpp)
target_include_directories(rayrobust_verify PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}
                           ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(rayrobust_verify PUBLIC rayrobust::kernels rayrobust_fma rayrobust_oracle
                      nlohmann_json::nlohmann_json Threads::Threads PRIVATE rayrobust::warnings)

# Secondary rays: one driver over surfaces (secondary/driver.hpp).
target_sources(rayrobust_verify PRIVATE secondary/strata.cpp secondary/triangle.cpp secondary/sphere.cpp)

# Each family's generators and, where it has them, its own sources (the triangle's mesh
# truth): verify/families/ (cmake/Families.cmake).
foreach(f ${RAYROBUST_FAMILIES})
  target_sources(rayrobust_verify PRIVATE families/${f}_generators.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/families/${f}.cpp)
    target_sources(rayrobust_verify PRIVATE families/${f}.cpp)
  endif()
endforeach()
