# Each property runs whole campaigns over every family: 40 of them are plenty; under the
# sanitizers (the asan preset, about ten times slower) 5 keep it within ctest's timeout.
set(campaign_rc "max_success=40")
if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
  set(campaign_rc "max_success=5")
endif()
rayrobust_add_test(campaign_test SOURCES campaign_test.cpp LIBS rayrobust_verify RC_PARAMS "${campaign_rc}")
rayrobust_add_test(tally_test SOURCES tally_test.cpp LIBS rayrobust_verify)
rayrobust_add_test(secondary_triangle_test SOURCES secondary/triangle_test.cpp LIBS rayrobust_verify)
rayrobust_add_test(secondary_sphere_test SOURCES secondary/sphere_test.cpp LIBS rayrobust_verify RC_PARAMS "max_success=200")
rayrobust_add_test(sample_test SOURCES sample/sample_test.cpp LIBS rayrobust_verify)
rayrobust_add_test(claim_check_test SOURCES claim_check_test.cpp LIBS rayrobust_verify)
rayrobust_add_test(ulp_maps_test SOURCES ulp_maps_test.cpp LIBS rayrobust_verify)
rayrobust_add_test(triangle_generators_test SOURCES families/triangle_generators_test.cpp LIBS rayrobust_verify)
