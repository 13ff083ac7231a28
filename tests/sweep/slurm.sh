#!/usr/bin/env bash
# sidcar sweep --slurm against a real Slurm (issue 17), no mock: starts a
# one-node cluster on this machine (munged, slurmctld, slurmd on localhost,
# CPUs=2, no accounting, state and spool in the work folder, its own ports
# and munge socket) and
#  1. runs the 8-point mount rig sweep as a job array and checks the merged
#     table equals the same sweep run here with --jobs 2, byte for byte
#     apart from the measured columns (wall_s, host), and every point's
#     channels.csv too;
#  2. --collect on a half-finished sweep (a held array, half its tasks
#     released): the finished points' rows, the others pending; then the
#     same sweep resumed on Slurm runs only the other half and its table
#     equals the local one;
#  3. a point killed by Slurm's time limit (1 minute, the least sbatch
#     takes; slurmctld checks limits about every 30 s) is `timeout`.
# Every daemon it started is stopped on exit (also on failure). Root only
# (the daemons run as root here): exit 77, skipped, otherwise.
# Usage: slurm.sh SIDCAR_EXE SOURCE_DIR WORKDIR
set -u
exe=$1 src=$2 work=$3
. "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
if [[ $(id -u) -ne 0 ]]; then
  echo "skipped: the test cluster's daemons run as root"
  exit 77
fi
for p in munged mungekey slurmctld slurmd sbatch squeue scontrol scancel sinfo; do
  command -v "$p" > /dev/null || PATH=$PATH:/usr/sbin:/sbin
  command -v "$p" > /dev/null || { echo "FAIL $p is not installed (tools/setup.sh: munge, slurm-wlm)"; exit 1; }
done
sc_work_dir "$work"
work=$(cd "$work" && pwd)
spec="$src/tests/sweep/mount_rig_sweep.yaml"
long="$src/tests/sweep/mount_rig_long.yaml"
t_start=$(date +%s)

