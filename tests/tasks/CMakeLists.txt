tudp_add_test(tasks_task_test SOURCES task_test.cpp DEPS tudp_tasks TIMEOUT 600)
tudp_add_test(tasks_dataset_test SOURCES dataset_test.cpp DEPS tudp_tasks TIMEOUT 600)
tudp_add_test(tasks_fidelity_test SOURCES fidelity_test.cpp DEPS tudp_tasks TIMEOUT 600)
tudp_add_test(tasks_robomimic_test SOURCES robomimic_test.cpp DEPS tudp_tasks hdf5::hdf5 TIMEOUT 600)
