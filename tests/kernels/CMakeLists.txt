# Each family's kernel tests, tests/kernels/<family>_test.cpp (cmake/Families.cmake); they
# may draw campaign cases, so they link the verifier's generators.
foreach(f ${RAYROBUST_FAMILIES})
  rayrobust_add_test(${f}_test SOURCES ${f}_test.cpp LIBS rayrobust_verify
                     RC_PARAMS "${RAYROBUST_FAMILY_${f}_KERNEL_RC}")
endforeach()

# The running error bounds (kernels/running_error.hpp) against exact rational arithmetic,
# and the kernels evaluated on them against the kernels.
rayrobust_add_test(running_error_test SOURCES running_error_test.cpp LIBS rayrobust_verify gmpxx gmp
                   RC_PARAMS "max_success=2000")
