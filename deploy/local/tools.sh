#!/usr/bin/env bash
# Installs the Python environments the tests use, each into a venv of its
# own with every version pinned:
#   - the tests' tools (deploy/local/tools-requirements.txt) into
#     $MG_TOOLS_VENV, default build/tools-venv (the tests' default too);
#   - the Python DDS binding of docs/python.md (deploy/local/
#     python-requirements.txt) into $MG_PYTHON_VENV, default
#     build/python-venv;
#   - a foreign DDS client for one test (deploy/local/
#     foreign-client-requirements.txt: PyPI's cyclonedds 11.0.1) into
#     $MG_FOREIGN_VENV, default build/foreign-venv.
# Idempotent: a venv whose stamp says it already holds exactly its
# requirements is left as it is. Needs Debian's python3-venv, python3-dev,
# gcc and cyclonedds-dev (deps.sh).
set -euo pipefail
cd "$(dirname "$0")/../.."

# Whether venv $1 was made for exactly the text $2 (its stamp).
venv_is_current() {
  [[ -f "$1/.requirements" ]] && [[ "$(cat "$1/.requirements")" == "$2" ]]
}

# The tests' tools: pure-Python packages from their wheels.
# VENV REQ: the wheels pinned in REQ into a new venv VENV, unless it holds
# exactly them already. --no-deps: exactly the pinned set; `pip check`
# fails if it misses a dependency.
install_pinned() {
  local venv=$1 req=$2
  venv_is_current "$venv" "$(cat "$req")" && return 0
  echo "tools: installing $req into $venv"
  rm -rf "$venv"
  /usr/bin/python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check --no-deps -r "$req"
  "$venv/bin/pip" check >/dev/null
  cat "$req" >"$venv/.requirements"
}

install_tools() {
  install_pinned "${MG_TOOLS_VENV:-$PWD/build/tools-venv}" deploy/local/tools-requirements.txt
}

# The Python DDS binding: cyclonedds 0.10.2 compiled from its source
# distribution against the system's Cyclone DDS (PyPI has no 0.10 wheel
# for Debian 12's Python 3.11, and 11.x bundles a Cyclone that crashes
# 0.10.2 peers: docs/python.md).
install_python_dds() {
  local venv="${MG_PYTHON_VENV:-$PWD/build/python-venv}"
  local build_req=deploy/local/python-build-requirements.txt
  local req=deploy/local/python-requirements.txt
  # The stamp names the system library too: a new Debian Cyclone rebuilds the binding.
  local want
  want="$(cat "$build_req" "$req"; dpkg-query -W -f='${Package} ${Version}\n' cyclonedds-dev libddsc0debian)"
  venv_is_current "$venv" "$want" && return 0
  echo "tools: building $req into $venv"
  rm -rf "$venv"
  /usr/bin/python3 -m venv "$venv"
  # setup.py looks for one prefix with include/, lib/libddsc.so and bin/idlc:
  # the system's directories, as links. It records lib/libddsc.so's path in
  # the package, so the prefix lives (and goes) with the venv.
  local home="$venv/cyclonedds-home" libdir
  libdir="$(dirname "$(dpkg -L cyclonedds-dev | grep '/libddsc\.so$')")"
  mkdir "$home"
  ln -s /usr/include "$home/include"
  ln -s "$libdir" "$home/lib"
  ln -s /usr/bin "$home/bin"
  local pip=("$venv/bin/pip" --quiet --disable-pip-version-check)
  "${pip[@]}" install --no-deps -r "$build_req"
  # --no-build-isolation: built with the pinned setuptools and wheel above.
  # --no-cache-dir: a cached wheel would carry another prefix's library path.
  # --no-binary: never a prebuilt wheel, which would bring a Cyclone of its own.
  CYCLONEDDS_HOME="$home" "${pip[@]}" install --no-binary cyclonedds --no-cache-dir --no-build-isolation --no-deps -r "$req"
  "$venv/bin/pip" check >/dev/null
  printf '%s' "$want" >"$venv/.requirements"
}

# The foreign DDS client of tests/integration/run/foreign_client_test.cc:
# cyclonedds 11.0.1 from its wheel, which bundles Cyclone DDS 11, whose
# type-lookup replies crash the 0.10.2 processes of `morphogrid run` (the
# test checks that the run survives). Every dependency pinned.
install_foreign_client() {
  install_pinned "${MG_FOREIGN_VENV:-$PWD/build/foreign-venv}" deploy/local/foreign-client-requirements.txt
}

install_tools
install_python_dds
install_foreign_client
