#!/usr/bin/env bash
# A real single-node Slurm cluster for tests, as root in a container without systemd.
#
#   bash scripts/slurm/local-cluster.sh start    # munged + slurmctld + slurmd; waits for the node to be idle
#   eval "$(bash scripts/slurm/local-cluster.sh env)"   # export SLURM_CONF for sbatch/squeue/sinfo
#   bash scripts/slurm/local-cluster.sh status   # daemons and sinfo; exit 0 only when the node is up
#   bash scripts/slurm/local-cluster.sh stop     # kill the daemons, remove the state folder
#
# Everything (munge key, socket and logs, slurm.conf, state and spool folders) lives in one folder,
# $TOUGHNESS_SLURM_DIR (default /tmp/toughness-slurm, no spaces); nothing under /etc or /run is written, and
# the client tools find the cluster only through SLURM_CONF=$TOUGHNESS_SLURM_DIR/slurm.conf.
# Ports: $TOUGHNESS_SLURM_PORT (slurmctld, default 6817) and the next one (slurmd). One node named
# after `hostname -s`, with the CPUs and memory `slurmd -C` reports; no cgroups (proctrack/linuxproc,
# task/none), no accounting. `start` and `stop` are idempotent. Needs: slurm-wlm munge (Debian).
set -euo pipefail

DIR=${TOUGHNESS_SLURM_DIR:-/tmp/toughness-slurm}
PORT=${TOUGHNESS_SLURM_PORT:-6817}
CONF="$DIR/slurm.conf"
TIMEOUT=${TOUGHNESS_SLURM_TIMEOUT:-60}
export SLURM_CONF="$CONF"

die() {
  echo "local-cluster: $1" >&2
  for log in "${@:2}"; do
    [ -f "$log" ] && { echo "--- last lines of $log:" >&2; tail -n 20 "$log" >&2; }
  done
  exit 1
}
# a process that is there and not a zombie (a container's init may be slow to reap the daemons)
running() { local st; st=$(ps -o stat= -p "$1" 2>/dev/null) && [[ "$st" != Z* ]]; }
alive() { [ -f "$DIR/$1.pid" ] && running "$(cat "$DIR/$1.pid")"; }
kill_tree() {
  local child
  for child in $(pgrep -P "$1" 2>/dev/null || true); do kill_tree "$child"; done
  kill -9 "$1" 2>/dev/null || true
}
up() { case "$1" in idle* | mixed* | alloc* | completing*) return 0 ;; *) return 1 ;; esac; }
node_state() { sinfo -h -N -o '%T' 2>/dev/null | head -n 1 || true; }

start_munge() {
  alive munged && return 0
  mkdir -p "$DIR/munge"
  chmod 755 "$DIR" "$DIR/munge"   # munged warns unless everyone may reach its socket
  if [ ! -s "$DIR/munge/munge.key" ]; then
    dd if=/dev/urandom of="$DIR/munge/munge.key" bs=1024 count=1 status=none
    chmod 400 "$DIR/munge/munge.key"
  fi
  # munged refuses to run as root without --force (and warns about it)
  munged --force --key-file="$DIR/munge/munge.key" --socket="$DIR/munge/munge.socket" \
    --pid-file="$DIR/munged.pid" --log-file="$DIR/munged.log" --seed-file="$DIR/munge/munged.seed" \
    >>"$DIR/munged.log" 2>&1 || die "munged did not start" "$DIR/munged.log"
  for _ in $(seq 50); do [ -S "$DIR/munge/munge.socket" ] && return 0; sleep 0.1; done
  die "munged started but its socket $DIR/munge/munge.socket did not appear" "$DIR/munged.log"
}

write_conf() {
  local host node
  host=$(hostname -s 2>/dev/null || echo localhost)
  # slurmd -C prints "NodeName=<host> CPUs=.. Boards=.. SocketsPerBoard=.. ... RealMemory=.." for this machine
  node=$(slurmd -C | head -n 1 | sed -e "s/^NodeName=[^ ]*//")
  mkdir -p "$DIR/state" "$DIR/spool"
  cat >"$CONF" <<EOF
ClusterName=toughness-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$DIR/munge/munge.socket
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/slurmctld.log
SlurmdLogFile=$DIR/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
MailProg=/bin/true
SwitchType=switch/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
ReturnToService=2
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0,sched_interval=1,bf_interval=1
MinJobAge=3600
InactiveLimit=0
KillWait=5
Waittime=0
NodeName=$host NodeAddr=127.0.0.1$node State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
}

