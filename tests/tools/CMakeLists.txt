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
  "TUDP_ASSETS=/nonexistent ${TUDP_BIN} bench physics --steps 100 2>err_assets.txt; test $? -eq 1 && grep -q '/nonexistent/panda/panda.urdf' err_assets.txt")

# render: the files per camera, and clear failures that leave nothing behind
tudp_cli_test(cli_render_writes_png_and_json_per_camera
  "rm -rf r_out && ${TUDP_BIN} render --out r_out --size 64 --cameras front,wrist >/dev/null && for c in front wrist; do for f in rgb.png depth.png mask.png camera.json; do test -s r_out/\${c}_$f || exit 1; done; done && test $(od -An -tu1 -j24 -N1 r_out/front_depth.png) -eq 16 && grep -q '\"fx\": 87.9' r_out/front_camera.json && test $(ls -A r_out | wc -l) -eq 8")
tudp_cli_test(cli_render_surfaceless_platform_works
  "rm -rf r_sl && TUDP_EGL_PLATFORMS=surfaceless ${TUDP_BIN} render --out r_sl --size 32 --cameras overhead | grep -q 'EGL surfaceless' && test -s r_sl/overhead_rgb.png")
tudp_cli_test(cli_render_unknown_camera_exits_1_naming_it
  "rm -rf r_bad; ${TUDP_BIN} render --out r_bad --cameras front,fisheye 2>err_cam.txt; test $? -eq 1 && grep -q \"cameras 'front,fisheye': unknown camera 'fisheye'\" err_cam.txt && grep -q left_shoulder err_cam.txt && test ! -e r_bad")
tudp_cli_test(cli_render_bad_size_exits_1_naming_it
  "rm -rf r_bad; ${TUDP_BIN} render --out r_bad --size 8 2>err_size.txt; test $? -eq 1 && grep -q -- '--size 8: expected an image size from 16 to 2048' err_size.txt && test ! -e r_bad")
tudp_cli_test(cli_render_unwritable_out_exits_1_naming_it
  "rm -rf r_file && touch r_file && ${TUDP_BIN} render --out r_file/sub --size 32 2>err_out.txt; test $? -eq 1 && grep -q 'r_file/sub' err_out.txt")
tudp_cli_test(cli_render_without_egl_display_says_what_was_tried
  "rm -rf r_noegl; TUDP_EGL_PLATFORMS=none ${TUDP_BIN} render --out r_noegl 2>err_egl.txt; test $? -eq 1 && grep -q Tried err_egl.txt && grep -q libegl-mesa0 err_egl.txt && grep -q 'TUDP_EGL_PLATFORMS=none' err_egl.txt && test ! -e r_noegl")
tudp_cli_test(cli_render_without_egl_library_names_it
  "rm -rf r_noegl; TUDP_EGL_LIBRARY=libEGL_missing.so.1 ${TUDP_BIN} render --out r_noegl 2>err_lib.txt; test $? -eq 1 && grep -q libEGL_missing.so.1 err_lib.txt && grep -q libgl1-mesa-dri err_lib.txt && test ! -e r_noegl")
tudp_cli_test(cli_render_unknown_egl_platform_exits_1
  "TUDP_EGL_PLATFORMS=x11 ${TUDP_BIN} render --out r_x11 2>err_pl.txt; test $? -eq 1 && grep -q 'TUDP_EGL_PLATFORMS' err_pl.txt")
tudp_cli_test(cli_bench_render_json_has_the_figures
  "${TUDP_BIN} bench render --json --rounds 1 --seconds 0.05 > br.json && grep -q '\"sets_per_s_128\"' br.json && grep -q '\"sets_per_s_256\"' br.json && grep -q '\"frames_per_s_raw_128\"' br.json && grep -q '\"gl_renderer\"' br.json")
tudp_cli_test(cli_render_task_first_observation
  "rm -rf rt && ${TUDP_BIN} render --out rt --task push_buttons --variation 4 --seed 2 --cameras front --size 64 | grep -q 'instruction: push the maroon button, then push the green button' && test -s rt/front_rgb.png")
tudp_cli_test(cli_render_unknown_task_is_named
  "${TUDP_BIN} render --out rt2 --task frobnicate 2>err_rtask.txt; test $? -eq 1 && grep -q \"unknown task 'frobnicate'\" err_rtask.txt && test ! -e rt2/front_rgb.png")
