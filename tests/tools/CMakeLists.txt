# the command line: exit codes and output of the tudp-bench binary itself
set(TUDP_BIN $<TARGET_FILE:tudp-bench>)
function(tudp_cli_test name script)
  add_test(NAME ${name} COMMAND sh -c "${script}")
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "DISPLAY=;TUDP_ASSETS=${PROJECT_SOURCE_DIR}/assets" LABELS cli)
endfunction()

tudp_cli_test(cli_unknown_subcommand_exits_2 "${TUDP_BIN} frobnicate >/dev/null 2>&1; test $? -eq 2")
tudp_cli_test(cli_unknown_flag_exits_2 "${TUDP_BIN} info --frobnicate >/dev/null 2>&1; test $? -eq 2")
tudp_cli_test(cli_no_subcommand_exits_2 "${TUDP_BIN} >/dev/null 2>&1; test $? -eq 2")
tudp_cli_test(cli_usage_names_subcommands "${TUDP_BIN} frobnicate 2>&1 | grep -q 'bench'")
tudp_cli_test(cli_help_exits_0 "${TUDP_BIN} --help | grep -q 'Subcommands'")
tudp_cli_test(cli_info_json_has_renderer_and_versions
  "${TUDP_BIN} info --json > info.json && grep -q '\"gl_renderer\"' info.json && grep -q '\"bullet\": \"3.24' info.json")
tudp_cli_test(cli_missing_assets_is_an_error_naming_the_file
  "TUDP_ASSETS=/nonexistent ${TUDP_BIN} bench physics --steps 100 2>err.txt; test $? -eq 1 && grep -q '/nonexistent/panda/panda.urdf' err.txt")
