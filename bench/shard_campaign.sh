#!/usr/bin/env bash
# Sharded-then-merged against unsharded on one campaign (issue 16): runs the campaign once
# whole, then for each N given runs its shards 1..N one after another and merges them, and
# prints the sha256 of every results.json without its "timings" line (results_text writes
# each top-level key on one line). Every merged sum must equal the unsharded one.
# Usage: bench/shard_campaign.sh RAYROBUST WORKDIR N... [-- RUN FLAGS...]
# e.g.   bench/shard_campaign.sh build/default/src/cli/rayrobust /tmp/shards 1 2 7 64
#        (no flags: the default campaign)
set -euo pipefail
rr=$1 work=$2
shift 2
counts=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do counts+=("$1"); shift; done
[ $# -gt 0 ] && shift
flags=("$@")
mkdir -p "$work"
stripped_sum() { grep -v '^"timings":' "$1" | sha256sum | cut -d' ' -f1; }

start=$(date +%s)
"$rr" run "${flags[@]}" -q -o "$work/whole"
whole=$(stripped_sum "$work/whole/results.json")
echo "unsharded: $whole ($(( $(date +%s) - start )) s)"
status=0
for n in "${counts[@]}"; do
  start=$(date +%s)
  dirs=()
  for i in $(seq 1 "$n"); do
    "$rr" run "${flags[@]}" -q --shard "$i/$n" -o "$work/n$n-$i"
    dirs+=("$work/n$n-$i")
  done
  "$rr" merge "${dirs[@]}" -o "$work/m$n"
  sum=$(stripped_sum "$work/m$n/results.json")
  verdict=equal
  [ "$sum" = "$whole" ] || { verdict=DIFFERENT; status=1; }
  echo "N=$n merged: $sum ($verdict; $(( $(date +%s) - start )) s)"
done
exit $status