tudp_cli_test(cli_tasks_json_lists_registered_tasks
  "${TUDP_BIN} tasks --json > tasks.json && grep -q '\"name\": \"open_drawer\"' tasks.json && grep -q '\"single_view\": true' tasks.json")
tudp_cli_test(cli_tasks_lists_the_18_tasks_and_249_variations
  "${TUDP_BIN} tasks > tasks.txt && grep -qx '18 tasks, 249 variations' tasks.txt && ${TUDP_BIN} tasks --json > tasks18.json && test $(grep -c '\"variations\"' tasks18.json) -eq 18")
tudp_cli_test(cli_demos_unknown_task_exits_1
  "${TUDP_BIN} demos --tasks open_drawer,nope --episodes 1 --out ds 2>err_demos.txt; test $? -eq 1 && grep -q \"unknown task 'nope'\" err_demos.txt")

# report and compare over fixture runs written by eval_write_fixtures (tests/eval/fixtures)
set(TUDP_FIXTURES $<TARGET_FILE:eval_write_fixtures>)
tudp_cli_test(cli_report_writes_every_table_and_plot
  "rm -rf rp && ${TUDP_FIXTURES} main rp/main && ${TUDP_FIXTURES} ablations rp/abl && ${TUDP_BIN} report rp/main rp/abl --out rp/out >/dev/null && for f in success_multi.md success_multi.csv success_multi.tex success_single.md components_multi.tex radius_multi.md variance_multi.md iterations_multi.md iterations_success_multi.svg iterations_success_multi.png iterations_time_multi.svg iterations_time_multi.png failures_multi.md failures.csv ablations.csv summary.json index.html; do test -s rp/out/$f || exit 1; done && grep -qF '| TUDP   | **87.5 ± 17.7** |   **62.5 ± 17.7** |' rp/out/success_multi.md && grep -q '\"records\": 496' rp/out/summary.json")
tudp_cli_test(cli_report_missing_run_exits_1_naming_it
  "rm -rf rm_out; ${TUDP_BIN} report rm_nowhere --out rm_out 2>err_rm.txt; test $? -eq 1 && grep -q \"run 'rm_nowhere': expected a run directory\" err_rm.txt && test ! -e rm_out")
tudp_cli_test(cli_report_corrupt_lines_are_named_skipped_and_counted
  "rm -rf rc && ${TUDP_FIXTURES} main rc/main --corrupt && ${TUDP_BIN} report rc/main --out rc/out >out_rc.txt 2>err_rc.txt && grep -q 'rc/main/episodes.jsonl:97: not JSON' err_rc.txt && grep -q \"rc/main/episodes.jsonl:98: not a valid record: failure 'exploded': expected one of none, planning\" err_rc.txt && grep -q '96 records from 1 run(s), 1 tables, 3 corrupt line(s) skipped' out_rc.txt && grep -q '\"skipped_lines\": 3' rc/out/summary.json")
tudp_cli_test(cli_report_without_out_exits_2 "${TUDP_BIN} report somewhere >/dev/null 2>&1; test $? -eq 2")
tudp_cli_test(cli_compare_flags_a_planted_20_point_drop_exits_3
  "rm -rf cp1 && ${TUDP_FIXTURES} base cp1/base && ${TUDP_FIXTURES} drop20 cp1/new && ${TUDP_BIN} compare cp1/base cp1/new >cp1.txt; test $? -eq 3 && grep -Eq 'open_drawer +90.0 +70.0 +-20.0 +0.0007 +REGRESSION' cp1.txt && grep -Eq 'Avg .*REGRESSION' cp1.txt")
tudp_cli_test(cli_compare_passes_two_runs_of_the_same_seeds
  "rm -rf cp2 && ${TUDP_FIXTURES} base cp2/base && ${TUDP_FIXTURES} same cp2/new && ${TUDP_BIN} compare cp2/base cp2/new --margin 5 --alpha 0.05 >cp2.txt && grep -q 'no regression beyond the margin' cp2.txt")
tudp_cli_test(cli_compare_json_has_the_exit_code
  "rm -rf cp3 && ${TUDP_FIXTURES} base cp3/base && ${TUDP_FIXTURES} drop20 cp3/new && ${TUDP_BIN} compare cp3/base cp3/new --json >cp3.json; test $? -eq 3 && grep -q '\"exit_code\": 3' cp3.json && grep -q '\"verdict\": \"REGRESSION\"' cp3.json")
