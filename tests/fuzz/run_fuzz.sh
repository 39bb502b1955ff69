#!/usr/bin/env bash
# One timed run of a libFuzzer target over its seed corpus (the fuzz tests
# of tests/fuzz/CMakeLists.txt; docs/reliability.md, "Fuzzing").
#   run_fuzz.sh BINARY CORPUS SECONDS ARTIFACT_DIR [DICT]
# New inputs go to a temporary directory (removed at the end), never into
# the committed corpus. A crash, a hang (-timeout), a leak, a sanitizer
# report or memory beyond -rss_limit_mb fails the run: the input is kept in
# ARTIFACT_DIR and printed in hex, so it can be added to the corpus and to
# a regression test. Prints the executions ("stat::number_of_executed_units").
# Without BINARY (no fuzz build): skipped (exit 77), or a failure when
# MG_REQUIRE_FUZZ=1 (CI).
set -euo pipefail

if (($# < 4)); then
  echo "usage: run_fuzz.sh BINARY CORPUS SECONDS ARTIFACT_DIR [DICT]" >&2
  exit 2
fi
binary=$1 corpus=$2 seconds=$3 artifacts=$4 dict=${5:-}
name=$(basename "$binary")

if [[ ! -x "$binary" ]]; then
  why="$binary is not built (deploy/local/build.sh fuzz builds the fuzz targets)"
  if [[ "${MG_REQUIRE_FUZZ:-0}" == 1 ]]; then
    echo "FAILED: $why (MG_REQUIRE_FUZZ=1)" >&2
    exit 1
  fi
  echo "SKIPPED: $why (set MG_REQUIRE_FUZZ=1 to make this a failure)"
  exit 77
fi
[[ -d "$corpus" ]] || { echo "FAILED: no corpus $corpus" >&2; exit 1; }

work=$(mktemp -d "${TMPDIR:-/tmp}/mg-fuzz-$name.XXXXXX")
trap 'rm -rf "$work"' EXIT
# The targets' own temporary files (fuzz_wire's store) go there too.
export TMPDIR="$work"
# Artifacts of this run only (an earlier run's are gone with it).
rm -rf "$artifacts"
mkdir -p "$artifacts" "$work/new"
log="$work/fuzz.log"
args=(-max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1
      -error_exitcode=1 -timeout_exitcode=1 -artifact_prefix="$artifacts/")
[[ -n "$dict" ]] && args+=(-dict="$dict")

status=0
"$binary" "${args[@]}" "$work/new" "$corpus" >"$log" 2>&1 || status=$?

executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
if ((status != 0)); then
  tail -n 60 "$log"
  echo "FAILED: $name exited $status after ${executions:-?} executions"
  for f in "$artifacts"/*; do
    [[ -f "$f" ]] || continue
    echo "input $f ($(stat -c %s "$f") bytes):"
    od -An -tx1 -v "$f" | head -n 64
  done
  exit 1
fi
echo "$name: ${executions:-?} executions in $seconds s over $(find "$corpus" -type f | wc -l) seeds" \
     "($(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -1) MB peak)"
