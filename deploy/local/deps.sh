#!/usr/bin/env bash
# Installs morphogrid's build and run dependencies from Debian's packages.
# Idempotent: asks apt only for what is missing. Needs root (or sudo).
set -euo pipefail

PACKAGES=(
  cmake ninja-build g++ pkg-config ccache
  libode-dev                 # physics
  cyclonedds-dev cyclonedds-tools  # DDS transport (C API, idlc)
  libeigen3-dev              # small vector algebra in the worker
  libsqlite3-dev sqlite3     # the store
  libjemalloc-dev            # the executables' allocator (docs/performance.md, "Allocator, row binds and ground starts")
  libgtest-dev libgmock-dev  # tests
  libbenchmark-dev           # bench/
  libcli11-dev               # command line
  nlohmann-json3-dev         # genome JSON form, --json output
  libtomlplusplus-dev        # topology files
  libxxhash-dev              # content digests (XXH3-128)
  libcairo2-dev              # plot: one drawing for SVG and PNG figures
  libcpp-httplib-dev         # the dashboard's HTTP server
  libjs-three                # 3-D replay viewer (inlined into pages)
  libjs-chart.js             # dashboard fitness curves
  fonts-dejavu-core          # text in PNG figures
  chromium                   # browser tests (headless)
  chromium-driver            # browser tests: chromedriver (WebDriver)
  systemd                    # deploy tests: systemd-analyze verify of deploy/systemd/
  python3-venv               # deploy/local/tools.sh: the venv of the tests' Python tools
  python3-dev                # deploy/local/tools.sh: Python.h, to compile the Python DDS binding (docs/python.md)
  gcc                        # deploy/local/tools.sh: the C compiler of the Python DDS binding's extension
  slurm-wlm                  # deploy/slurm test: slurmctld, slurmd, sbatch/srun on a private test cluster
  munge                      # deploy/slurm test: Slurm's authentication daemon
  iproute2                   # network namespaces, veth pairs, bridges (ip): the deploy/slurm and multi-host tests
  nftables                   # multi-host test: packet loss on the namespaces' links (nft)
  mount                      # disk fault tests: mount, umount, losetup (a tmpfs and an ext4 image on a loop device)
  util-linux                 # disk fault tests: findmnt
  e2fsprogs                  # disk fault tests: mkfs.ext4, e2fsck of the ext4 image
  clang-14                   # the fuzz build (preset fuzz): the libFuzzer targets of tests/fuzz
  libclang-rt-14-dev         # the fuzz build: libFuzzer and clang's ASan/UBSan runtimes
  llvm-14                    # fuzz runs: llvm-symbolizer, so sanitizer reports name file and line
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  SUDO=""
  [[ $(id -u) -eq 0 ]] || SUDO="sudo"
  echo "deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