tudp_cli_test(cli_versus_expert_of_the_expert_itself_is_zero_and_a_missing_run_exits_1
  "rm -rf vx && ${TUDP_BIN} eval --policy oracle --tasks open_drawer --episodes 2 --workers 1 --out vx/a --quiet && ${TUDP_BIN} eval --policy oracle --tasks open_drawer --episodes 2 --workers 1 --out vx/b --quiet && ${TUDP_BIN} versus-expert vx/a --expert vx/b >vx.txt && grep -Eq 'open_drawer +1 +succeeded +2 +0.00 +0.00' vx.txt && ${TUDP_BIN} versus-expert vx/a --expert vx/none 2>err_vx.txt; test $? -eq 1 && grep -q vx/none err_vx.txt")
tudp_cli_test(cli_compare_bad_input_exits_1_naming_it
  "rm -rf cp4 && ${TUDP_FIXTURES} base cp4/base && ${TUDP_BIN} compare cp4/base cp4/nowhere 2>err_cp4.txt; test $? -eq 1 && grep -q \"run 'cp4/nowhere'\" err_cp4.txt && ${TUDP_BIN} compare cp4/base cp4/base --margin 200 2>err_cp4m.txt; test $? -eq 1 && grep -q -- '--margin 200.00: expected percentage points from 0 to 100' err_cp4m.txt")

# sweep and run: a tiny plan end to end (demos, three trainings, seven evaluations, the report), a
# rerun that adds nothing, the Slurm scripts run through a stand-in sbatch, and bad plans
set(TUDP_TINY_PLAN ${CMAKE_CURRENT_SOURCE_DIR}/tiny_plan.yaml)
tudp_cli_test(cli_sweep_runs_a_plan_end_to_end_and_resumes
  "rm -rf sw && ${TUDP_BIN} sweep ${TUDP_TINY_PLAN} --out sw >sw.txt 2>&1 && grep -Eq '^\\[1/11\\] .*: done in .* so far, the rest known after the first train job$' sw.txt && grep -Eq '^\\[2/11\\] .*: done in .* so far, the rest known after the first eval job$' sw.txt && grep -Eq '^\\[5/11\\] .*: done in .* so far, about .* left$' sw.txt && grep -Eq '^\\[11/11\\] .*: done in .* so far, the last job$' sw.txt && for f in success_multi.md success_single.md iterations_multi.md iterations_success_multi.png index.html run.json; do test -s sw/report/$f || exit 1; done && test $(cat sw/eval/*/episodes.jsonl | wc -l) -eq 14 && grep -q 'TUDP N=2' sw/report/iterations_multi.md && grep -q '\"failed_jobs\": \\[\\]' sw/summary.json && ${TUDP_BIN} sweep ${TUDP_TINY_PLAN} --out sw --quiet >sw2.txt 2>&1 && ! grep -q '^\\[' sw2.txt && ! grep -q ' ETA ' sw2.txt && test $(cat sw/eval/*/episodes.jsonl | wc -l) -eq 14 && rm -rf fake && mkdir -p fake && printf '#!/bin/sh\\nlog=$(dirname $0)/calls.txt\\necho \"$*\" >> $log\\necho 4$(wc -l < $log)\\n' > fake/sbatch && chmod +x fake/sbatch && ${TUDP_BIN} sweep ${TUDP_TINY_PLAN} --out sw --emit-slurm >/dev/null && grep -q 'array=0-2' sw/slurm/train.sbatch && PATH=$PWD/fake:$PATH bash sw/slurm/submit.sh >/dev/null && grep -q 'dependency=afterok:41 train.sbatch' fake/calls.txt && grep -q 'dependency=afterok:42 eval.sbatch' fake/calls.txt && SLURM_ARRAY_TASK_ID=6 bash sw/slurm/eval.sbatch 2>/dev/null && test $(cat sw/eval/*/episodes.jsonl | wc -l) -eq 14 && ddpm=$(ls sw/train/ddpm_multi_*/last.ckpt) && { ${TUDP_BIN} eval --checkpoint $ddpm --method tudp --tasks open_drawer --episodes 1 --out sw_wrong 2>err_wrong.txt; test $? -eq 1; } && grep -q \"$ddpm\" err_wrong.txt && grep -q ddpm err_wrong.txt && test ! -e sw_wrong/episodes.jsonl && test $(ls sw/report/fields/*.png | wc -l) -eq $(ls -d sw/train/*/ | wc -l) && grep -q 'Velocity fields' sw/report/index.html && rm -rf fld && ${TUDP_BIN} field --checkpoint $ddpm --data sw/data --sample 0 --resolution 5 --out fld/a >/dev/null && test -s fld/a.png && test -s fld/a.svg && test -s fld/a.json && { ${TUDP_BIN} field --checkpoint $ddpm --data sw/data --sample 100000 --out fld/b 2>err_field.txt; test $? -eq 1; } && grep -q -- '--sample 100000' err_field.txt && test ! -e fld/b.png")
