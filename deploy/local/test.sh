#!/usr/bin/env bash
# Installs what is needed, builds, and runs the test suite (fast tests; pass
# --all to include the ones labelled slow). The fuzz build (build/fuzz,
# clang) holds the libFuzzer targets whose timed runs are tests of the
# suite (tests/fuzz: fuzz_*_short, and fuzz_*_long with --all).
set -euo pipefail
cd "$(dirname "$0")/../.."
./deploy/local/deps.sh
./deploy/local/build.sh ci
./deploy/local/build.sh fuzz
./deploy/local/tools.sh
PRESET=ci
[[ "${1:-}" == "--all" ]] && PRESET=all
ctest --preset "$PRESET"
