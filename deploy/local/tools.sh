#!/usr/bin/env bash
# Installs the Python tools the tests use (deploy/local/tools-requirements.txt,
# every version pinned) into a venv: $MG_TOOLS_VENV, default build/tools-venv
# (the tests' default too). Idempotent: does nothing when the venv already
# holds exactly these requirements. Needs Debian's python3-venv (deps.sh).
set -euo pipefail
cd "$(dirname "$0")/../.."
VENV="${MG_TOOLS_VENV:-$PWD/build/tools-venv}"
REQ=deploy/local/tools-requirements.txt
STAMP="$VENV/.requirements"
if [[ -f "$STAMP" ]] && cmp -s "$STAMP" "$REQ"; then
  exit 0
fi
echo "tools: installing $REQ into $VENV"
rm -rf "$VENV"
/usr/bin/python3 -m venv "$VENV"
# --no-deps: exactly the pinned set; `pip check` fails if it misses a dependency.
"$VENV/bin/pip" install --quiet --disable-pip-version-check --no-deps -r "$REQ"
"$VENV/bin/pip" check >/dev/null
cp "$REQ" "$STAMP"
