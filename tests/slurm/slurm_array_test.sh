#!/usr/bin/env bash
# A real one-node Slurm cluster on this machine: munged, slurmctld and slurmd on localhost,
# every file (key, config, state, logs, sockets) in a temporary folder. Submits a 2-task
# array over two bundled scenes with tools/slurm/submit, waits for the merge job and checks
# the merged summary. Stops the daemons it started (by their pid files), also on failure.
#   tests/slurm/slurm_array_test.sh SOURCE_DIR CLAMBER_BINARY
# Needs root (slurmd runs jobs as their user) and slurm-wlm + munge (tools/setup).
set -euo pipefail
source_dir=$(realpath "$1"); export CLAMBER=$(realpath "$2")
work=$(mktemp -d /tmp/clamber_slurm.XXXXXX)
chmod 700 "$work"
export SLURM_CONF=$work/slurm.conf

say() { echo "slurm test: $*" >&2; }
stop_daemons() {
  for name in slurmd slurmctld munged; do
    if [ -s "$work/$name.pid" ]; then
      pid=$(cat "$work/$name.pid")
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
      kill -9 "$pid" 2>/dev/null || true
    fi
  done
}
on_exit() {
  status=$?
  stop_daemons
  if [ $status -ne 0 ]; then
    for log in slurmctld.log slurmd.log munged.log out/clamber-*.out; do
      [ -f "$work/$log" ] && { echo "---- $log" >&2; tail -n 30 "$work/$log" >&2; }
    done
  fi
  rm -rf "$work"
  exit $status
}
trap on_exit EXIT

# A port nothing listens on (ss from iproute2; when absent, a random one).
free_port() {
  for _ in $(seq 100); do
    port=$((20000 + RANDOM % 20000))
    if ! (ss -ltnH 2>/dev/null || true) | grep -q ":$port "; then echo "$port"; return; fi
  done
  echo $((20000 + RANDOM % 20000))
}

# munge: a fresh key; the socket and pid file in the temporary folder.
dd if=/dev/urandom of="$work/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge.key"
munged --force --key-file="$work/munge.key" --socket="$work/munge.socket" --pid-file="$work/munged.pid" \
  --log-file="$work/munged.log" --seed-file="$work/munged.seed"
for _ in $(seq 50); do [ -S "$work/munge.socket" ] && break; sleep 0.1; done

node=$(hostname -s)
cpus=$(nproc)
mkdir -p "$work/state" "$work/spool" "$work/out"
: > "$work/plugstack.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=clambertest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge.socket
CredType=cred/munge
PlugStackConfig=$work/plugstack.conf
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
InactiveLimit=0
KillWait=5
MinJobAge=300
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF

slurmctld -f "$SLURM_CONF" -c
slurmd -f "$SLURM_CONF"
for _ in $(seq 100); do
  sinfo -h -o %t 2>/dev/null | grep -Eq '^(idle|mix|alloc)' && break
  sleep 0.3
done
sinfo -h -o %t | grep -Eq '^(idle|mix|alloc)' || { say "the node never became idle"; sinfo >&2 || true; exit 1; }
say "cluster up: $(sinfo -h -o '%P %D %t %c')"

# Two bundled scenes, two seeds each: 4 runs over 2 tasks.
cat > "$work/jobs.jsonl" <<JOBS
{"scene": "$source_dir/meshes/wall2d/scene.json", "seeds": [1, 2], "time_limit_s": 30}
{"scene": "$source_dir/meshes/hill2d/scene.json", "seeds": [1, 2], "time_limit_s": 30}
JOBS
started=$SECONDS
read -r array merge < <("$source_dir/tools/slurm/submit" "$work/jobs.jsonl" "$work/out" 2 --cpus-per-task=1)
say "submitted array $array and merge $merge"
for _ in $(seq 600); do
  [ -z "$(squeue -h -j "$array,$merge" 2>/dev/null)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h -j "$array,$merge" 2>/dev/null)" ] || { say "jobs still queued after 300 s"; squeue >&2; exit 1; }
finished=$SECONDS

for k in 1 2; do
  [ -s "$work/out/summary-$k-of-2.jsonl" ] || { say "shard $k wrote no summary"; exit 1; }
done
summary=$work/out/summary.jsonl
[ -s "$summary" ] || { say "no merged summary"; exit 1; }
/usr/bin/python3 - "$summary" "$work/out" <<'PY'
import json, pathlib, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
runs = sorted((pathlib.Path(r["scene"]).parent.name, r["seed"]) for r in lines)
assert runs == [("hill2d", 1), ("hill2d", 2), ("wall2d", 1), ("wall2d", 2)], runs
for r in lines:
    assert r["solved"], r
    assert r["frames"] > 0 and r["plan_seconds"] > 0, r
    assert (pathlib.Path(sys.argv[2]) / r["output"] / "motion.json").is_file(), r
PY
cat "$work/out"/clamber-merge-*.out >&2
say "2-task array of 4 runs and the merge finished in $((finished - started)) s"
