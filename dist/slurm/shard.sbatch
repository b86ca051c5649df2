#!/usr/bin/env bash
#SBATCH --job-name=rayrobust-shard
#SBATCH --cpus-per-task=2
# One shard of a rayrobust campaign per task of a Slurm job array (submit.sh submits it):
#   sbatch --array=1-N shard.sbatch N OUT [rayrobust run flags...]
# Task I runs `rayrobust run FLAGS --shard I/N -o OUT/shards/I` on the task's CPUs. A task that
# was preempted or requeued after it began finishes its checkpoint (rayrobust run --resume)
# instead of starting again. $RAYROBUST names the binary (default: rayrobust on PATH).
set -euo pipefail
if [ $# -lt 2 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "usage: sbatch --array=1-N $0 N OUT [rayrobust run flags...]" >&2
  exit 2
fi
n=$1
out=$2
shift 2
i=$SLURM_ARRAY_TASK_ID
rr=${RAYROBUST:-rayrobust}
dir="$out/shards/$i"
threads=${SLURM_CPUS_PER_TASK:-1}
if [ -f "$dir/.checkpoint/campaign.json" ]; then
  exec "$rr" run --resume "$dir" --threads "$threads" -q
fi
exec "$rr" run "$@" --shard "$i/$n" --threads "$threads" -q -o "$dir"
