rayrobust_add_test(triangle_test SOURCES triangle_test.cpp)
rayrobust_add_test(sphere_test SOURCES sphere_test.cpp)
