# Each family's oracle tests (cmake/Families.cmake), those it has: hand cases for the
# primary (and, where the file checks both, the independent one), <family>_oracle_test.cpp;
# hand cases for the independent one, <family>_oracle_mp_test.cpp; the two oracles'
# agreement on generated cases, <family>_oracle_agreement_test.cpp, run with the family's
# AGREEMENT_RC (a family may keep its agreement properties in <family>_oracle_test.cpp).
foreach(f ${RAYROBUST_FAMILIES})
  set(rc "${RAYROBUST_FAMILY_${f}_AGREEMENT_RC}")
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${f}_oracle_agreement_test.cpp)
    rayrobust_add_test(${f}_oracle_agreement_test SOURCES ${f}_oracle_agreement_test.cpp
                       LIBS rayrobust_verify rayrobust_oracle_mp RC_PARAMS "${rc}")
    set(rc "")
  endif()
  rayrobust_add_test(${f}_oracle_test SOURCES ${f}_oracle_test.cpp
                     LIBS rayrobust_verify rayrobust_oracle_mp RC_PARAMS "${rc}")
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${f}_oracle_mp_test.cpp)
    rayrobust_add_test(${f}_oracle_mp_test SOURCES ${f}_oracle_mp_test.cpp LIBS rayrobust_oracle_mp)
  endif()
endforeach()

# The fixed-point ring's integers against GMP.
rayrobust_add_test(fixed_ring_test SOURCES fixed_ring_test.cpp LIBS rayrobust_oracle)
# The first filter's error bounds against exact rationals.
rayrobust_add_test(bounded_test SOURCES bounded_test.cpp LIBS rayrobust_oracle)
# The exact mesh oracle's events: edge crossings told from folds.
rayrobust_add_test(mesh_oracle_test SOURCES mesh_oracle_test.cpp LIBS rayrobust_oracle)
