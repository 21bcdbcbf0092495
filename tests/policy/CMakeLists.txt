tudp_add_test(policy_toy_test SOURCES toy_test.cpp DEPS tudp_policy TIMEOUT 600)
