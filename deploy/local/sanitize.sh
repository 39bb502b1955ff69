#!/usr/bin/env bash
# Builds the sanitizer presets and runs the tests under them
# (docs/reliability.md, "Sanitizers"):
#   asan: AddressSanitizer + UBSan + LeakSanitizer (build/asan), the
#         default suite (labels unit and integration, not slow);
#   tsan: ThreadSanitizer (build/tsan), the tests labelled tsan: those of
#         the code that runs on more than one thread.
# Every test runs through tests/sanitizers/run_test.sh, so a sanitizer
# report of the test or of any `morphogrid` process it starts fails it.
# Exits non-zero when a build or a test fails. CI does not run this (it
# does not fit CI's time budget); it is the entry point for these runs.
# Usage: deploy/local/sanitize.sh [asan|tsan|all]   (default: all)
set -euo pipefail
cd "$(dirname "$0")/../.."
WHAT="${1:-all}"
case "$WHAT" in
  asan|tsan|all) ;;
  *) echo "sanitize.sh: expected asan, tsan or all, not '$WHAT'" >&2; exit 2 ;;
esac

./deploy/local/deps.sh
./deploy/local/tools.sh
status=0
run_asan() {
  ./deploy/local/build.sh asan
  ctest --test-dir build/asan -L 'unit|integration' -LE slow -j 2 --output-on-failure || status=1
}
run_tsan() {
  ./deploy/local/build.sh tsan
  ctest --test-dir build/tsan -L tsan -j 2 --output-on-failure || status=1
}
[[ "$WHAT" == asan || "$WHAT" == all ]] && run_asan
[[ "$WHAT" == tsan || "$WHAT" == all ]] && run_tsan
exit $status
