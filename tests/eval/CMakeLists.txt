# fixture runs written by code (fixtures/fixture_runs.h), for these tests and the CLI tests
tudp_add_library(tudp_eval_fixtures SOURCES fixtures/fixture_runs.cpp DEPS tudp_eval)
add_executable(eval_write_fixtures fixtures/write_fixtures.cpp)
target_link_libraries(eval_write_fixtures PRIVATE tudp_eval_fixtures)
target_compile_options(eval_write_fixtures PRIVATE ${TUDP_WARNINGS})

tudp_add_test(eval_stats_test SOURCES stats_test.cpp DEPS tudp_eval)
tudp_add_test(eval_records_test SOURCES records_test.cpp DEPS tudp_eval_fixtures)
tudp_add_test(eval_report_test SOURCES report_test.cpp DEPS tudp_eval_fixtures)
tudp_add_test(eval_compare_test SOURCES compare_test.cpp DEPS tudp_eval_fixtures)
tudp_add_test(eval_versus_expert_test SOURCES versus_expert_test.cpp DEPS tudp_eval)
tudp_add_test(eval_rollout_test SOURCES rollout_test.cpp DEPS tudp_eval TIMEOUT 900)
tudp_add_test(eval_sweep_test SOURCES sweep_test.cpp DEPS tudp_eval)
tudp_add_test(eval_policies_test SOURCES policies_test.cpp DEPS tudp_eval TIMEOUT 300)
