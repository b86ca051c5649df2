#!/usr/bin/env bash
# Shards and merge (issue 16): rayrobust run --shard I/N and rayrobust merge give the
# results.json of the unsharded run, byte for byte outside "timings", for N = 1, 2, 7 and 64
# (more shards than one group has chunks) on a small campaign with the ULP maps, the policy
# sweeps, the secondary class and the mesh level; and merge refuses, with one line and exit 2
# and without writing anything, every set of shards that does not belong together.
# Usage: shard_test.sh RAYROBUST WORKDIR
set -u
. "$(dirname "$0")/../support/checks.sh"  # need_args, pass, fail, refused
. "$(dirname "$0")/cli_setup.sh"          # $RR, $WORK (fresh), $PY

CAMPAIGN=(--kernels 'triangle.*,sphere.*,aabb.*' --cases 2100 --policy-cases 700 --mesh-rays 24
          --mesh-image 6 --threads 2 -q)

# without_timings FILE: the file but its "timings" line (results_text writes each top-level
# key on a line of its own, and timings is an object: one line).
without_timings() { grep -v '^"timings":' "$1"; }

"$RR" run "${CAMPAIGN[@]}" -o "$WORK/whole" 2>"$WORK/whole.err" ||
  fail "the unsharded run" "$(head -c 400 "$WORK/whole.err")"

# shards N: runs shards 1..N of the campaign into $WORK/nN-I and merges them into $WORK/mN.
shards() {
  local n=$1 i dirs=()
  for i in $(seq 1 "$n"); do
    "$RR" run "${CAMPAIGN[@]}" --shard "$i/$n" -o "$WORK/n$n-$i" 2>>"$WORK/n$n.err" || return 1
    dirs+=("$WORK/n$n-$i")
  done
  "$RR" merge "${dirs[@]}" -o "$WORK/m$n" 2>>"$WORK/n$n.err"
}

for n in 1 2 7 64; do
  if shards "$n" && [ -s "$WORK/whole/results.json" ] &&
    cmp -s <(without_timings "$WORK/whole/results.json") <(without_timings "$WORK/m$n/results.json"); then
    pass "$n shards merged: the unsharded results.json, byte for byte outside timings"
  else
    fail "$n shards merged equal the unsharded run" "$(head -c 400 "$WORK/n$n.err")" \
      "$(diff <(without_timings "$WORK/whole/results.json") <(without_timings "$WORK/m$n/results.json") | head -c 600)"
  fi
done

# Not vacuous: the compared file has the parts the shards split (tallies, claims, maps in
# shard 1, the mesh level in shard N), and shard 1 of 64 holds only some of the groups.
if "$PY" - "$WORK/m64/results.json" "$WORK/n64-1/shard.json" "$WORK/n64-64/shard.json" <<'PYEOF'
import json, sys
r = json.load(open(sys.argv[1]))
first, last = (json.load(open(f)) for f in sys.argv[2:])
assert len(r["tallies"]) > 100 and len(r["claims"]) > 50 and len(r["ulp_maps"]) > 4, "too small"
assert any(t["class"] == "secondary" for t in r["tallies"]) and any(t["policy"] != "none" for t in r["tallies"])
assert r["meshes"]["structures"] and "meshes" in last and "meshes" not in first
assert "ulp_maps" in first and "ulp_maps" not in last
held = [g for g in first["groups"] if g is not None]
assert 0 < len(held) < len(first["groups"]), (len(held), len(first["groups"]))
PYEOF
then
  pass "the merged file has tallies, claims, maps and the mesh level; shard 1 of 64 holds only some groups"
else
  fail "the merged file has every part, shards hold parts"
fi

# --- refusals: one line, exit 2, nothing written ------------------------------------------
SMALL=(--kernels 'plane.*' --classes generic,parallel_plane --cases 300 --no-meshes --no-maps -q)
for i in 1 2 3; do "$RR" run "${SMALL[@]}" --shard "$i/3" -o "$WORK/s$i" 2>/dev/null; done
"$RR" run "${SMALL[@]}" --seed 2 --shard 2/3 -o "$WORK/seed2" 2>/dev/null
"$RR" run --kernels 'plane.ray' "${SMALL[@]:2}" --shard 2/3 -o "$WORK/kernels" 2>/dev/null
"$RR" run "${SMALL[@]}" --shard 2/4 -o "$WORK/of4" 2>/dev/null
"$RR" run "${SMALL[@]}" -o "$WORK/unsharded" 2>/dev/null
# edited SHARD KEY-PATH VALUE NAME: a copy of shard SHARD's file with one field changed.
edited() {
  "$PY" - "$WORK/$1/shard.json" "$WORK/$4.json" "$2" "$3" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1]))
