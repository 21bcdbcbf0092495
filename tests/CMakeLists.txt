add_subdirectory(sim)
add_subdirectory(tasks)
add_subdirectory(policy)
add_subdirectory(eval)
add_subdirectory(tools)
if(TUDP_FUZZ)
  add_subdirectory(fuzz)
endif()

# the installed package: cmake --install into a scratch prefix, a project outside the tree built
# against it (tests/consumer), and the installed binary finding the installed assets, not the tree's
add_test(NAME install_a_consumer_builds_against_the_installed_package COMMAND sh -c
  "rm -rf inst consumer && ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix $PWD/inst >install.log && ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR}/tests/consumer -B consumer -DCMAKE_PREFIX_PATH=$PWD/inst -DCMAKE_BUILD_TYPE=Release >consumer.log && ${CMAKE_COMMAND} --build consumer -j2 >>consumer.log && ./consumer/consumer | grep -q '^18 tasks; 12 joints; placed: ' && test -s inst/include/tudp/sim/world.h && test -s inst/include/tudp/eval/video.h && test -n \"$(find inst -name libtudp_eval.a)\" && test -s inst/share/tudp-bench/assets/panda/panda.urdf && env -u TUDP_ASSETS inst/bin/tudp-bench info --json | grep -q \"assets.: .$PWD/inst/share/tudp-bench/assets\"")
set_tests_properties(install_a_consumer_builds_against_the_installed_package PROPERTIES
  LABELS install TIMEOUT 600 ENVIRONMENT "DISPLAY=")

# the tree's formatting (.clang-format): clang-format 14 names every line that differs; skipped (exit 77)
# where clang-format-14 is not installed (it is no build dependency)
add_test(NAME format_the_tree_is_clang_formatted COMMAND sh -c
  "command -v clang-format-14 >/dev/null || { echo 'clang-format-14 is not installed: skipped'; exit 77; }; cd ${PROJECT_SOURCE_DIR} && find sim tasks policy eval tools tests -name '*.cpp' -o -name '*.h' | sort | xargs clang-format-14 --dry-run --Werror")
set_tests_properties(format_the_tree_is_clang_formatted PROPERTIES LABELS format SKIP_RETURN_CODE 77)
