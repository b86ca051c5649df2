# The verifier: generators, checker, tallies, campaigns. Links the oracle (the
# judge) and the header-only kernels (the judged).
add_library(rayrobust_verify STATIC family.cpp tally.cpp case_io.cpp campaign.cpp report_md.cpp report_doc.cpp
            recommend.cpp ulp_maps.cpp)
target_include_directories(rayrobust_verify PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}
                           ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(rayrobust_verify PUBLIC rayrobust::kernels rayrobust_fma rayrobust_oracle
                      nlohmann_json::nlohmann_json Threads::Threads PRIVATE rayrobust::warnings)

# One line per family: its traits, generators and checker.
target_sources(rayrobust_verify PRIVATE triangle_family.cpp triangle_generators.cpp triangle_check.cpp)
target_sources(rayrobust_verify PRIVATE sphere_family.cpp sphere_generators.cpp sphere_check.cpp)
# The secondary rays, one driver over surfaces.
target_sources(rayrobust_verify PRIVATE secondary/strata.cpp secondary/triangle.cpp secondary/sphere.cpp)
target_sources(rayrobust_verify PRIVATE plane_family.cpp plane_generators.cpp plane_check.cpp)
target_sources(rayrobust_verify PRIVATE quadric_family.cpp quadric_generators.cpp quadric_check.cpp)
target_sources(rayrobust_verify PRIVATE convex_family.cpp convex_generators.cpp convex_check.cpp)
target_sources(rayrobust_verify PRIVATE cylinder_family.cpp cylinder_generators.cpp cylinder_check.cpp)
