#!/usr/bin/env bash
# Installs what is needed, builds, and runs the test suite (fast tests; pass
# --all to include the ones labelled slow). With --all it also makes the
# fuzz build (build/fuzz, clang), whose libFuzzer targets the fuzz tests run
# (tests/fuzz: fuzz_*_short and fuzz_*_long); without it they are skipped.
set -euo pipefail
cd "$(dirname "$0")/../.."
./deploy/local/deps.sh
./deploy/local/build.sh ci
./deploy/local/tools.sh
PRESET=ci
if [[ "${1:-}" == "--all" ]]; then
  PRESET=all
  ./deploy/local/build.sh fuzz
fi
ctest --preset "$PRESET"
