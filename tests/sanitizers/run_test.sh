#!/bin/sh
# Runs one test executable of a sanitizer build (MG_SANITIZE or MG_TSAN;
# cmake/MgHelpers.cmake registers every test through this script there) so
# that any sanitizer report fails the test: the test's own, and those of
# the `morphogrid` children it starts, whose exit status a test may not
# look at (a coordinator stopped with SIGTERM, a worker it kills).
# Every sanitized process of the test writes its reports to
# REPORT_DIR/report.<executable>.<pid> (log_path); the test fails when one is
# there, and the reports are printed.
# Usage: run_test.sh KIND REPORT_DIR SOURCE_DIR TEST_EXECUTABLE [ARGS...]
#   KIND: asan (ASan + UBSan + LSan) or tsan.
set -u
kind=$1 dir=$2 src=$3
shift 3
rm -rf "$dir"
mkdir -p "$dir"
supp="$src/tests/sanitizers"
common="log_path=$dir/report:log_exe_name=1:print_stacktrace=1"
# MG_SANITIZER_OPTIONS (a test's ENVIRONMENT property): options of that
# test alone, after the others.
extra="${MG_SANITIZER_OPTIONS:+:$MG_SANITIZER_OPTIONS}"
case "$kind" in
  asan)
    # halt_on_error: the first report ends the process (UBSan is built
    # with -fno-sanitize-recover). detect_leaks: LSan at every exit.
    export ASAN_OPTIONS="$common:halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1$extra"
    export UBSAN_OPTIONS="$common:halt_on_error=1:suppressions=$supp/ubsan.supp"
    export LSAN_OPTIONS="$common:print_suppressions=0:suppressions=$supp/lsan.supp"
    ;;
  tsan)
    export TSAN_OPTIONS="$common:halt_on_error=0:print_suppressions=0:second_deadlock_stack=1:suppressions=$supp/tsan.supp$extra"
    ;;
  *)
    echo "run_test.sh: KIND must be asan or tsan, not $kind" >&2
    exit 2
    ;;
esac
"$@"
rc=$?
reports=$(find "$dir" -type f | sort)
if [ -n "$reports" ]; then
  for r in $reports; do
    echo "==== sanitizer report $r" >&2
    cat "$r" >&2
  done
  echo "run_test.sh: $(echo "$reports" | wc -l) sanitizer report(s) in $dir (test exit status $rc)" >&2
  exit 1
fi
exit $rc
