#!/usr/bin/env bash
# deploy/slurm/morphogrid.sbatch on a real Slurm (Debian's slurm-wlm and
# munge, installed by deploy/local/deps.sh), made here for the test alone:
# a private munge key and daemon, a slurm.conf in a temporary directory
# (SLURM_CONF), slurmctld and two slurmd "hosts" n1 and n2.
#
# Network: every daemon sits in a network namespace of this test, each
# with its own address on a bridge that lives in a namespace of its own
# (10.77.0.0/24: ctl .1, n1 .11, n2 .12); nothing touches the host's
# network. A host name of its own (UTS namespace) and a private /etc/hosts
# (mount namespace) make n1/n2 resolve as on a cluster, so the job's DDS
# peers are `scontrol show hostnames` and DDS crosses "hosts" on eth0.
# The test's own Slurm commands run in the ctl namespace (the login node).
#
# Checks:
#   Slurm.JobRunsTopologyToTheOneHostDigest: a two-node job ends when the
#     experiment ends, with exit 0, both nodes' workers in the rounds, and
#     the digest of a one-host `morphogrid run` of the same topology.
#   Slurm.CancelledJobResumesToSameDigest: a job cancelled once some steps
#     are committed leaves a consistent, unfinished database; the same job
#     resubmitted (on n1 only, with a workers-only job joining it on n2,
#     watched by `morphogrid status` from the login namespace with the
#     job's DDS file) resumes it to the same digest.
#
# Runs as root; otherwise it is skipped (exit 77) unless MG_REQUIRE_SLURM=1.
# Every daemon, namespace and temporary file is removed at the end, also
# on failure (trap).
set -euo pipefail

SKIP=77
SOURCE_DIR=${MG_SOURCE_DIR:?MG_SOURCE_DIR: the source tree}
CLI=${MG_CLI:?MG_CLI: the morphogrid binary}
SBATCH_SCRIPT=$SOURCE_DIR/deploy/slurm/morphogrid.sbatch

say() { printf '[slurm_test %s] %s\n' "$(date -u +%H:%M:%S)" "$*"; }
fail() {
  say "FAILED: $*"
  exit 1
}

skip_or_fail() {
  if [[ "${MG_REQUIRE_SLURM:-0}" == 1 ]]; then fail "$* (MG_REQUIRE_SLURM=1)"; fi
  say "SKIPPED: $* (set MG_REQUIRE_SLURM=1 to make this a failure)"
  exit $SKIP
}

check_prerequisites() {
  [[ $(id -u) -eq 0 ]] || skip_or_fail "needs root (network namespaces, slurmd)"
  local c
  for c in munged slurmctld slurmd slurmstepd sbatch scontrol squeue scancel srun unshare nsenter ip sqlite3; do
    command -v "$c" >/dev/null || skip_or_fail "'$c' is not installed (deploy/local/deps.sh installs it)"
  done
  # slurmd 22.05 starts its cgroup plugin even with proctrack/linuxproc and
  # gives up without a cgroup filesystem (as under `ip netns exec`, which
  # mounts a sysfs of its own).
  [[ -n "$(ls -A /sys/fs/cgroup 2>/dev/null)" ]] ||
    skip_or_fail "no cgroup filesystem on /sys/fs/cgroup, which slurmd needs (run outside 'ip netns exec', which remounts /sys)"
}

# ---- waiting ----------------------------------------------------------------

# wait_until SECONDS WHAT COMMAND...: polls COMMAND until it succeeds; fails
# the test naming WHAT after SECONDS.
wait_until() {
  local limit=$1 what=$2
  shift 2
  local deadline=$((SECONDS + limit))
  until "$@"; do
    ((SECONDS < deadline)) || fail "timed out after ${limit}s waiting for $what"
    sleep 0.2
  done
}

# ---- namespaces and daemons ---------------------------------------------------

