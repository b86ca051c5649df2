# The oracles judge; they share no code with the kernels they judge.
# rayrobust_oracle: CGAL filter + GMP rationals + MPFR rounding (the primary).
add_library(rayrobust_oracle STATIC verdict.cpp exact_rounding.cpp triangle_oracle.cpp
            sphere_oracle.cpp)
target_include_directories(rayrobust_oracle PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rayrobust_oracle PUBLIC CGAL::CGAL PkgConfig::MPFR PkgConfig::GMPXX PkgConfig::GMP
                      PRIVATE rayrobust::warnings)

# rayrobust_oracle_mp: written independently, Boost.Multiprecision rationals, no CGAL,
# no GMP; it cross-checks the primary.
add_library(rayrobust_oracle_mp STATIC triangle_oracle_mp.cpp sphere_oracle_mp.cpp)
target_include_directories(rayrobust_oracle_mp PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rayrobust_oracle_mp PUBLIC Boost::headers PRIVATE rayrobust::warnings)
