#!/usr/bin/env bash
# Installs the Python tools the tests use (deploy/local/tools-requirements.txt,
# every version pinned) into a venv: $MG_TOOLS_VENV, default build/tools-venv
# (the tests' default too). Idempotent: does nothing when the venv already
# holds exactly these requirements. Needs Debian's python3-venv (deps.sh).
# First the venv of a foreign DDS client for one test (foreign_client_venv).
set -euo pipefail
cd "$(dirname "$0")/../.."

# The foreign DDS client of tests/integration/run/foreign_client_test.cc:
# deploy/local/foreign-client-requirements.txt (PyPI's cyclonedds 11.0.1,
# every dependency pinned) in $MG_FOREIGN_VENV, default build/foreign-venv.
# Idempotent in the same way (a stamp: the requirements it was made from).
foreign_client_venv() {
  local venv="${MG_FOREIGN_VENV:-$PWD/build/foreign-venv}"
  local req=deploy/local/foreign-client-requirements.txt
  if [[ -f "$venv/.requirements" ]] && cmp -s "$venv/.requirements" "$req"; then
    return 0
  fi
  echo "tools: installing $req into $venv"
  rm -rf "$venv"
  /usr/bin/python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check --no-deps -r "$req"
  "$venv/bin/pip" check >/dev/null
  cp "$req" "$venv/.requirements"
}
foreign_client_venv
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
