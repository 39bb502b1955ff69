#!/usr/bin/env bash
#SBATCH --job-name=morphogrid
#SBATCH --exclusive
#SBATCH --output=morphogrid-%j.out
#
# morphogrid on a Slurm allocation: one coordinator on the allocation's
# first node, one `morphogrid worker` on every node, Cyclone DDS between
# them, the SQLite database on the shared filesystem (docs/deploy.md,
# "2. Slurm").
#
#   MG_DB=/shared/study.db sbatch -N 4 deploy/slurm/morphogrid.sbatch experiments/demo.toml
#
# Resubmit the same command to resume. The topology goes to the
# coordinator as its positional argument, `morphogrid coordinator --db DB
# TOPOLOGY`: the first job submits it into the database, every later job
# finds its text already stored and resumes it, and each job ends when the
# experiment's work is done. (A `--serve` coordinator fed by `morphogrid
# submit` would instead create a second experiment on every resubmission.)
#
# Job shape:
#   - the DDS configuration is written per job by `morphogrid dds-config
#     --peers <the job's nodes>` into the run directory (shared), and every
#     process gets it as CYCLONEDDS_URI;
#   - one worker step per node (`srun --exact`, all the job's CPUs there);
#   - the coordinator in this script, on the first node (it mostly waits
#     for results and commits, beside that node's worker);
#   - when the coordinator exits, the worker steps get SIGTERM (they finish
#     the batches in hand and withdraw) and the job exits with the
#     coordinator's status: 0 done, 1 failed, 2 bad input, 130 stopped;
#   - should every worker step exit while the coordinator runs (no
#     binary on the nodes, evaluators that keep dying), the coordinator is
#     stopped after its commit and the job exits 1;
#   - scancel sends SIGTERM to this script, the coordinator and every step:
#     the coordinator commits the step in progress and exits 130, the
#     database stays consistent, and a resubmission resumes. (srun answers
#     SIGTERM by killing its tasks: the workers may be killed instead of
#     draining, which loses nothing, and is why the coordinator is not an
#     srun step.) Slurm's KillWait must exceed the time the coordinator
#     needs to finish a commit (well under a second; KillWait defaults to 30 s).
#
# Workers-only mode (MG_MODE=workers, MG_JOIN=<job id of a running
# experiment job>): more workers for a running experiment, from a second
# allocation. Its DDS peers are its own nodes and those of the joined job;
# it ends when the joined job ends (checked every MG_JOIN_POLL seconds), or
# on scancel.
#
# Settings (environment variables; sbatch passes the submitting shell's
# environment to the job):
#   MG_BIN            morphogrid binary, on the shared filesystem or installed
#                     on every node. Default: `morphogrid` from PATH.
#   MG_TOPOLOGY       topology file (TOML). Default: the script's first
#                     argument. Required unless MG_MODE=workers.
#   MG_DB             database file on the shared filesystem. Default:
#                     $SLURM_SUBMIT_DIR/<topology file stem>.db (as `morphogrid run`).
#   MG_PROCS          evaluator processes per worker. Default: the node's
#                     CPUs in the allocation (SLURM_CPUS_ON_NODE).
#   MG_DDS_INTERFACE  network interface for DDS, a name (ib0) or one of its
#                     addresses. Default: none (Cyclone DDS picks one).
#   MG_DDS_DOMAIN     DDS domain id for every process of the job. Default:
#                     none (the configuration's, 0).
#   MG_RUN_DIR        where the DDS file and the logs go, on the shared
#                     filesystem. Default: $SLURM_SUBMIT_DIR/morphogrid-$SLURM_JOB_ID.
#   MG_MODE           `experiment` (default) or `workers`.
#   MG_JOIN           workers mode: the experiment job's id.
#   MG_JOIN_POLL      workers mode: seconds between checks of the joined job. Default: 10.
#   MG_STOP_WAIT      seconds to wait for the worker steps to exit after
#                     SIGTERM before they are killed. Default: 90 (the
#                     worker's --drain-timeout is 60).
#   MG_COORDINATOR_IDENTITY, MG_WORKER_IDENTITY
#                     DDS Security (docs/security.md): identity directories
#                     on the shared filesystem made by deploy/security/
#                     morphogrid-pki.sh (roles coordinator and worker); the
#                     workers serve under the worker identity's name.
#                     Required, unless MG_INSECURE=1 (a private network
#                     where every host is trusted).
#   MG_COORDINATOR_ARGS, MG_WORKER_ARGS, MG_DDS_ARGS
#                     extra options of `coordinator`, `worker` and
#                     `dds-config`, split on white space (e.g.
#                     MG_COORDINATOR_ARGS="--http 127.0.0.1:8080", MG_DDS_ARGS="--mtu 9000").
set -uo pipefail

