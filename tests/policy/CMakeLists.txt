rayrobust_add_test(policy_test SOURCES policy_test.cpp LIBS rayrobust_verify)
