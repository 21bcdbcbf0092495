#!/usr/bin/env bash
# CI's sanitizer and fuzz jobs (tools/test.sh runs this after the Release suite): the tree built by
# clang with AddressSanitizer and UndefinedBehaviorSanitizer, Debug at -O1 so that TUDP_ASSERT is live,
# into SANITIZE_BUILD_DIR (default build-sanitize); its unit tests run but the trainings named in
# `skip` (LibTorch's numerics, minutes each when sanitized, the Release suite runs them); then every
# libFuzzer target of tests/fuzz for TUDP_FUZZ_SECONDS (default 30). Any sanitizer finding fails.
# -ffp-contract=off: clang fuses a * b + c into one rounding by default where GCC (ISO C++) does not,
# which moved physics and training enough to fail thresholds measured with GCC (a first run: 3 task
# demos' keyframe checks and 2 toy tests, no sanitizer finding).
set -euo pipefail
source "$(dirname "$0")/common.sh"
root=$(repo_root)
build=${SANITIZE_BUILD_DIR:-$root/build-sanitize}
jobs=${JOBS:-$(nproc)}
bash "$root/tools/setup.sh" --test
t0=$(date +%s)
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_C_FLAGS_DEBUG="-O1 -g -ffp-contract=off" -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g -ffp-contract=off" -DTUDP_SANITIZE=ON -DTUDP_FUZZ=ON \
  -DTUDP_FUZZ_SECONDS="${TUDP_FUZZ_SECONDS:-30}" >/dev/null
# the unit tests' and the fuzzers' executables only (not the binary the CLI tests run)
mapfile -t targets < <(cmake --build "$build" --target help | sed -n 's/^\.\.\. \([a-z_]*_\(test\|fuzz\)\)$/\1/p')
cmake --build "$build" -j "$jobs" --target "${targets[@]}"
t1=$(date +%s)
skip='TrainTest\.(GeneralisesToValidationDemosItNeverSaw|TheScoreBranchTrainsInPhaseTwoOnlyWhenAskedTo|SaveLoadGivesIdenticalOutputsAndResumeEqualsOneRun|TheFieldFigureReadsTheNetworkOverAPlaneThroughTheLabel|TheWeightsAverageIsWhatCheckpointsPredictAndAResumeKeepsIt)'
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
unset DISPLAY
ctest --test-dir "$build" -L unit -E "$skip" --output-on-failure -j "$jobs"
t2=$(date +%s)
ctest --test-dir "$build" -L fuzz --output-on-failure -j "$jobs"
t3=$(date +%s)
echo "sanitize: build $((t1 - t0)) s, sanitized unit tests $((t2 - t1)) s, fuzzing $((t3 - t2)) s"
# each fuzzer's executions, by name (LastTest.log heads each test's output with "N/M Testing: NAME")
awk '/^[0-9]+\/[0-9]+ Testing: / { name = $3 } /^Done [0-9]+ runs in/ { print "sanitize: " name ": " $0 }' \
  "$build/Testing/Temporary/LastTest.log" 2>/dev/null || true
