#!/bin/bash
# make test-cluster: fjord sweep --slurm on a real, one-node SLURM cluster
# on localhost. Starts munged, slurmctld and slurmd with a generated key and
# slurm.conf (everything under a temporary directory, no cgroups: this may
# run in a container), waits for the node to be idle, writes a 4-member
# sweep of a short mélange-only run (scenarios/quickstart.toml with a
# prescribed front at 4000 m/day, cut to CLUSTER_END_TIMES_S: 2 values x 2
# seeds, a few seconds each), submits its sweep.sbatch with
# sbatch --array, stops one task with SIGTERM to its batch shell as
# --signal=B:TERM@300 would (the task must write its checkpoint, requeue
# itself and finish with fjord run --resume), waits for the jobs, runs
# fjord sweep collect and checks the table: 4 rows, all complete, finite
# forces, not all zero. The daemons it started are stopped on exit, also on
# failure. (The coupled quickstart calves at once and its terminus leaves
# the mélange, so its force is 0 in the first minutes: a weak check.)
#
# Usage (as root): tools/test_cluster.sh BUILD/fjord
# Environment: CLUSTER_PORT (slurmctld's port, slurmd's is one above;
# default 16817), CLUSTER_END_TIMES_S (default "60.0 1800.0"), CLUSTER_KEEP=1
# keeps the temporary directory.
set -euo pipefail

fjord=$(readlink -f "${1:?usage: tools/test_cluster.sh BUILD/fjord}")
repo=$(cd "$(dirname "$0")/.." && pwd)
port=${CLUSTER_PORT:-16817}
read -r -a end_times <<< "${CLUSTER_END_TIMES_S:-60.0 1800.0}"
[ "${#end_times[@]}" = 2 ] || { echo "error: CLUSTER_END_TIMES_S needs two values" >&2; exit 2; }
[ -x "$fjord" ] || { echo "error: no program $fjord (build it first)" >&2; exit 2; }
[ "$(id -u)" = 0 ] || { echo "error: run as root: munged, slurmctld and slurmd run as root here" >&2; exit 1; }
for p in munged mungekey slurmctld slurmd sbatch squeue sinfo scontrol scancel; do
  command -v "$p" > /dev/null || { echo "error: $p not found (make test-cluster installs slurm-wlm and munge)" >&2; exit 1; }
done

work=$(mktemp -d /tmp/fjord_cluster.XXXXXX)
chmod 700 "$work"
mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/sweep"
say() { printf '[test-cluster %s] %s\n' "$(date -u +%T)" "$*"; }

