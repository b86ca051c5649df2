#!/usr/bin/env bash
# Submits a rayrobust campaign to Slurm as N shards (a job array, shard.sbatch) and a merge
# that runs after all of them succeed (merge.sbatch), and prints the two job ids.
#   dist/slurm/submit.sh [--no-report] N OUT [rayrobust run flags...]
# OUT must be on a file system every node sees. Extra sbatch options for both jobs (partition,
# account, time limit, CPUs per shard) come from $SBATCH_OPTIONS, e.g.
#   SBATCH_OPTIONS="--partition=batch --time=02:00:00 --cpus-per-task=8"
# The binary is $RAYROBUST (an absolute path the nodes can run; default: rayrobust on PATH);
# the jobs inherit this environment (sbatch --export=ALL).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
report=""
if [ "${1:-}" = "--no-report" ]; then
  report="--no-report"
  shift
fi
if [ $# -lt 2 ] || ! [[ $1 =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: $0 [--no-report] N OUT [rayrobust run flags...]" >&2
  exit 2
fi
n=$1
out=$(mkdir -p "$2" && cd "$2" && pwd)
shift 2
mkdir -p "$out/shards" "$out/slurm"
read -r -a options <<<"${SBATCH_OPTIONS:-}"
array=$(sbatch --parsable --export=ALL "${options[@]}" --array="1-$n" \
  --output="$out/slurm/shard-%a.log" "$here/shard.sbatch" "$n" "$out" "$@")
array=${array%%;*}
merge=$(sbatch --parsable --export=ALL "${options[@]}" --dependency="afterok:$array" \
  --output="$out/slurm/merge.log" "$here/merge.sbatch" "$n" "$out" $report)
merge=${merge%%;*}
echo "shards: job $array (array 1-$n); merge: job $merge; results: $out/results.json"
