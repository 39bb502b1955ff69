#!/usr/bin/env bash
# Configures and builds morphogrid with a CMake preset (default: ci).
# Uses ccache when it is installed (deploy/local/deps.sh installs it), so a
# rebuild of the same sources (a fresh build directory, another preset run) is quick.
# Usage: deploy/local/build.sh [preset]
set -euo pipefail
cd "$(dirname "$0")/../.."
PRESET="${1:-ci}"
LAUNCHER=()
if command -v ccache >/dev/null; then
  LAUNCHER=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake --preset "$PRESET" "${LAUNCHER[@]}" >/dev/null
cmake --build --preset "$PRESET" -j "$(nproc)"
