# The oracles judge; they share no code with the kernels they judge.
# rayrobust_oracle: CGAL filter + GMP rationals + MPFR rounding (the primary).
add_library(rayrobust_oracle STATIC verdict.cpp exact_rounding.cpp)
target_include_directories(rayrobust_oracle PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rayrobust_oracle PUBLIC CGAL::CGAL PkgConfig::MPFR PkgConfig::GMPXX PkgConfig::GMP
                      PRIVATE rayrobust::warnings)
# Error-free transformations (double_word.hpp: TwoSum, Dekker's product) and the error bounds
# of bounded.hpp hold only if no a * b + c is contracted into one FMA: g++ in ISO mode does
# not contract, clang does by default where the target has FMA.
target_compile_options(rayrobust_oracle PRIVATE -ffp-contract=off)

# rayrobust_oracle_mp: written independently, Boost.Multiprecision rationals, no CGAL,
# no GMP; it cross-checks the primary.
add_library(rayrobust_oracle_mp STATIC mp_exact.cpp)
target_include_directories(rayrobust_oracle_mp PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rayrobust_oracle_mp PUBLIC Boost::headers PRIVATE rayrobust::warnings)

# Each family's primary oracle and its independent one (cmake/Families.cmake).
foreach(f ${RAYROBUST_FAMILIES})
  target_sources(rayrobust_oracle PRIVATE ${f}_oracle.cpp)
  target_sources(rayrobust_oracle_mp PRIVATE ${f}_oracle_mp.cpp)
endforeach()
# The slab-set judges the obb and kdop families' oracles share (oracle/slab_set.hpp).
target_sources(rayrobust_oracle PRIVATE slab_set_oracle.cpp)
target_sources(rayrobust_oracle_mp PRIVATE slab_set_oracle_mp.cpp)
target_sources(rayrobust_oracle PRIVATE secondary_oracle.cpp)
target_sources(rayrobust_oracle PRIVATE mesh_oracle.cpp)