T=""
NS=mg-slurm-$$
NODES=(n1 n2)
declare -A ADDR=([ctl]=10.77.0.1 [n1]=10.77.0.11 [n2]=10.77.0.12)
DAEMON_PIDS=()
REFERENCE_PID=""

# host_cmd HOST: sets HOST_CMD to the prefix that runs a command as if on
# HOST: its network namespace, a UTS namespace named HOST and the test's
# /etc/hosts. Every link of the chain execs the next, so a daemon started
# as `"${HOST_CMD[@]}" daemon &` has the pid $!.
host_cmd() {
  HOST_CMD=(unshare --uts --mount -- bash -c 'hostname "$1" && mount --bind "$2" /etc/hosts && shift 2 && exec "$@"'
            in_host "$1" "$T/hosts" nsenter --net="/var/run/netns/$NS-$1" --)
}

# in_host HOST COMMAND...: COMMAND on HOST, in the foreground.
in_host() {
  host_cmd "$1"
  shift
  "${HOST_CMD[@]}" "$@"
}

# The test's Slurm commands, from the login namespace.
ctl() { in_host ctl env SLURM_CONF="$T/slurm.conf" "$@"; }

make_network() {
  ip netns add "$NS-br"
  ip -n "$NS-br" link add br0 type bridge
  ip -n "$NS-br" link set br0 up
  local host
  for host in ctl "${NODES[@]}"; do
    ip netns add "$NS-$host"
    ip -n "$NS-br" link add "v-$host" type veth peer name eth0 netns "$NS-$host"
    ip -n "$NS-br" link set "v-$host" master br0 up
    ip -n "$NS-$host" addr add "${ADDR[$host]}/24" dev eth0
    ip -n "$NS-$host" link set eth0 up
    ip -n "$NS-$host" link set lo up
    printf '%s %s\n' "${ADDR[$host]}" "$host" >>"$T/hosts"
  done
  printf '127.0.0.1 localhost\n' >>"$T/hosts"
}

write_slurm_conf() {
  cat >"$T/slurm.conf" <<EOF
ClusterName=mgtest
MailProg=/bin/true
SlurmctldHost=ctl(${ADDR[ctl]})
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/munge/munge.socket.2
StateSaveLocation=$T/ctld
SlurmdSpoolDir=$T/spool/%n
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd-%n.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd-%n.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
KillWait=30
MinJobAge=600
NodeName=n1 NodeAddr=${ADDR[n1]} CPUs=$(nproc) State=UNKNOWN
NodeName=n2 NodeAddr=${ADDR[n2]} CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=n1,n2 Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
}

start_munge() {
  mkdir -m 0755 "$T/munge"
  dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
  chmod 0400 "$T/munge/munge.key"
  munged --foreground --force --socket="$T/munge/munge.socket.2" --key-file="$T/munge/munge.key" \
    --pid-file="$T/munge/munged.pid" --log-file="$T/munge/munged.log" --seed-file="$T/munge/seed" \
    >"$T/munge/munged.out" 2>&1 &
  DAEMON_PIDS+=($!)
  wait_until 10 "munged's socket" test -S "$T/munge/munge.socket.2"
}

node_idle() { ctl scontrol show node "$1" 2>/dev/null | grep -q 'State=IDLE'; }

start_slurm() {
  mkdir -p "$T/ctld" "$T/spool/n1" "$T/spool/n2"
  host_cmd ctl
  "${HOST_CMD[@]}" env SLURM_CONF="$T/slurm.conf" slurmctld -D >"$T/slurmctld.out" 2>&1 &
  DAEMON_PIDS+=($!)
  local node
  for node in "${NODES[@]}"; do
    host_cmd "$node"
    "${HOST_CMD[@]}" env SLURM_CONF="$T/slurm.conf" slurmd -D -N "$node" >"$T/slurmd-$node.out" 2>&1 &
    DAEMON_PIDS+=($!)
  done
  for node in "${NODES[@]}"; do wait_until 30 "node $node idle" node_idle "$node"; done
}