log() { printf '%s morphogrid.sbatch: %s\n' "$(date -u +%H:%M:%S)" "$*"; }
die() { log "error: $*" >&2; exit 2; }

# ---- settings ---------------------------------------------------------------

read_settings() {
  [[ -n "${SLURM_JOB_ID:-}" ]] || die "not inside a Slurm job: submit with sbatch"
  MG_BIN=${MG_BIN:-morphogrid}
  MG_MODE=${MG_MODE:-experiment}
  MG_TOPOLOGY=${MG_TOPOLOGY:-${1:-}}
  MG_JOIN_POLL=${MG_JOIN_POLL:-10}
  MG_STOP_WAIT=${MG_STOP_WAIT:-90}
  MG_RUN_DIR=$(realpath -m "${MG_RUN_DIR:-${SLURM_SUBMIT_DIR:-$PWD}/morphogrid-$SLURM_JOB_ID}")
  command -v "$MG_BIN" >/dev/null || die "MG_BIN: no executable '$MG_BIN'"
  MG_BIN=$(command -v "$MG_BIN")
  case "$MG_MODE" in
    experiment)
      [[ -n "$MG_TOPOLOGY" ]] || die "MG_TOPOLOGY: not set (or give the topology file as the script's argument)"
      [[ -r "$MG_TOPOLOGY" ]] || die "MG_TOPOLOGY: cannot read '$MG_TOPOLOGY'"
      MG_TOPOLOGY=$(realpath "$MG_TOPOLOGY")
      local stem
      stem=$(basename "$MG_TOPOLOGY")
      MG_DB=$(realpath -m "${MG_DB:-${SLURM_SUBMIT_DIR:-$PWD}/${stem%.*}.db}")
      ;;
    workers)
      [[ "${MG_JOIN:-}" =~ ^[0-9]+$ ]] || die "MG_JOIN: the experiment job's id is needed in workers mode, got '${MG_JOIN:-}'"
      ;;
    *) die "MG_MODE: must be 'experiment' or 'workers', got '$MG_MODE'" ;;
  esac
  [[ "$MG_JOIN_POLL" =~ ^[0-9]+$ && "$MG_JOIN_POLL" -ge 1 ]] || die "MG_JOIN_POLL: seconds >= 1, got '$MG_JOIN_POLL'"
  [[ -z "${MG_PROCS:-}" || "$MG_PROCS" =~ ^[1-9][0-9]*$ ]] || die "MG_PROCS: a positive number, got '$MG_PROCS'"
  [[ "$MG_STOP_WAIT" =~ ^[0-9]+$ ]] || die "MG_STOP_WAIT: whole seconds, got '$MG_STOP_WAIT'"
  DOMAIN_ARGS=()
  if [[ -n "${MG_DDS_DOMAIN:-}" ]]; then
    [[ "$MG_DDS_DOMAIN" =~ ^[0-9]+$ ]] || die "MG_DDS_DOMAIN: a domain id, got '$MG_DDS_DOMAIN'"
    DOMAIN_ARGS=(--domain "$MG_DDS_DOMAIN")
  fi
  read -ra COORDINATOR_ARGS <<<"${MG_COORDINATOR_ARGS:-}"
  read -ra WORKER_ARGS <<<"${MG_WORKER_ARGS:-}"
  if [[ "${MG_INSECURE:-0}" != 1 ]]; then
    [[ -n "${MG_WORKER_IDENTITY:-}" ]] ||
      die "MG_WORKER_IDENTITY: no identity for the workers (docs/security.md), or set MG_INSECURE=1"
    WORKER_ARGS+=(--security "$(realpath "$MG_WORKER_IDENTITY")")
    if [[ "$MG_MODE" == experiment ]]; then
      [[ -n "${MG_COORDINATOR_IDENTITY:-}" ]] ||
        die "MG_COORDINATOR_IDENTITY: no identity for the coordinator (docs/security.md), or set MG_INSECURE=1"
      COORDINATOR_ARGS+=(--security "$(realpath "$MG_COORDINATOR_IDENTITY")")
    fi
  fi
  read -ra DDS_ARGS <<<"${MG_DDS_ARGS:-}"
}

