rayrobust_add_test(fp_test SOURCES fp_test.cpp)