# Process $1 exists and is not a zombie (inside a signal trap bash may
# reap its children only at `wait`).
running() {
  local stat
  stat=$(cat "/proc/$1/stat" 2>/dev/null) || return 1
  [[ "${stat##*) }" != Z* ]]
}

# Cancels what is left, stops the daemons, kills whatever still runs in the
# test's namespaces, removes them and the temporary directory.
cleanup() {
  local status=$? started=$SECONDS
  set +e
  trap - EXIT
  ((status == 0)) || say "cleaning up after a failure"
  if [[ -n "$T" && -f "$T/slurm.conf" ]] && ((${#DAEMON_PIDS[@]})); then
    # Bounded: with munged gone, scancel retries for a long time.
    host_cmd ctl
    timeout 10 "${HOST_CMD[@]}" env SLURM_CONF="$T/slurm.conf" scancel --full --signal=KILL --partition=test >/dev/null 2>&1
    local until=$((SECONDS + 10))
    while [[ -n "$(timeout 5 "${HOST_CMD[@]}" env SLURM_CONF="$T/slurm.conf" squeue -h -o %i 2>/dev/null)" ]] &&
      ((SECONDS < until)); do sleep 0.2; done
  fi
  if [[ -n "$REFERENCE_PID" ]]; then
    kill -TERM "$REFERENCE_PID" 2>/dev/null
    wait "$REFERENCE_PID" 2>/dev/null
  fi
  # In the reverse order of their start: the slurmd, then slurmctld, then
  # munged, so that none waits on one already gone.
  local i pid host deadline
  for ((i = ${#DAEMON_PIDS[@]} - 1; i >= 0; i--)); do
    pid=${DAEMON_PIDS[$i]}
    kill -TERM "$pid" 2>/dev/null
    deadline=$((SECONDS + 10))
    while running "$pid" && ((SECONDS < deadline)); do sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  ((status == 0)) || say "daemons stopped in $((SECONDS - started))s"
  for host in ctl "${NODES[@]}" br; do
    for pid in $(ip netns pids "$NS-$host" 2>/dev/null); do kill -KILL "$pid" 2>/dev/null; done
    ip netns del "$NS-$host" 2>/dev/null
  done
  if ((status != 0)) && [[ -n "$T" ]]; then
    local f
    for f in "$T"/*.log "$T"/run-*/*.log "$T"/jobs/*.out; do
      [[ -f "$f" ]] && { say "---- $f"; tail -n 40 "$f"; }
    done
  fi
  [[ -n "$T" ]] && rm -rf "$T"
  exit "$status"
}

# ---- jobs -------------------------------------------------------------------

job_field() { ctl scontrol show job -o "$1" | tr ' ' '\n' | sed -n "s/^$2=//p"; }
job_gone() { [[ -z "$(ctl squeue -h -j "$1" -o %T 2>/dev/null)" ]]; }
job_running() { [[ "$(job_field "$1" JobState)" == RUNNING ]]; }

# submit RUN_NAME SBATCH_OPTION... -- ENV=VALUE...: prints the job id.
submit() {
  local name=$1
  shift
  local opts=()
  while [[ $1 != -- ]]; do opts+=("$1") && shift; done
  shift
  mkdir -p "$T/jobs"
  ctl env "$@" MG_BIN="$CLI" MG_RUN_DIR="$T/run-$name" MG_DDS_INTERFACE=eth0 MG_PROCS=1 \
    MG_COORDINATOR_IDENTITY="$T/pki/identities/coord" MG_WORKER_IDENTITY="$T/pki/identities/slurm" \
    sbatch --parsable --chdir="$T" --output="$T/jobs/$name.out" --job-name="mg-$name" "${opts[@]}" \
    "$SBATCH_SCRIPT"
}

committed_rounds() { sqlite3 -readonly "$1" "SELECT count(*) FROM rounds WHERE kind = 'round'" 2>/dev/null || echo 0; }
at_least_rounds() { (($(committed_rounds "$1") >= $2)); }
digest() { "$CLI" digest --db "$1"; }

# A wall time [HH:]MM:SS from scontrol, in seconds.
run_seconds() {
  local t=$1 s=0 part
  IFS=: read -ra parts <<<"${t#*-}"
  for part in "${parts[@]}"; do s=$((s * 60 + 10#$part)); done
  echo "$s"
}

# ---- the topology -------------------------------------------------------------

# tests/data/two_tier.toml: two walking replicas promote into a pool, a
# Tier-2 light-following ground with vision starts from it.
write_topology() {
  local text
  text=$(<"$SOURCE_DIR/tests/data/two_tier.toml")
  text=${text//'{{name}}'/slurm-test}
  text=${text//'{{seed}}'/11}
  text=${text//'{{walk}}'/$'replicas = 2\npopulation = 8\ntournaments = 60\neval_seconds = 1'}
  text=${text//'{{more_grounds}}'/}
  text=${text//'{{vision}}'/'"svd", "sva"'}
  text=${text//'{{follow}}'/$'population = 8\ntournaments = 40\neval_seconds = 1'}
  text=${text//'{{light}}'/'start_distance = 5.0, sensing_radius = 10.0'}
  [[ "$text" != *'{{'* ]] || fail "two_tier.toml: a placeholder without a value"
  printf '%s\n' "$text" >"$T/slurm-test.toml"
}

# The job's DDS Security identities (docs/security.md): the coordinator's,
# the workers' (every node's worker serves as "slurm"), an observer's for
# the login node.
make_identities() {
  local pki=$SOURCE_DIR/deploy/security/morphogrid-pki.sh
  "$pki" init "$T/pki" >/dev/null || fail "morphogrid-pki.sh init"
  "$pki" identity "$T/pki" coordinator coord >/dev/null || fail "morphogrid-pki.sh identity coordinator"
  "$pki" identity "$T/pki" worker slurm >/dev/null || fail "morphogrid-pki.sh identity worker"
  "$pki" identity "$T/pki" observer obs >/dev/null || fail "morphogrid-pki.sh identity observer"
}

# ---- the checks ---------------------------------------------------------------

job_runs_topology_to_the_one_host_digest() {
  local job
  job=$(submit full --nodes=2 -- MG_DB="$T/full.db" MG_TOPOLOGY="$T/slurm-test.toml")
  say "job $job: two nodes, database full.db"
  wait_until 100 "job $job to end" job_gone "$job"
  [[ "$(job_field "$job" JobState)" == COMPLETED ]] || fail "job $job ended $(job_field "$job" JobState)"
  [[ "$(job_field "$job" ExitCode)" == 0:0 ]] || fail "job $job exit code $(job_field "$job" ExitCode)"
  local wall
  wall=$(job_field "$job" RunTime)
  say "Slurm job wall time: $wall ($(run_seconds "$wall") s) for the whole experiment on two nodes"
  local node
  for node in "${NODES[@]}"; do
    (($(sqlite3 -readonly "$T/full.db" "SELECT count(*) FROM rounds WHERE worker LIKE 'slurm.$node.%'") > 0)) ||
      fail "no round evaluated by the worker on $node"
  done
  wait "$REFERENCE_PID" || fail "the one-host morphogrid run failed"
  REFERENCE_PID=""
  [[ "$(digest "$T/full.db")" == "$(digest "$T/reference.db")" ]] ||
    fail "digest of the Slurm job differs from the one-host run"
  say "PASS Slurm.JobRunsTopologyToTheOneHostDigest"
}

# The login node's view: `morphogrid status` with the workers-only job's
# DDS file (its peers: both jobs' nodes) hears the coordinator's grounds
# and two live workers, n1's and n2's.
status_sees_two_workers() {
  local out
  out=$(ctl env CYCLONEDDS_URI="file://$T/run-extra/dds.xml" MORPHOGRID_SECURITY="$T/pki/identities/obs" \
    "$CLI" status --json --wait 1 2>/dev/null) || return 1
  [[ $(grep -c '"alive": true' <<<"$out") -ge 2 && "$out" == *'"label": "walk#'* ]]
}

cancelled_job_resumes_to_same_digest() {
  local db=$T/resumed.db job
  job=$(submit cancel --nodes=2 -- MG_DB="$db" MG_TOPOLOGY="$T/slurm-test.toml")
  say "job $job: two nodes, database resumed.db, to be cancelled"
  wait_until 60 "job $job to commit 10 rounds" at_least_rounds "$db" 10
  ctl scancel "$job"
  wait_until 45 "cancelled job $job to end" job_gone "$job"
  [[ "$(job_field "$job" JobState)" == CANCELLED ]] || fail "job $job ended $(job_field "$job" JobState)"
  grep -q "coordinator exited with status 130" "$T/jobs/cancel.out" || fail "the coordinator did not stop with 130 on scancel"
  [[ "$(sqlite3 -readonly "$db" "SELECT status FROM experiments")" == running ]] ||
    fail "the cancelled experiment is not left running (unfinished)"
  local before
  before=$(sqlite3 -readonly "$db" "SELECT max(rowid) FROM rounds")
  say "cancelled after $(committed_rounds "$db") committed rounds"

  local again extra
  again=$(submit resume --nodes=1 --nodelist=n1 -- MG_DB="$db" MG_TOPOLOGY="$T/slurm-test.toml")
  extra=$(submit extra --nodes=1 --nodelist=n2 --dependency="after:$again" -- MG_MODE=workers MG_JOIN="$again" MG_JOIN_POLL=1)
  say "job $again resubmitted on n1, job $extra: workers only on n2"
  wait_until 60 "the login node's status to show both workers" status_sees_two_workers
  wait_until 100 "job $again to end" job_gone "$again"
  wait_until 30 "workers-only job $extra to end" job_gone "$extra"
  [[ "$(job_field "$again" ExitCode)" == 0:0 ]] || fail "job $again exit code $(job_field "$again" ExitCode)"
  [[ "$(job_field "$extra" ExitCode)" == 0:0 ]] || fail "job $extra exit code $(job_field "$extra" ExitCode)"
  grep -q 'resuming experiment' "$T/run-resume/coordinator.log" || fail "job $again did not resume the experiment"
  (($(sqlite3 -readonly "$db" "SELECT count(*) FROM rounds WHERE worker LIKE 'slurm.n2.%' AND rowid > $before") > 0)) ||
    fail "the workers-only job evaluated no round"
  [[ "$(digest "$db")" == "$(digest "$T/reference.db")" ]] || fail "resumed digest differs from the one-host run"
  say "PASS Slurm.CancelledJobResumesToSameDigest"
}

main() {
  check_prerequisites
  T=$(mktemp -d /tmp/mg-slurm.XXXXXX)
  chmod 0755 "$T"
  trap cleanup EXIT
  trap 'exit 1' TERM INT
  write_topology
  make_identities
  # The reference, on this host in one process, while the cluster starts.
  "$CLI" run "$T/slurm-test.toml" --db "$T/reference.db" --workers 0 --quiet --no-figures >"$T/reference.log" 2>&1 &
  REFERENCE_PID=$!
  make_network
  write_slurm_conf
  start_munge
  start_slurm
  say "cluster up: slurmctld on ctl, slurmd on ${NODES[*]} (namespaces $NS-*)"
  job_runs_topology_to_the_one_host_digest
  cancelled_job_resumes_to_same_digest
  say "all checks passed in ${SECONDS}s"
}

[[ "${BASH_SOURCE[0]}" != "$0" ]] || main "$@"
