tudp_add_test(policy_toy_test SOURCES toy_test.cpp DEPS tudp_policy TIMEOUT 600)
tudp_add_test(policy_nn_test SOURCES nn_test.cpp DEPS tudp_policy TIMEOUT 120)
tudp_add_test(policy_train_test SOURCES train_test.cpp DEPS tudp_eval tudp_tasks tudp_policy TIMEOUT 900)
tudp_add_test(policy_config_test SOURCES config_test.cpp DEPS tudp_policy TIMEOUT 60)