set_tests_properties(cli_sweep_runs_a_plan_end_to_end_and_resumes PROPERTIES TIMEOUT 900)
# a binary replaced (rebuilt) while a run goes on: every job still runs, from the file it started as;
# the same plan with train_workers: 2 runs two trainings at once (the second starts before the first
# is done), each training's progress a line that names its job, and --threads is only for trainings
tudp_cli_test(cli_sweep_survives_its_binary_being_replaced
  "rm -rf swd && { cat ${TUDP_TINY_PLAN}; echo 'train_workers: 2'; } > tiny_side_by_side.yaml && cp ${TUDP_BIN} tb_copy && { ./tb_copy sweep tiny_side_by_side.yaml --out swd >swd.txt 2>&1 & p=$!; sleep 1; rm tb_copy; wait $p; } && ! grep -q 'No such file' swd.txt && grep -q '\"failed_jobs\": \\[\\]' swd/summary.json && test $(cat swd/eval/*/episodes.jsonl | wc -l) -eq 14 && awk '/^\\[3\\/11\\] train /{s=NR} /^\\[2\\/11\\] [a-z]+_[a-z]+_[0-9a-f]+: done/{d=NR} END{exit !(s && d && s < d)}' swd.txt && grep -Eq '^train (tudp|ddpm)_(multi|single)_[0-9a-f]+ 20/20 steps' swd.txt && { ${TUDP_BIN} sweep tiny_side_by_side.yaml --out swd --stage eval --job 0 --threads 1 2>err_threads.txt; test $? -eq 1; } && grep -q -- '--threads is for --stage train' err_threads.txt")
set_tests_properties(cli_sweep_survives_its_binary_being_replaced PROPERTIES TIMEOUT 900)
tudp_cli_test(cli_sweep_list_prints_the_jobs
  "${TUDP_BIN} sweep ${TUDP_TINY_PLAN} --list > sl.txt && grep -q '^train 2  ddpm_multi_' sl.txt && grep -q '^eval  6  tudp_multi_iterations_n2: TUDP N=2' sl.txt")
tudp_cli_test(cli_sweep_unreadable_plan_exits_1_naming_it
  "${TUDP_BIN} sweep nowhere.yaml --out sw_bad 2>err_sw.txt; test $? -eq 1 && grep -q \"cannot read plan 'nowhere.yaml'\" err_sw.txt && test ! -e sw_bad")
tudp_cli_test(cli_sweep_unknown_task_exits_1_naming_it
  "sed 's/turn_tap/frobnicate/' ${TUDP_TINY_PLAN} > bad_plan.yaml && ${TUDP_BIN} sweep bad_plan.yaml --out sw_bad 2>err_sw2.txt; test $? -eq 1 && grep -q \"plan 'bad_plan.yaml'.tasks: unknown task 'frobnicate'\" err_sw2.txt && test ! -e sw_bad")
tudp_cli_test(cli_run_refuses_a_run_dir_of_another_plan
  "rm -rf rd && mkdir rd && echo 'name: other' > rd/plan.yaml && ${TUDP_BIN} run --preset ${TUDP_TINY_PLAN} --out rd 2>err_rd.txt; test $? -eq 1 && grep -q 'holds another plan' err_rd.txt && test \"$(cat rd/plan.yaml)\" = 'name: other' && test $(ls rd | wc -l) -eq 1")
tudp_cli_test(cli_run_unknown_preset_exits_1
  "${TUDP_BIN} run --preset fastest --out rp_bad 2>err_rp.txt; test $? -eq 1 && grep -q \"preset 'fastest' is neither quick, standard, paper nor an existing YAML plan file\" err_rp.txt && test ! -e rp_bad")
