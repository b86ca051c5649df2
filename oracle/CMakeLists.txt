# The oracles judge; they share no code with the kernels they judge.
# rayrobust_oracle: CGAL filter + GMP rationals + MPFR rounding (the primary).
add_library(rayrobust_oracle STATIC verdict.cpp exact_rounding.cpp)
target_include_directories(rayrobust_oracle PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rayrobust_oracle PUBLIC CGAL::CGAL PkgConfig::MPFR PkgConfig::GMPXX PkgConfig::GMP
                      PRIVATE rayrobust::warnings)

# rayrobust_oracle_mp: written independently, Boost.Multiprecision rationals, no CGAL,
# no GMP; it cross-checks the primary.
add_library(rayrobust_oracle_mp STATIC mp_exact.cpp)
target_include_directories(rayrobust_oracle_mp PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rayrobust_oracle_mp PUBLIC Boost::headers PRIVATE rayrobust::warnings)

# One line per family: its primary oracle, then its independent one.
target_sources(rayrobust_oracle PRIVATE triangle_oracle.cpp)
target_sources(rayrobust_oracle_mp PRIVATE triangle_oracle_mp.cpp)
target_sources(rayrobust_oracle PRIVATE sphere_oracle.cpp)
target_sources(rayrobust_oracle_mp PRIVATE sphere_oracle_mp.cpp)
target_sources(rayrobust_oracle PRIVATE plane_oracle.cpp)
target_sources(rayrobust_oracle_mp PRIVATE plane_oracle_mp.cpp)
target_sources(rayrobust_oracle PRIVATE quadric_oracle.cpp)
target_sources(rayrobust_oracle_mp PRIVATE quadric_oracle_mp.cpp)
target_sources(rayrobust_oracle PRIVATE convex_oracle.cpp)
target_sources(rayrobust_oracle_mp PRIVATE convex_oracle_mp.cpp)
target_sources(rayrobust_oracle PRIVATE cylinder_oracle.cpp)
target_sources(rayrobust_oracle_mp PRIVATE cylinder_oracle_mp.cpp)
target_sources(rayrobust_oracle PRIVATE aabb_oracle.cpp)
target_sources(rayrobust_oracle_mp PRIVATE aabb_oracle_mp.cpp)
target_sources(rayrobust_oracle PRIVATE secondary_oracle.cpp)
