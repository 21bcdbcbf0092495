#!/usr/bin/env bash
# Installs the Debian packages tudp-bench builds against (with --test, also what tools/test.sh's
# sanitizer, fuzz and format jobs need: clang, its sanitizer and libFuzzer runtimes, clang-format). Idempotent: packages already present are
# skipped, and nothing is fetched when all are there. Needs root (or sudo) only when something is missing.
set -euo pipefail

# Each package is what CMakeLists.txt finds, what the binary loads at run time, or what the test suite
# needs; apt pulls the rest (514 packages in all on a fresh Debian 12 minbase root, README). Check a
# change with tools/fresh-check.sh test, which runs tools/test.sh on such a root.
packages=(
  build-essential cmake pkg-config         # compiler and make; pkg-config gives urdfdom's version (info)
  libbullet-dev libeigen3-dev liburdfdom-dev libassimp-dev libfcl-dev
  libopencv-dev                            # OpenCVConfig.cmake checks every module's library, not only ours
  libegl-dev libgl-dev libopengl-dev       # EGL and GL headers, libEGL.so, GLVND's libOpenGL.so
  libegl-mesa0 libgl1-mesa-dri             # run time: Mesa's EGL vendor and llvmpipe (libEGL is dlopen'ed)
  libtorch-dev libopenblas0-pthread        # OpenBLAS: reference BLAS trains 10-25x slower
  nlohmann-json3-dev libcli11-dev libyaml-cpp-dev
  libhdf5-dev python3                      # the robomimic export; its reader's test (tools/robomimic_reader.py)
  libompl-dev                              # its config links these by file name or by name:
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libode-dev
  libgtest-dev                             # the test suite (GTest::gtest; GMock is optional in its config)
)
if [ "${1:-}" = "--test" ]; then
  packages+=(clang-14 libclang-rt-14-dev     # tools/sanitize.sh: ASan, UBSan and libFuzzer (GCC has no libFuzzer)
             clang-format-14)                # the tree's format check
elif [ $# -gt 0 ]; then
  echo "setup: unknown argument '$1' (expected nothing or --test)" >&2
  exit 2
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${#missing[@]} missing packages: ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: not root and no sudo; install as root: apt-get install ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
"${sudo_cmd[@]}" apt-get update -q
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