tudp_cli_test(cli_bench_eval_json_has_episodes_per_min
  "${TUDP_BIN} bench eval --tasks open_drawer --episodes 1 --workers 1 --checkpoint none.ckpt --json 2>err_be.txt; test $? -eq 1 && grep -q none.ckpt err_be.txt && cd /tmp && ${TUDP_BIN} bench eval --tasks open_drawer,turn_tap --episodes 1 --workers 2 --json > $OLDPWD/be.json && cd $OLDPWD && grep -q '\"episodes_per_min_oracle\"' be.json && grep -q '\"success_oracle\": 1.0' be.json && grep -Eq '\"steps_per_episode_oracle\": [1-9]' be.json && grep -q '\"steps_per_min_oracle\"' be.json && grep -q '\"path\": \"line_first\"' be.json")

# errors that name what was being done, and outputs left untouched (issue 18)
tudp_cli_test(cli_demos_unwritable_out_exits_1_naming_it
  "${TUDP_BIN} demos --tasks open_drawer --episodes 1 --out /proc/nope 2>err_dpn.txt; test $? -eq 1 && grep -q \"tudp-bench demos: error: cannot create dataset directory (--out) '/proc/nope/open_drawer'\" err_dpn.txt && rm -rf d_file && touch d_file && ${TUDP_BIN} demos --tasks open_drawer --episodes 1 --out d_file/sub 2>err_dfile.txt; test $? -eq 1 && grep -q 'd_file/sub' err_dfile.txt && test -f d_file")
tudp_cli_test(cli_eval_refuses_a_run_of_another_config_and_extends_its_own
  "rm -rf ev_own && ${TUDP_BIN} eval --policy oracle --tasks open_drawer --episodes 1 --out ev_own --quiet >/dev/null && cp ev_own/config.json ev_cfg.json && cp ev_own/episodes.jsonl ev_rec.jsonl && ${TUDP_BIN} eval --policy random --tasks open_drawer --episodes 1 --max-steps 10 --out ev_own 2>err_ev.txt; test $? -eq 1 && grep -q \"run directory 'ev_own' holds another evaluation: max_steps (25 there, 10 now), method (\\\"oracle\\\" there, \\\"random\\\" now), policy (\\\"oracle\\\" there\" err_ev.txt && cmp ev_own/config.json ev_cfg.json && cmp ev_own/episodes.jsonl ev_rec.jsonl && ${TUDP_BIN} eval --policy oracle --tasks open_drawer,turn_tap --episodes 2 --out ev_own --quiet >/dev/null && test $(wc -l < ev_own/episodes.jsonl) -eq 4 && grep -q '\"episodes\": 2' ev_own/config.json && grep -q turn_tap ev_own/config.json")
tudp_cli_test(cli_progress_in_a_log_is_plain_lines_and_quiet_is_silent
  "rm -rf ev_log ev_q && ${TUDP_BIN} eval --policy oracle --tasks open_drawer --episodes 2 --out ev_log >/dev/null 2>log_ev.txt && ! grep -q \"$(printf '\\r')\" log_ev.txt && grep -Eq '^eval 2/2 episodes .* in [0-9]+s$' log_ev.txt && ${TUDP_BIN} eval --policy oracle --tasks open_drawer --episodes 1 --out ev_q --quiet >/dev/null 2>log_q.txt && test ! -s log_q.txt")

# video: a demo as an MP4, and bad input named with nothing written
tudp_cli_test(cli_video_of_a_demo_and_of_a_non_episode
  "rm -rf v_data v_out.mp4 v_out.png && ${TUDP_BIN} demos --tasks turn_tap --episodes 1 --size 32 --out v_data --quiet >/dev/null && ${TUDP_BIN} video v_data/turn_tap/episode0 --size 64 --out v_out.mp4 | grep -q 'frames' && test -s v_out.mp4 && test -s v_out.png && { ${TUDP_BIN} video v_data/turn_tap --out v_bad.mp4 2>err_video.txt; test $? -eq 1; } && grep -q 'v_data/turn_tap' err_video.txt && grep -q 'DATASET/<task>/episode<k>' err_video.txt && { ${TUDP_BIN} video v_data/turn_tap/episode0 --camera fisheye --out v_bad.mp4 2>err_video2.txt; test $? -eq 1; } && grep -q -- '--camera must be one of' err_video2.txt && test ! -e v_bad.mp4")

