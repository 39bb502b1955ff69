#!/bin/sh
# Installs the Debian packages named in the given lists (one a line, # for
# comments) that are not installed yet. When every one is already there,
# apt is not asked anything: the image then builds without a network, on a
# base image that has them (deploy/container/offline.sh).
set -eu
missing=""
for p in $(sed 's/#.*//' "$@"); do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "installing:$missing"
  apt-get update
  # shellcheck disable=SC2086  # one word per package
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $missing
  rm -rf /var/lib/apt/lists/*
else
  echo "every package is installed already"
fi
