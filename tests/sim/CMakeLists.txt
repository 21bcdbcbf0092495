tudp_add_test(sim_kinematics_test SOURCES kinematics_test.cpp DEPS tudp_sim)
tudp_add_test(sim_robot_model_test SOURCES robot_model_test.cpp DEPS tudp_sim)
tudp_add_test(sim_world_test SOURCES world_test.cpp DEPS tudp_sim)
tudp_add_test(sim_egl_context_test SOURCES egl_context_test.cpp DEPS tudp_sim)
