rayrobust_add_test(triangle_oracle_test SOURCES triangle_oracle_test.cpp LIBS rayrobust_oracle)
rayrobust_add_test(triangle_oracle_mp_test SOURCES triangle_oracle_mp_test.cpp LIBS rayrobust_oracle_mp)
rayrobust_add_test(oracle_agreement_test SOURCES oracle_agreement_test.cpp LIBS rayrobust_verify rayrobust_oracle_mp
                   RC_PARAMS "max_success=5000")
rayrobust_add_test(sphere_oracle_mp_test SOURCES sphere_oracle_mp_test.cpp LIBS rayrobust_oracle_mp)
rayrobust_add_test(sphere_oracle_test SOURCES sphere_oracle_test.cpp LIBS rayrobust_oracle)
rayrobust_add_test(sphere_oracle_agreement_test SOURCES sphere_oracle_agreement_test.cpp LIBS rayrobust_oracle rayrobust_oracle_mp RC_PARAMS "max_success=3000")