stop_daemon() {  # name pidfile: TERM, then KILL after 10 s; only the process of that pid file
  local pid
  [ -s "$2" ] || return 0
  pid=$(cat "$2")
  kill -0 "$pid" 2> /dev/null || return 0
  kill -TERM "$pid" 2> /dev/null || true
  for _ in $(seq 100); do kill -0 "$pid" 2> /dev/null || { say "stopped $1 (pid $pid)"; return 0; }; sleep 0.1; done
  kill -KILL "$pid" 2> /dev/null || true
  say "killed $1 (pid $pid)"
}
jobid=""
cleanup() {
  local status=$?
  set +e
  if [ -n "$jobid" ] && [ -s "$work/slurmctld.pid" ]; then scancel "$jobid" 2> /dev/null; sleep 1; fi
  stop_daemon slurmd "$work/slurmd.pid"
  stop_daemon slurmctld "$work/slurmctld.pid"
  stop_daemon munged "$work/munged.pid"
  if [ "$status" != 0 ]; then
    say "FAILED (status $status); logs:"
    for f in "$work"/slurmctld.log "$work"/slurmd.log "$work"/munged.log; do
      [ -f "$f" ] && { echo "--- $f (last 25 lines)"; tail -n 25 "$f"; }
    done
    for f in "$work"/sweep/*.log "$work"/sweep/slurm-*.out; do
      [ -f "$f" ] && { echo "--- $f (last 10 lines)"; tail -n 10 "$f"; }
    done
  fi
  if [ "${CLUSTER_KEEP:-0}" = 1 ] || [ "$status" != 0 ]; then say "kept $work"; else rm -rf "$work"; fi
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# --- munge: a key of our own and munged on a socket of our own
say "work directory $work"
mungekey --create --keyfile="$work/munge/munge.key" --force
chmod 400 "$work/munge/munge.key"
munged --key-file="$work/munge/munge.key" --socket="$work/munge/munge.socket" \
  --pid-file="$work/munged.pid" --log-file="$work/munged.log" --seed-file="$work/munge/munge.seed" --force
for _ in $(seq 50); do [ -S "$work/munge/munge.socket" ] && break; sleep 0.1; done
[ -S "$work/munge/munge.socket" ] || { echo "error: munged did not start" >&2; exit 1; }
say "munged running (pid $(cat "$work/munged.pid"))"

# --- slurm.conf: one node, this machine's CPUs and memory
cpus=$(nproc)
mem_mb=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)
export SLURM_CONF="$work/slurm.conf"
cat > "$SLURM_CONF" << EOF
ClusterName=fjordtest
SlurmctldHost=localhost
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/munge.socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SlurmdParameters=config_overrides
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
JobRequeue=1
MailProg=/bin/true
KillWait=30
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=fjord Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
say "slurm.conf: NodeName=localhost CPUs=$cpus RealMemory=$mem_mb MB, ports $port and $((port + 1))"

slurmctld -f "$SLURM_CONF" -i
slurmd -f "$SLURM_CONF" -N localhost
for _ in $(seq 60); do
  state=$(sinfo -h -N -o '%T' 2> /dev/null | head -n 1 || true)
  [ "$state" = idle ] && break
  sleep 1
done
[ "$state" = idle ] || { echo "error: the node did not become idle (state '$state')" >&2; sinfo -N -l >&2 || true; exit 1; }
say "slurmctld (pid $(cat "$work/slurmctld.pid")) and slurmd (pid $(cat "$work/slurmd.pid")) up; node idle"
sinfo -N -l

# --- the sweep: quickstart.toml's mélange pushed by a prescribed front, cut
# short, 2 end times x 2 seeds, one thread each (single-valued lists fix a key)
cat > "$work/cluster_sweep.toml" << EOF
[sweep]
base = "$repo/scenarios/quickstart.toml"
seeds = [1, 2]
checkpoint_every = "30min"
[values]
"run.end_time_s" = [${end_times[0]}, ${end_times[1]}]
"run.threads" = [1]
"glacier.model" = ["prescribed_front"]
"melange.terminus.velocity_m_per_day" = [4000]
[slurm]
time = "00:20:00"
cpus_per_task = 1
mem = "1G"
partition = "fjord"
job_name = "fjord-cluster-test"
EOF
"$fjord" sweep "$work/cluster_sweep.toml" --slurm "$work/sweep"
grep '^#SBATCH' "$work/sweep/sweep.sbatch"
jobid=$(sbatch --parsable --array=0-3 "$work/sweep/sweep.sbatch")
jobid=${jobid%%;*}
say "submitted job array $jobid"

# The last member runs longest: once its run has begun, SIGTERM its batch
# shell only (what --signal=B:TERM@300 does 5 min before the time limit).
long=$(awk -F '\t' '$1 == 3 { print $2 }' "$work/sweep/members.tsv")
for _ in $(seq 1200); do [ -e "$work/sweep/$long.h5.partial" ] && break; sleep 0.25; done
[ -e "$work/sweep/$long.h5.partial" ] || { echo "error: member 3 ($long) did not start" >&2; squeue >&2; exit 1; }
sleep 1
say "SIGTERM to the batch shell of task ${jobid}_3 ($long)"
scancel --batch --signal=TERM "${jobid}_3"

start=$SECONDS
while [ -n "$(squeue -h -j "$jobid" -o '%i' 2> /dev/null)" ]; do
  if ((SECONDS - start > 900)); then echo "error: the jobs did not finish in 900 s" >&2; squeue >&2; exit 1; fi
  sleep 2
done
say "job array $jobid done after $((SECONDS - start)) s"
for f in "$work"/sweep/*.attempts.tsv; do printf '%s: ' "$(basename "$f")"; tr '\t\n' ' ;' < "$f"; echo; done

# --- the table
"$fjord" sweep collect "$work/sweep"
/usr/bin/python3 - "$work/sweep/summary.csv" "$work/sweep/$long.attempts.tsv" << 'EOF'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 4, f"{len(rows)} rows, expected 4"
for r in rows:
    assert r["status"] == "complete", f"{r['member']}: status {r['status']}"
    f = float(r["buttressing_force_mean_N_m"])
    assert math.isfinite(f), f"{r['member']}: force {f}"
    assert abs(float(r["simulated_time_s"]) - float(r["run.end_time_s"])) < 1.0, r
    print(f"{r['member']}: F = {f:.4g} +- {float(r['buttressing_force_stderr_N_m']):.3g} N/m, "
          f"{r['final_bond_count']} bonds, t = {float(r['simulated_time_s']):.1f} s, wall {r['wall_time_s']} s")
assert any(float(r["buttressing_force_mean_N_m"]) != 0 for r in rows), "every force is 0"
attempts = [l.split("\t") for l in open(sys.argv[2]).read().split("\n") if l]
kinds = [(a[0], a[1]) for a in attempts]
assert kinds == [("fresh", "75"), ("resume", "0")], f"the signalled member's attempts: {kinds}"
print("summary.csv: 4 rows, all complete, finite forces (not all 0); the signalled member: checkpoint (75), requeued, resumed (0)")
EOF
say "PASSED"
