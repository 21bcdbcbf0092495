#!/usr/bin/env bash
# The main job from a fresh Debian 12 machine: installs what is missing, builds the binary (not the
# test suite), runs `tudp-bench run`. Extra arguments go to `tudp-bench run`.
set -euo pipefail
source "$(dirname "$0")/common.sh"
tudp_build tudp-bench
root=$(repo_root)
cd "$root"
exec "${BUILD_DIR:-$root/build}/tudp-bench" run "$@"