*path, last = sys.argv[3].split(".")
node = d
for k in path:
    node = node[k]
node[last] = json.loads(sys.argv[4])
json.dump(d, open(sys.argv[2], "w"))
PYEOF
}
edited s2 identity.environment.git_commit '"0000000"' build
edited s2 identity.schema_version 4 schema
edited s2 rayrobust_shard 2 format
edited s2 plugins '[{"path": "/nowhere/p.so", "name": "p", "version": "1", "digest": "0"}]' plugin
edited s2 identity.environment.cpu '"Another CPU"' cpu

"$RR" merge "$WORK/s1" "$WORK/s2" "$WORK/s3" -o "$WORK/good" 2>"$WORK/good.err" &&
  cmp -s <(without_timings "$WORK/unsharded/results.json") <(without_timings "$WORK/good/results.json")
[ $? -eq 0 ] && pass "the small campaign's 3 shards merge to its unsharded run" ||
  fail "the small campaign's 3 shards merge" "$(cat "$WORK/good.err")"
refused seed 'of another campaign.*"seed" is 2 there, 1' merge "$WORK/s1" "$WORK/seed2" "$WORK/s3" -o "$WORK/o1"
refused kernels 'of another campaign.*"kernels"' merge "$WORK/s1" "$WORK/kernels" "$WORK/s3" -o "$WORK/o2"
refused twice 'shard 2 of 3 is given twice' merge "$WORK/s1" "$WORK/s2" "$WORK/s2" "$WORK/s3" -o "$WORK/o3"
refused missing 'shard 3 of 3 is missing' merge "$WORK/s1" "$WORK/s2" -o "$WORK/o4"
refused count 'is a shard of 4, .* of 3' merge "$WORK/s1" "$WORK/of4" "$WORK/s3" -o "$WORK/o5"
refused build 'from another build of rayrobust.*git_commit' merge "$WORK/s1" "$WORK/build.json" "$WORK/s3" -o "$WORK/o6"
refused build_first 'from another build of rayrobust than this one.*git_commit' merge "$WORK/build.json" "$WORK/s1" "$WORK/s3" -o "$WORK/o7"
refused schema 'schema 4, this rayrobust writes 5' merge "$WORK/schema.json" "$WORK/s1" "$WORK/s3" -o "$WORK/o8"
refused format 'shard of format 2; this rayrobust merges format 1' merge "$WORK/s1" "$WORK/format.json" "$WORK/s3" -o "$WORK/o9"
refused plugin_other 'ran other plugins' merge "$WORK/s1" "$WORK/plugin.json" "$WORK/s3" -o "$WORK/o10"
refused plugin_absent 'ran the plugin "/nowhere/p.so", which is not here' merge "$WORK/plugin.json" "$WORK/s1" "$WORK/s3" -o "$WORK/o11"
refused not_a_shard 'has no shard.json' merge "$WORK/unsharded" -o "$WORK/o12"
refused shard_flag '--shard: I of I/N is 1 to N \(3\), not 4' run "${SMALL[@]}" --shard 4/3 -o "$WORK/o13"
refused shard_flag_form '--shard: "2" is not I/N' run "${SMALL[@]}" --shard 2 -o "$WORK/o14"
written=$(find "$WORK"/o* -name results.json 2>/dev/null | wc -l)
[ "$written" -eq 0 ] && pass "no refused merge wrote a results.json" ||
  fail "refused merges wrote $written results.json files"
# A shard run on another machine is welcome: its CPU is recorded beside the merge's.
if "$RR" merge "$WORK/s1" "$WORK/cpu.json" "$WORK/s3" -o "$WORK/cpu" 2>/dev/null &&
  grep -q '"shard_cpus":\[.*"Another CPU"' "$WORK/cpu/results.json"; then
  pass "a shard of another CPU merges, its CPU recorded (environment.shard_cpus)"
else
  fail "a shard of another CPU merges"
fi

echo "# $checks checks, $failures failed"
[ "$failures" -eq 0 ]
