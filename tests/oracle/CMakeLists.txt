# Each family's oracle tests (cmake/Families.cmake): the primary's and the independent
# one's hand cases, tests/oracle/<family>_oracle_test.cpp and <family>_oracle_mp_test.cpp,
# and the two oracles' agreement on generated cases, <family>_oracle_agreement_test.cpp.
foreach(f ${RAYROBUST_FAMILIES})
  rayrobust_add_test(${f}_oracle_test SOURCES ${f}_oracle_test.cpp LIBS rayrobust_oracle)
  rayrobust_add_test(${f}_oracle_mp_test SOURCES ${f}_oracle_mp_test.cpp LIBS rayrobust_oracle_mp)
  rayrobust_add_test(${f}_oracle_agreement_test SOURCES ${f}_oracle_agreement_test.cpp
                     LIBS rayrobust_verify rayrobust_oracle_mp
                     RC_PARAMS "${RAYROBUST_FAMILY_${f}_AGREEMENT_RC}")
endforeach()
