# The verifier: family specs, generators, campaigns, replay. Links the oracle (the
# judge) and the header-only kernels (the judged).
add_library(rayrobust_verify STATIC family.cpp tally.cpp case_io.cpp campaign.cpp ulp_maps.cpp
                                     files.cpp checkpoint.cpp isolation.cpp gate.cpp oracle_stats.cpp
                                     mesh_level.cpp shard.cpp)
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

# The mesh level's real meshes: three closed ones of CGAL's demo data (Debian's libcgal-demo,
# .ci/debian-packages.txt), unpacked from its data.tar.gz at configure time. Without it the
# mesh level runs on its generated scenes only.
set(RAYROBUST_CGAL_DATA "/usr/share/doc/libcgal-dev/data.tar.gz" CACHE FILEPATH
    "CGAL's demo data archive (libcgal-demo), the mesh level's real meshes")
if(EXISTS "${RAYROBUST_CGAL_DATA}")
  set(mesh_dir ${CMAKE_BINARY_DIR}/meshes)
  if(NOT EXISTS ${mesh_dir}/data/meshes/fandisk.off)
    file(ARCHIVE_EXTRACT INPUT "${RAYROBUST_CGAL_DATA}" DESTINATION ${mesh_dir}
         PATTERNS data/meshes/elephant.off data/meshes/knot1.off data/meshes/fandisk.off)
  endif()
  set_source_files_properties(mesh_level.cpp PROPERTIES COMPILE_DEFINITIONS
                              RAYROBUST_MESH_DIR="${mesh_dir}/data/meshes")
else()
  message(STATUS "CGAL demo meshes not found (${RAYROBUST_CGAL_DATA}): the mesh level uses "
                 "generated scenes only")
endif()
