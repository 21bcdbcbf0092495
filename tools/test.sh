#!/usr/bin/env bash
# The whole test suite from a fresh Debian 12 machine: installs what is missing, builds, runs ctest,
# then, with TUDP_SANITIZE=1, the sanitizer and fuzz jobs (tools/sanitize.sh: another build of the
# tree, over 20 min more on a 2-core machine, so CI leaves them out).
set -euo pipefail
source "$(dirname "$0")/common.sh"
root=$(repo_root)
bash "$root/tools/setup.sh" --test
# the test build treats every warning as an error (the tree builds without one on Debian 12's GCC)
TUDP_CMAKE_ARGS="${TUDP_CMAKE_ARGS:-} -DTUDP_WERROR=ON" tudp_build
unset DISPLAY  # rendering must never need a display
ctest --test-dir "${BUILD_DIR:-$root/build}" --output-on-failure -j "${JOBS:-$(nproc)}"
if [ "${TUDP_SANITIZE:-0}" = 1 ]; then
  bash "$root/tools/sanitize.sh"
fi