start() {
  local tool
  for tool in munged slurmctld slurmd sinfo; do
    command -v "$tool" >/dev/null || die "$tool missing (apt-get install -y --no-install-recommends slurm-wlm munge)"
  done
  [ "$(id -u)" -eq 0 ] || die "must run as root (SlurmdUser=root)"
  [[ "$DIR" != *[[:space:]]* ]] || die "TOUGHNESS_SLURM_DIR must not contain spaces (slurm.conf cannot quote them): $DIR"
  if alive slurmctld && alive slurmd && up "$(node_state)"; then
    echo "local-cluster: already running (SLURM_CONF=$CONF)"
    return 0
  fi
  mkdir -p "$DIR"
  start_munge
  # a fresh configuration and empty state unless a daemon of this cluster still runs
  local recover=-i p
  if ! alive slurmctld && ! alive slurmd; then
    for p in "$PORT" $((PORT + 1)); do
      ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null \
        || die "port $p is in use (another cluster?); set TOUGHNESS_SLURM_PORT to a free pair"
    done
    rm -rf "$DIR/state" "$DIR/spool"
    write_conf
    recover=-c
  fi
  if ! alive slurmctld; then
    slurmctld -f "$CONF" "$recover" || die "slurmctld did not start" "$DIR/slurmctld.log"
  fi
  if ! alive slurmd; then
    slurmd -f "$CONF" || die "slurmd did not start" "$DIR/slurmd.log"
  fi
  local state=""
  for _ in $(seq $((TIMEOUT * 4))); do
    state=$(node_state)
    [ "$state" = idle ] && { echo "local-cluster: node idle (SLURM_CONF=$CONF)"; return 0; }
    alive slurmctld || die "slurmctld exited" "$DIR/slurmctld.log" "$DIR/slurmd.log"
    alive slurmd || die "slurmd exited" "$DIR/slurmd.log" "$DIR/slurmctld.log"
    sleep 0.25
  done
  die "node not idle after ${TIMEOUT}s (state: ${state:-none})" "$DIR/slurmctld.log" "$DIR/slurmd.log"
}

end() {   # SIGTERM to the named daemons together, SIGKILL to those still there after 10 s
  local d p pids=() left
  for d in "$@"; do [ -f "$DIR/$d.pid" ] && pids+=("$(cat "$DIR/$d.pid")"); done
  [ ${#pids[@]} -gt 0 ] || return 0
  kill "${pids[@]}" 2>/dev/null || true
  for _ in $(seq 40); do
    left=()
    for p in "${pids[@]}"; do running "$p" && left+=("$p"); done
    [ ${#left[@]} -gt 0 ] || return 0
    pids=("${left[@]}")
    sleep 0.25
  done
  kill -9 "${pids[@]}" 2>/dev/null || true
}

stop() {
  local d pid
  if alive slurmctld; then   # cancel this cluster's jobs and give their steps a moment to end
    scancel --quiet --user=root 2>/dev/null || true
    for _ in $(seq 40); do [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break; sleep 0.25; done
  fi
  end slurmd slurmctld
  end munged
  # a job step (slurmstepd) left over outlives slurmd: kill those of this cluster (started with our
  # SLURM_CONF) and what they run
  for pid in $(pgrep -x slurmstepd 2>/dev/null || true); do
    tr '\0' '\n' 2>/dev/null <"/proc/$pid/environ" | grep -qxF "SLURM_CONF=$CONF" && kill_tree "$pid"
  done
  rm -rf "$DIR"
  echo "local-cluster: stopped"
}

status() {
  local d ok=0
  for d in munged slurmctld slurmd; do
    if alive "$d"; then echo "$d: running (pid $(cat "$DIR/$d.pid"))"; else echo "$d: not running"; ok=1; fi
  done
  [ "$ok" -eq 0 ] || return 1
  sinfo -N -l
  up "$(node_state)"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  env) printf 'export SLURM_CONF=%q\n' "$CONF" ;;
  *) echo "usage: $0 start|stop|status|env" >&2; exit 2 ;;
esac
