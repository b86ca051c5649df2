# The verifier: family specs, generators, campaigns, replay. Links the oracle (the
# judge) and the header-only kernels (the judged).
add_library(rayrobust_verify STATIC family.cpp tally.cpp case_io.cpp campaign.cpp ulp_maps.cpp)
target_include_directories(rayrobust_verify PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}
                           ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(rayrobust_verify PUBLIC rayrobust::kernels rayrobust_fma rayrobust_oracle
                      nlohmann_json::nlohmann_json Threads::Threads PRIVATE rayrobust::warnings)

# Secondary rays: one driver over surfaces (secondary/driver.hpp).
target_sources(rayrobust_verify PRIVATE secondary/strata.cpp secondary/triangle.cpp secondary/sphere.cpp)

# One line per family: its spec's registration and its generators (families/).
target_sources(rayrobust_verify PRIVATE families/triangle.cpp families/triangle_generators.cpp)
target_sources(rayrobust_verify PRIVATE families/sphere.cpp families/sphere_generators.cpp)
target_sources(rayrobust_verify PRIVATE families/plane.cpp families/plane_generators.cpp)
target_sources(rayrobust_verify PRIVATE families/quadric.cpp families/quadric_generators.cpp)
target_sources(rayrobust_verify PRIVATE families/convex.cpp families/convex_generators.cpp)
target_sources(rayrobust_verify PRIVATE families/cylinder.cpp families/cylinder_generators.cpp)
target_sources(rayrobust_verify PRIVATE families/aabb_generators.cpp)  # registered in family.cpp
