#!/usr/bin/env bash
# Builds deploy/container/Containerfile with podman and no image registry:
# the base images are Debian 12 root filesystems made by mmdebstrap from
# Debian's package mirror, with the Containerfile's packages already in
# them, so the build itself runs with --network none.
#
#   deploy/container/offline.sh setup          # tools, podman settings, base images
#   deploy/container/offline.sh build TAG [OPTIONS]  # the image, e.g. morphogrid:0.1.0
#   deploy/container/offline.sh podman ARGS... # podman with the same settings
#   deploy/container/offline.sh systemd-base   # prints a runtime image with systemd as init
#
# Podman keeps its images in $MG_PODMAN_DIR (default
# ${XDG_CACHE_HOME:-$HOME/.cache}/morphogrid-podman), apart from the
# system's. A base image is made again only when its package list
# changes (its tag is a hash of the list); MG_FRESH_BASE=1 forces it.
# Needs root (mmdebstrap, podman, apt-get).
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
SRC="$(cd "$HERE/../.." && pwd)"
STATE="${MG_PODMAN_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/morphogrid-podman}"

# Measured on Debian 12 in a sandbox without CAP_SYS_RESOURCE: podman's
# default crun is not installed (runc is), and runc cannot start a
# container unless its nofile and nproc limits are named here and are low
# enough not to need raising (podman's defaults are higher; nproc 32768
# started where 65536 and the shell's hard limit did not). No build step
# uses a network.
write_conf() {
  mkdir -p "$STATE"
  local nofile nproc
  nofile="$(ulimit -Hn)"; nproc="$(ulimit -Hu)"
  [[ "$nofile" == unlimited || "$nofile" -gt 65536 ]] && nofile=65536
  [[ "$nproc" == unlimited || "$nproc" -gt 32768 ]] && nproc=32768
  cat > "$STATE/containers.conf" <<CONF
[containers]
default_ulimits = ["nofile=$nofile:$nofile", "nproc=$nproc:$nproc"]
netns = "none"
[engine]
runtime = "runc"
cgroup_manager = "cgroupfs"
events_logger = "file"
CONF
}

podman_() {
  CONTAINERS_CONF="$STATE/containers.conf" podman --root "$STATE/storage" --runroot "$STATE/run" "$@"
}

install_tools() {
  local missing=()
  for p in podman runc mmdebstrap uidmap; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "offline: installing ${missing[*]}"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

packages() { sed 's/#.*//' "$@" | tr -s ' \n' ',' | sed 's/^,//; s/,$//'; }

# base_image NAME LIST...: a Debian 12 image with the packages of the
# lists, tagged with their hash; prints its name.
base_image() {
  local name="$1"; shift
  local list; list="$(packages "$@")"
  local tag; tag="$(printf '%s' "$list" | sha256sum | cut -c1-16)"
  local image="localhost/$name:$tag"
  if [[ "${MG_FRESH_BASE:-0}" != 1 ]] && podman_ image exists "$image"; then
    echo "$image"; return
  fi
  local tar="$STATE/$name.tar"
  # The variant apt (essential packages and apt) plus passwd (useradd),
  # the packages of the lists, and nothing else.
  mmdebstrap --quiet --variant=apt --include="passwd,$list" \
    --customize-hook='rm -rf "$1"/var/lib/apt/lists/* "$1"/var/cache/apt/*.bin' \
    bookworm "$tar" >&2
  podman_ import --change 'CMD ["/bin/bash"]' "$tar" "$image" >&2
  rm -f "$tar"
  echo "$image"
}

setup() {
  install_tools
  write_conf
  base_image morphogrid-build-base "$HERE/build-packages.txt" "$HERE/runtime-packages.txt" > "$STATE/build-base"
  base_image morphogrid-runtime-base "$HERE/runtime-packages.txt" > "$STATE/runtime-base"
  echo "offline: base images $(cat "$STATE/build-base") $(cat "$STATE/runtime-base")"
}

build() {
  local tag="$1"; shift
  [[ -s "$STATE/build-base" && -s "$STATE/runtime-base" ]] || { echo "offline: run '$0 setup' first" >&2; exit 2; }
  podman_ build --network none --pull=never \
    --build-arg BUILD_BASE="$(cat "$STATE/build-base")" \
    --build-arg RUNTIME_BASE="$(cat "$STATE/runtime-base")" \
    -f "$SRC/deploy/container/Containerfile" -t "$tag" "$@" "$SRC"
}

case "${1:-}" in
  setup) setup ;;
  systemd-base) install_tools; write_conf; base_image morphogrid-systemd-base "$HERE/runtime-packages.txt" "$HERE/systemd-packages.txt" ;;
  build) [[ $# -ge 2 ]] || { echo "usage: $0 build TAG [podman build options]" >&2; exit 2; }; shift; build "$@" ;;
  podman) shift; write_conf; podman_ "$@" ;;
  *) echo "usage: $0 setup | build TAG [OPTIONS] | podman ARGS... | systemd-base" >&2; exit 2 ;;
esac
