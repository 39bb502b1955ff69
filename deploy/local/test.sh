#!/usr/bin/env bash
# Installs what is needed, builds, and runs the test suite (fast tests; pass
# --all to include the ones labelled slow).
set -euo pipefail
cd "$(dirname "$0")/../.."
./deploy/local/deps.sh
./deploy/local/build.sh ci
./deploy/local/tools.sh
PRESET=ci
[[ "${1:-}" == "--all" ]] && PRESET=all
ctest --preset "$PRESET"
