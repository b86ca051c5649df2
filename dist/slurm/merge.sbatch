#!/usr/bin/env bash
#SBATCH --job-name=rayrobust-merge
#SBATCH --cpus-per-task=1
# After every shard of the array (submit.sh makes this job depend on it, afterok):
#   sbatch --dependency=afterok:ARRAY_JOB merge.sbatch N OUT [--no-report]
# merges OUT/shards/1 .. OUT/shards/N into OUT/results.json (rayrobust merge refuses shards
# that do not belong together, or a missing one) and writes the report beside it.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: sbatch merge.sbatch N OUT [--no-report]" >&2
  exit 2
fi
n=$1
out=$2
rr=${RAYROBUST:-rayrobust}
shards=()
for i in $(seq 1 "$n"); do shards+=("$out/shards/$i"); done
"$rr" merge "${shards[@]}" -o "$out"
if [ "${3:-}" != "--no-report" ]; then
  "$rr" report "$out"
fi