# The allocation's nodes, and per node its CPUs (SLURM_JOB_CPUS_PER_NODE
# reads like "4(x2),2").
read_nodes() {
  mapfile -t NODES < <(scontrol show hostnames "$SLURM_JOB_NODELIST")
  ((${#NODES[@]})) || die "SLURM_JOB_NODELIST: no nodes in '${SLURM_JOB_NODELIST:-}'"
  NODE_CPUS=()
  local part count times
  IFS=, read -ra parts <<<"${SLURM_JOB_CPUS_PER_NODE:-}"
  for part in "${parts[@]}"; do
    count=${part%%(*}
    times=1
    [[ "$part" == *"(x"* ]] && times=${part##*(x} && times=${times%)}
    while ((times-- > 0)); do NODE_CPUS+=("$count"); done
  done
  ((${#NODE_CPUS[@]} == ${#NODES[@]})) ||
    die "SLURM_JOB_CPUS_PER_NODE '${SLURM_JOB_CPUS_PER_NODE:-}' does not match the ${#NODES[@]} nodes"
}

# ---- DDS configuration --------------------------------------------------------

# Unicast discovery among the peers given (the job's nodes, plus in workers
# mode the joined job's), on MG_DDS_INTERFACE when set.
write_dds_config() {
  local peers=("$@")
  local args=(dds-config --peers "${peers[*]}" --out "$DDS_FILE")
  [[ -n "${MG_DDS_INTERFACE:-}" ]] && args+=(--interface "$MG_DDS_INTERFACE")
  [[ -n "${MG_DDS_DOMAIN:-}" ]] && args+=(--domain "$MG_DDS_DOMAIN")
  "$MG_BIN" "${args[@]}" "${DDS_ARGS[@]}" || die "morphogrid ${args[*]} ${DDS_ARGS[*]} failed"
  export CYCLONEDDS_URI="file://$DDS_FILE"
}

# The nodes of job $1 (empty when it is not known any more).
job_nodes() {
  local list
  list=$(scontrol show job -o "$1" 2>/dev/null | tr ' ' '\n' | sed -n 's/^NodeList=//p')
  [[ -n "$list" && "$list" != "(null)" ]] && scontrol show hostnames "$list"
}

# The state of job $1 (RUNNING, COMPLETED, ...), empty when unknown.
job_state() {
  scontrol show job -o "$1" 2>/dev/null | tr ' ' '\n' | sed -n 's/^JobState=//p'
}

# ---- steps ------------------------------------------------------------------

WORKER_PIDS=()
STOPPING=0

start_workers() {
  local i node procs
  for i in "${!NODES[@]}"; do
    node=${NODES[$i]}
    procs=${MG_PROCS:-${NODE_CPUS[$i]}}
    srun --exact --nodes=1 --ntasks=1 --cpus-per-task="${NODE_CPUS[$i]}" --nodelist="$node" \
      --job-name=mg-worker --output="$MG_RUN_DIR/worker-$node.log" \
      "$MG_BIN" worker --procs "$procs" "${DOMAIN_ARGS[@]}" "${WORKER_ARGS[@]}" &
    WORKER_PIDS+=($!)
    log "worker on $node: $procs evaluator processes, log $MG_RUN_DIR/worker-$node.log"
  done
}

# The coordinator runs in this script (the batch step, on the first node),
# not as an srun step: srun answers a SIGTERM, which scancel sends to the
# whole batch step, by SIGKILLing its tasks, and the coordinator must be
# let finish its commit.
start_coordinator() {
  "$MG_BIN" coordinator --db "$MG_DB" "${DOMAIN_ARGS[@]}" "${COORDINATOR_ARGS[@]}" "$MG_TOPOLOGY" \
    >"$MG_RUN_DIR/coordinator.log" 2>&1 &
  COORDINATOR_PID=$!
  log "coordinator on $(hostname), pid $COORDINATOR_PID: log $MG_RUN_DIR/coordinator.log"
}

# Waits for process $1 (a child), through signals that interrupt `wait`;
# sets WAITED to its exit status.
wait_for() {
  while true; do
    wait "$1"
    WAITED=$?
    kill -0 "$1" 2>/dev/null || return 0
  done
}

# SIGTERM to the worker steps (they drain and exit 0), then waits. `scancel
# --signal` without --full reaches the job's steps, not this batch step
# (where the coordinator runs), and goes to the tasks themselves. After
# MG_STOP_WAIT seconds the steps are ended through srun.
stop_workers() {
  if any_alive "${WORKER_PIDS[@]}"; then
    log "stopping the workers"
    scancel --signal=TERM "$SLURM_JOB_ID" || log "scancel --signal=TERM $SLURM_JOB_ID failed"
    local deadline=$((SECONDS + MG_STOP_WAIT))
    while any_alive "${WORKER_PIDS[@]}" && ((SECONDS < deadline)); do sleep 1; done
    if any_alive "${WORKER_PIDS[@]}"; then
      log "worker steps still running after ${MG_STOP_WAIT}s: ending them"
      kill -TERM "${WORKER_PIDS[@]}" 2>/dev/null
      deadline=$((SECONDS + 10))
      while any_alive "${WORKER_PIDS[@]}" && ((SECONDS < deadline)); do sleep 1; done
      kill -KILL "${WORKER_PIDS[@]}" 2>/dev/null
    fi
  fi
  local pid
  for pid in "${WORKER_PIDS[@]}"; do wait_for "$pid"; done
}

# Waits for the coordinator. Should every worker step exit first (a node
# without MG_BIN, evaluators that keep dying), no work could be done: the
# coordinator is stopped after its last commit and the job fails.
supervise() {
  WORKERS_GONE=0
  while kill -0 "$COORDINATOR_PID" 2>/dev/null; do
    if ((!WORKERS_GONE)) && ! any_alive "${WORKER_PIDS[@]}"; then
      WORKERS_GONE=1
      log "every worker step has exited (see the worker logs): stopping the coordinator"
      kill -TERM "$COORDINATOR_PID" 2>/dev/null
    fi
    wait -n 2>/dev/null
  done
  wait_for "$COORDINATOR_PID"
}

any_alive() {
  local pid
  for pid in "$@"; do kill -0 "$pid" 2>/dev/null && return 0; done
  return 1
}

# scancel signals every process of the job, the coordinator included; a
# SIGTERM to this script alone (scancel --batch, sbatch --signal=B:TERM@S)
# is passed on to it. Either way the script then waits for its last commit.
on_stop() {
  ((STOPPING)) && return
  STOPPING=1
  log "SIGTERM: waiting for the coordinator's last commit"
  [[ -n "${COORDINATOR_PID:-}" ]] && kill -TERM "$COORDINATOR_PID" 2>/dev/null
}

# ---- modes ------------------------------------------------------------------

run_experiment() {
  write_dds_config "${NODES[@]}"
  log "database $MG_DB"
  log "topology $MG_TOPOLOGY"
  log "DDS configuration $DDS_FILE (peers ${NODES[*]})"
  log "watch: CYCLONEDDS_URI=file://$DDS_FILE $MG_BIN watch ${DOMAIN_ARGS[*]}"
  start_workers
  start_coordinator
  supervise
  local status=$WAITED
  log "coordinator exited with status $status"
  stop_workers
  ((WORKERS_GONE && status == 130)) && status=1
  log "done: status $status; $(grep -h '^database .*: digest' "$MG_RUN_DIR/coordinator.log" | tail -n 1)"
  exit "$status"
}

run_workers() {
  local joined
  mapfile -t joined < <(job_nodes "$MG_JOIN")
  ((${#joined[@]})) || die "MG_JOIN: job $MG_JOIN has no nodes (not running?)"
  write_dds_config "${NODES[@]}" "${joined[@]}"
  log "joining job $MG_JOIN on ${joined[*]}"
  log "DDS configuration $DDS_FILE (peers ${NODES[*]} ${joined[*]})"
  start_workers
  local state
  while ((!STOPPING)); do
    state=$(job_state "$MG_JOIN")
    [[ "$state" == RUNNING || "$state" == SUSPENDED ]] || { log "job $MG_JOIN is ${state:-gone}"; break; }
    any_alive "${WORKER_PIDS[@]}" || { log "every worker step has exited"; break; }
    sleep "$MG_JOIN_POLL" &
    wait $! 2>/dev/null
  done
  stop_workers
  exit 0
}

main() {
  read_settings "$@"
  read_nodes
  mkdir -p "$MG_RUN_DIR" || die "MG_RUN_DIR: cannot create '$MG_RUN_DIR'"
  DDS_FILE=$MG_RUN_DIR/dds.xml
  log "job $SLURM_JOB_ID, mode $MG_MODE, nodes ${NODES[*]}, run directory $MG_RUN_DIR"
  trap on_stop TERM INT
  case "$MG_MODE" in
    experiment) run_experiment ;;
    workers) run_workers ;;
  esac
}

main "$@"
