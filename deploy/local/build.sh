#!/usr/bin/env bash
# Configures and builds morphogrid with a CMake preset (default: ci).
# Usage: deploy/local/build.sh [preset]
set -euo pipefail
cd "$(dirname "$0")/../.."
PRESET="${1:-ci}"
cmake --preset "$PRESET" >/dev/null
cmake --build --preset "$PRESET" -j "$(nproc)"