# --- the cluster -------------------------------------------------------------
c=$work/cluster
mkdir -p "$c/munge" "$c/state" "$c/spool" "$c/log"
chmod 711 "$c/munge"
pids=()
stop_all() {
  [[ ${#pids[@]} -eq 0 ]] && return
  # Jobs first (their steps run outside the daemons), then the daemons.
  if [[ -n ${SLURM_CONF:-} ]]; then
    scancel --quiet --user=root 2> /dev/null
    for _ in 1 2 3 4 5 6 7 8 9 10; do
      [[ -z $(squeue -h 2> /dev/null) ]] && break
      sleep 0.5
    done
  fi
  for ((k = ${#pids[@]} - 1; k >= 0; k--)); do
    kill "${pids[k]}" 2> /dev/null
  done
  for p in "${pids[@]}"; do wait "$p" 2> /dev/null; done
  pids=()
}
trap stop_all EXIT

# Two free TCP ports for slurmctld and slurmd.
read -r port1 port2 < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')

mungekey --create --keyfile="$c/munge/munge.key" 2> /dev/null ||
  dd if=/dev/urandom of="$c/munge/munge.key" bs=1024 count=1 2> /dev/null
chmod 400 "$c/munge/munge.key"
munged --foreground --force --key-file="$c/munge/munge.key" \
  --socket="$c/munge/socket" --pid-file="$c/munge/munged.pid" \
  --log-file="$c/munge/munged.log" --seed-file="$c/munge/seed" \
  2> "$c/munge/munged.err" &
pids+=($!)

cat > "$c/slurm.conf" <<EOF
ClusterName=sidcartest
SlurmctldHost=localhost
SlurmctldPort=$port1
SlurmdPort=$port2
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$c/munge/socket
StateSaveLocation=$c/state
SlurmdSpoolDir=$c/spool
SlurmctldPidFile=$c/slurmctld.pid
SlurmdPidFile=$c/slurmd.pid
SlurmctldLogFile=$c/log/slurmctld.log
SlurmdLogFile=$c/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
OverTimeLimit=0
KillWait=2
InactiveLimit=0
MinJobAge=300
NodeName=localhost CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$c/slurm.conf
for _ in $(seq 50); do [[ -S $c/munge/socket ]] && break; sleep 0.1; done
slurmctld -D -c -f "$SLURM_CONF" > "$c/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N localhost -f "$SLURM_CONF" > "$c/log/slurmd.out" 2>&1 &
pids+=($!)
up=0
for _ in $(seq 100); do
  state=$(sinfo -h -o %T 2> /dev/null)
  [[ $state == idle* ]] && { up=1; break; }
  sleep 0.2
done
if [[ $up -eq 1 ]]; then
  ok "a one-node cluster is up ($(sinfo -h -o '%P %D %c %T' 2> /dev/null))"
else
  bad "the cluster did not come up: $(tail -n 5 "$c"/log/*.log "$c"/log/*.out 2>&1)"
  sc_done
  exit 1
fi

# The measured columns (the last two: wall_s, host) taken away.
physics() { sed -E 's/,[^,]*,[^,]*$//' "$1"; }

# --- 3 first (it takes a minute): a point past its time limit ----------------
"$exe" sweep "$long" --slurm --output "$work/long" --sbatch-arg=--time=1 \
  > "$work/long.out" 2>&1 &
long_pid=$!

# --- 1. the same sweep here and on Slurm ---------------------------------------
"$exe" sweep "$spec" --jobs 2 --output "$work/local" > "$work/local.out" 2>&1
rc_local=$?
"$exe" sweep "$spec" --slurm --output "$work/slurm" > "$work/slurm.out" 2>&1
rc_slurm=$?
same_channels=1
for d in "$work"/local/points/p*; do
  cmp -s "$d/channels.csv" "$work/slurm/points/$(basename "$d")/channels.csv" || same_channels=0
done
if [[ $rc_local -eq 0 && $rc_slurm -eq 0 ]] &&
   cmp -s <(physics "$work/local/sweep.csv") <(physics "$work/slurm/sweep.csv") &&
   [[ $(grep -c ',ok,' "$work/slurm/sweep.csv") -eq 8 && $same_channels -eq 1 ]] &&
   grep -q "submitted job" "$work/slurm.out" && ls "$work"/slurm/slurm/submit_1/task_7.log > /dev/null; then
  ok "8 points on Slurm (job array) = --jobs 2 here: sweep.csv apart from wall_s, host; every channels.csv"
else
  bad "Slurm vs local: rc $rc_local/$rc_slurm; $(diff <(physics "$work/local/sweep.csv") <(physics "$work/slurm/sweep.csv") | head -5); $(tail -n 3 "$work/slurm.out")"
fi

# --- 2. --collect on a half-finished sweep, then resume ------------------------
"$exe" sweep "$spec" --slurm --no-wait --chunk 2 --sbatch-arg=--hold \
  --output "$work/half" > "$work/half.out" 2>&1
job=$(cat "$work/half/slurm/submit_1/job_id" 2> /dev/null)
scontrol release "${job}_0" "${job}_1" > /dev/null 2>&1
for _ in $(seq 150); do
  n=$(ls "$work"/half/points/p000[0-3]/point.txt 2> /dev/null | wc -l)
  [[ $n -eq 4 ]] && break
  sleep 0.2
done
"$exe" sweep --collect "$work/half" > "$work/collect.out" 2>&1
rc=$?
if [[ $rc -eq 0 ]] && grep -q "8 points: 4 ok 4 pending" "$work/collect.out" &&
   cmp -s <(physics "$work/half/sweep.csv" | head -n 5) <(physics "$work/local/sweep.csv" | head -n 5) &&
   [[ $(grep -c ',pending,' "$work/half/sweep.csv") -eq 4 ]]; then
  ok "--collect on a half-finished sweep: its 4 finished rows as here, 4 pending"
else
  bad "--collect half-finished: rc $rc: $(cat "$work/collect.out" | tail -n 3)"
fi
scancel "$job" > /dev/null 2>&1
for _ in $(seq 50); do [[ -z $(squeue -h -j "$job" 2> /dev/null) ]] && break; sleep 0.2; done
"$exe" sweep "$spec" --slurm --output "$work/half" > "$work/resume.out" 2>&1
rc=$?
if [[ $rc -eq 0 ]] && grep -q "8 points, 4 done before, 4 to run on Slurm" "$work/resume.out" &&
   cmp -s <(physics "$work/half/sweep.csv") <(physics "$work/local/sweep.csv"); then
  ok "the half-finished sweep resumed on Slurm runs the other 4; its table = the local one"
else
  bad "resume on Slurm: rc $rc: $(head -n 2 "$work/resume.out")"
fi

# --- 3. the time limit ------------------------------------------------------------
wait "$long_pid"
rc=$?
if [[ $rc -eq 1 ]] && grep -q '^0,200000,timeout,' "$work/long/sweep.csv" &&
   grep -q "DUE TO TIME LIMIT" "$work"/long/slurm/submit_1/task_0.log; then
  ok "a point past Slurm's time limit (--sbatch-arg=--time=1) is 'timeout', exit 1"
else
  bad "time limit: rc $rc: $(cat "$work/long/sweep.csv" 2>&1) $(tail -n 2 "$work/long.out")"
fi

started=("${pids[@]}")
stop_all
left=""
for p in "${started[@]}"; do kill -0 "$p" 2> /dev/null && left="$left $p"; done
[[ ${#started[@]} -eq 3 && -z $left ]] && ok "the 3 daemons it started are stopped" \
  || bad "daemons left:$left"

echo "slurm test: $(( $(date +%s) - t_start )) s"
sc_done
