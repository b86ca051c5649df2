#!/usr/bin/env bash
# dist/slurm end to end on a real single-node Slurm cluster that the test starts itself
# (Debian 12's slurm-wlm and munge): munged with a fresh key, slurmctld and slurmd on
# localhost from a generated slurm.conf, all under WORKDIR and on free ports. It submits a
# small campaign with dist/slurm/submit.sh as a 3-task job array and a dependent merge, waits,
# checks that the merged results.json is the unsharded run's (byte for byte outside timings),
# and stops the daemons it started, whatever happens. Exit 77 (skipped, the message says why)
# where the cluster cannot start here.
# Usage: slurm_test.sh RAYROBUST WORKDIR SOURCE_DIR
set -u
. "$(dirname "$0")/../support/checks.sh"  # need_args, pass, fail
need_args 3 "RAYROBUST WORKDIR SOURCE_DIR" "$@"
RR=$1
WORK=$2
SRC=$3
skip() {
  echo "skipped: $1"
  exit 77
}
for tool in munged mungekey slurmctld slurmd sbatch squeue sinfo; do
  command -v "$tool" >/dev/null || skip "$tool is not installed (Debian: slurm-wlm, munge)"
done
rm -rf "$WORK"
mkdir -p "$WORK"/{munge,state,spool,log} || exit 2
chmod 700 "$WORK/munge"

stop_all() {
  local f
  for f in "$WORK/slurmd.pid" "$WORK/slurmctld.pid" "$WORK/munge/munged.pid"; do
    [ -s "$f" ] && kill "$(cat "$f")" 2>/dev/null
  done
  sleep 1
  for f in "$WORK/slurmd.pid" "$WORK/slurmctld.pid" "$WORK/munge/munged.pid"; do
    [ -s "$f" ] && kill -9 "$(cat "$f")" 2>/dev/null
  done
  return 0
}
trap stop_all EXIT

# Two free TCP ports on localhost, for slurmctld and slurmd.
read -r ctld_port d_port < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*(x.getsockname()[1] for x in s))')
host=$(hostname -s)
user=$(id -un)

mungekey --create --keyfile="$WORK/munge/munge.key" >"$WORK/log/mungekey.out" 2>&1 ||
  skip "mungekey cannot create a key: $(head -c 200 "$WORK/log/mungekey.out")"
munged --force --key-file="$WORK/munge/munge.key" --socket="$WORK/munge/munge.sock" \
  --pid-file="$WORK/munge/munged.pid" --log-file="$WORK/munge/munged.log" \
  --seed-file="$WORK/munge/munged.seed" >"$WORK/log/munged.out" 2>&1 ||
  skip "munged does not start: $(tail -c 300 "$WORK/log/munged.out" "$WORK/munge/munged.log" 2>/dev/null)"

cat >"$WORK/slurm.conf" <<EOF
ClusterName=rayrobust-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$WORK/munge/munge.sock
CredType=cred/munge
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/log/slurmctld.log
SlurmdLogFile=$WORK/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$WORK/slurm.conf"
slurmctld -D -i >"$WORK/log/slurmctld.out" 2>&1 &
slurmd -D -N "$host" >"$WORK/log/slurmd.out" 2>&1 &
up=0
for _ in $(seq 1 60); do
  if sinfo -h -o '%t' 2>/dev/null | grep -qx 'idle'; then
    up=1
    break
  fi
  sleep 0.5
done
[ "$up" -eq 1 ] || skip "the single-node cluster does not come up: $(tail -c 300 "$WORK/log/slurmctld.log" "$WORK/log/slurmd.log" 2>/dev/null | tr '\n' ' ')"
pass "a single-node Slurm cluster runs ($(sinfo -h -o '%P %D %t' | head -n 1), ports $ctld_port/$d_port)"

CAMPAIGN=(--kernels 'triangle.*,aabb.*' --classes 'generic,near_edge,face_plane,edge_corner' --cases 2500
          --policy-cases 500 --mesh-rays 16 --mesh-image 6 --no-maps)
"$RR" run "${CAMPAIGN[@]}" --threads 2 -q -o "$WORK/whole" 2>"$WORK/whole.err" ||
  fail "the unsharded run" "$(head -c 300 "$WORK/whole.err")"

RAYROBUST="$RR" bash "$SRC/dist/slurm/submit.sh" --no-report 3 "$WORK/campaign" "${CAMPAIGN[@]}" \
  >"$WORK/submit.out" 2>&1
submitted=$?
merge_job=$(sed -n 's/.*merge: job \([0-9]*\);.*/\1/p' "$WORK/submit.out")
if [ "$submitted" -eq 0 ] && [ -n "$merge_job" ]; then
  pass "submit.sh submitted the shards as a job array and the merge after them ($(head -c 200 "$WORK/submit.out"))"
else
  fail "submit.sh" "$(head -c 400 "$WORK/submit.out")"
fi
# Wait for every job to leave the queue (at most 5 minutes).
for _ in $(seq 1 600); do
  [ -z "$(squeue -h -o '%i' 2>/dev/null)" ] && break
  sleep 0.5
done
logs() { tail -c 300 "$WORK"/campaign/slurm/*.log 2>/dev/null | tr '\n' ' '; }
if [ -z "$(squeue -h -o '%i')" ]; then
  pass "every job finished"
else
  fail "jobs still queued after 5 minutes" "$(squeue)"
fi
shards=$(find "$WORK/campaign/shards" -name shard.json 2>/dev/null | wc -l)
[ "$shards" -eq 3 ] && pass "three array tasks wrote three shards" ||
  fail "three shards" "found $shards" "$(logs)"
if [ -s "$WORK/whole/results.json" ] && [ -s "$WORK/campaign/results.json" ] &&
  cmp -s <(grep -v '^"timings":' "$WORK/whole/results.json") \
    <(grep -v '^"timings":' "$WORK/campaign/results.json"); then
  pass "the merge job's results.json is the unsharded run's, byte for byte outside timings"
else
  fail "the merged results equal the unsharded run" "$(logs)"
fi

echo "# $checks checks, $failures failed"
[ "$failures" -eq 0 ]
