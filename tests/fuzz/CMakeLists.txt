# libFuzzer targets, one per reader of outside input (TUDP_FUZZ: tools/sanitize.sh's clang build).
# Each ctest (label fuzz) runs its target for TUDP_FUZZ_SECONDS (default 30) from the committed seeds in
# corpus/<name>, writing what it finds into the build tree, never into corpus/
set(TUDP_FUZZ_SECONDS 30 CACHE STRING "seconds each fuzz test runs")
function(tudp_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_libraries(${name}_fuzz PRIVATE ${ARG_DEPS})
  target_compile_options(${name}_fuzz PRIVATE ${TUDP_WARNINGS})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  set(found ${CMAKE_CURRENT_BINARY_DIR}/found/${name})  # what the run adds (corpus/) and any crash
  add_test(NAME fuzz_${name} COMMAND sh -c
    "mkdir -p ${found}/corpus && $<TARGET_FILE:${name}_fuzz> -max_total_time=${TUDP_FUZZ_SECONDS} -seed=1 -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 -artifact_prefix=${found}/ ${found}/corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 300
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0;OPENBLAS_NUM_THREADS=1")
endfunction()

tudp_add_fuzzer(plan DEPS tudp_eval)
tudp_add_fuzzer(policy_config DEPS tudp_policy)
tudp_add_fuzzer(record_line DEPS tudp_eval)
tudp_add_fuzzer(episode DEPS tudp_tasks)
tudp_add_fuzzer(checkpoint_meta DEPS tudp_policy)
tudp_torch_standard(checkpoint_meta_fuzz)
