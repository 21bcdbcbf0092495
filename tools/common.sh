# Shared by tools/run.sh and tools/test.sh (sourced, not run): set-up, configure and build.
# BUILD_DIR (default build) and JOBS (default: the core count) may be set by the caller.
# tudp_build [TARGET...]: builds the given targets (default: all, the test suite included).
# TUDP_CMAKE_ARGS: more cache settings for the configure step (tools/test.sh: -DTUDP_WERROR=ON).
set -euo pipefail

repo_root() { cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd; }

tudp_build() {
  local root build jobs
  root=$(repo_root)
  build=${BUILD_DIR:-$root/build}
  jobs=${JOBS:-$(nproc)}
  bash "$root/tools/setup.sh"
  # shellcheck disable=SC2086  # TUDP_CMAKE_ARGS is a list of words
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release ${TUDP_CMAKE_ARGS:-} >/dev/null
  local targets=()
  [ $# -eq 0 ] || targets=(--target "$@")
  cmake --build "$build" -j "$jobs" "${targets[@]}"
}

# torch and OpenBLAS must not fight over the cores (ENVIRONMENT.md)
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}