# export: a 3-task dataset (train and val) into robomimic's HDF5, read back by tools/robomimic_reader.py
# (with NumPy where installed, and without) against the episodes' JSON and PNGs; a changed episode is
# found; bad input is named, exit 1, and leaves the existing file as it was
set(TUDP_READER ${PROJECT_SOURCE_DIR}/tools/robomimic_reader.py)
tudp_cli_test(cli_export_robomimic_reads_back_in_python
  "rm -rf x_tr x_va x_tr2 x.hdf5 && ${TUDP_BIN} demos --tasks open_drawer,close_jar,push_buttons --episodes 1 --size 32 --out x_tr --quiet >/dev/null && ${TUDP_BIN} demos --tasks close_jar --split val --episodes 1 --size 32 --out x_va --quiet >/dev/null && ${TUDP_BIN} export x_tr x_va --out x.hdf5 --quiet >x_out.txt && grep -q '^4 demos, 17 samples' x_out.txt && grep -q 'valid 1' x_out.txt && python3 ${TUDP_READER} x.hdf5 --verify x_tr x_va | grep -q '4 demos, 204 images checked against the episodes: equal' && ROBOMIMIC_READER_NO_NUMPY=1 python3 ${TUDP_READER} x.hdf5 --verify x_tr x_va | grep -q ': equal' && python3 ${TUDP_READER} x.hdf5 | grep -q 'front_rgb (' && cp -r x_tr x_tr2 && cp x_tr2/close_jar/episode0/front_rgb/$(ls x_tr2/close_jar/episode0/front_rgb | sort -n | tail -1) x_tr2/close_jar/episode0/front_rgb/0.png && { python3 ${TUDP_READER} x.hdf5 --verify x_tr2 x_va >x_diff.txt; test $? -eq 1; } && grep -q 'demo_2: sample 0: front_rgb differs' x_diff.txt && cp x.hdf5 x_keep.hdf5 && { ${TUDP_BIN} export x_tr --out x.hdf5 --format lerobot 2>x_err.txt; test $? -eq 1; } && grep -q -- \"--format 'lerobot': expected robomimic\" x_err.txt && { ${TUDP_BIN} export x_nowhere --out x.hdf5 2>x_err2.txt; test $? -eq 1; } && grep -q \"dataset 'x_nowhere': no such directory\" x_err2.txt && cmp -s x.hdf5 x_keep.hdf5")

# tools/ci-regression.sh on a tiny sweep, twice: each run's report kept in the history, the dashboard
# over the base and both, compare's verdict as the exit code; a missing base is a named error
set(TUDP_CI_SCRIPT ${PROJECT_SOURCE_DIR}/tools/ci-regression.sh)
tudp_cli_test(cli_ci_regression_keeps_history_and_draws_the_dashboard
  "rm -rf ci_run ci_hist && ${TUDP_BIN} sweep ${TUDP_TINY_PLAN} --out ci_run --quiet >/dev/null 2>&1 && bash ${TUDP_CI_SCRIPT} --run ci_run --base ci_run/report --history ci_hist --bin ${TUDP_BIN} >ci1.txt && grep -q '2 point(s), 0 regression' ci1.txt && bash ${TUDP_CI_SCRIPT} --run ci_run --base ci_run/report --history ci_hist --bin ${TUDP_BIN} >ci2.txt && test $(ls -d ci_hist/*_*/ | wc -l) -eq 2 && grep -q '3 point(s), 0 regression' ci2.txt && grep -q 'no regression beyond the margin' ci2.txt && test -s ci_hist/dashboard/average_multi.png && grep -q '\"name\": \"committed\"' ci_hist/dashboard/dashboard.json && { bash ${TUDP_CI_SCRIPT} --run ci_run --base nowhere --history ci_hist --bin ${TUDP_BIN} 2>ci3.txt; test $? -eq 1; } && grep -q nowhere ci3.txt")
set_tests_properties(cli_ci_regression_keeps_history_and_draws_the_dashboard PROPERTIES TIMEOUT 600)

# a real Slurm: tools/slurm-local.sh starts a single-node cluster, the tiny plan's job arrays run on it,
# and its report and records match a local sweep's; skipped where slurm-wlm and munge are missing
add_test(NAME slurm_a_tiny_sweep_on_a_local_cluster_matches_the_local_sweep
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep_test.sh ${TUDP_BIN} ${TUDP_TINY_PLAN} ${PROJECT_SOURCE_DIR}/tools/slurm-local.sh)
set_tests_properties(slurm_a_tiny_sweep_on_a_local_cluster_matches_the_local_sweep PROPERTIES
  ENVIRONMENT "DISPLAY=;TUDP_ASSETS=${PROJECT_SOURCE_DIR}/assets" LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 900)
