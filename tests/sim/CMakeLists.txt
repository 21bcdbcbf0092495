tudp_add_test(sim_kinematics_test SOURCES kinematics_test.cpp DEPS tudp_sim)
