#!/usr/bin/env bash
# Tests of the rayrobust command line: listing, usage errors (one line on stderr,
# exit status 2), nothing half-written, determinism across thread counts, replay,
# report, and the FMA twins (offered only with FMA; RAYROBUST_NO_FMA=1 plays a CPU
# without it). Usage: cli_test.sh RAYROBUST WORKDIR
# Each check prints "ok - ..." or "not ok - ..."; the exit status is 1 if any failed.
set -u
. "$(dirname "$0")/../support/checks.sh"  # need_args, pass, fail, $failures, $checks
. "$(dirname "$0")/cli_setup.sh"          # $RR, $WORK (fresh), $PY

# run_rr NAME ARGS...: runs rayrobust, leaves stdout, stderr and status in
# $WORK/NAME.out, $WORK/NAME.err and $rc.
rc=0
run_rr() {
  local name=$1
  shift
  "$RR" "$@" >"$WORK/$name.out" 2>"$WORK/$name.err"
  rc=$?
}

# expect_replay NAME CASE PATTERN DESCRIPTION: replaying the case file CASE exits 0 and
# prints a line matching PATTERN (grep) on stdout, left in $WORK/NAME.out.
expect_replay() {
  run_rr "$1" replay "$2"
  if [ "$rc" -eq 0 ] && grep -q "$3" "$WORK/$1.out"; then
    pass "$4"
  else
    fail "$4" "exit status: $rc" "stderr: $(head -c 400 "$WORK/$1.err")"
  fi
}

# The file holds exactly one line: not empty, newline-terminated, no second line.
one_line() {
  local f=$1
  [ -s "$f" ] && [ "$(wc -l <"$f")" -eq 1 ] && [ -z "$(tail -c 1 "$f" | tr -d '\n')" ] &&
    grep -q '[^[:space:]]' "$f"
}

# expect_usage_error DESCRIPTION ARGS...: exit status exactly 2, stderr exactly one
# line, nothing on stdout.
n_err=0
expect_usage_error() {
  local what=$1
  shift
  n_err=$((n_err + 1))
  local name="err$n_err"
  run_rr "$name" "$@"
  local err="$WORK/$name.err" out="$WORK/$name.out"
  if [ "$rc" -eq 2 ] && one_line "$err" && [ ! -s "$out" ]; then
    pass "$what: exit 2, one line on stderr ($(head -c 100 "$err" | head -n 1))"
  else
    fail "$what: expected exit 2, one line on stderr and no stdout" \
      "args: $*" "exit status: $rc" "stderr lines: $(wc -l <"$err")" \
      "stderr: $(head -c 400 "$err" | tr '\n' '~')" "stdout bytes: $(wc -c <"$out")"
  fi
}

# json_without_timings FILE: the results JSON with the top-level "timings" removed,
# keys sorted, on stdout.
json_without_timings() {
  "$PY" -c '
import json, sys
with open(sys.argv[1]) as f:
    d = json.load(f)
d.pop("timings", None)
print(json.dumps(d, sort_keys=True))
' "$1"
}

# ---------------------------------------------------------------------------------
# list
run_rr list list
if [ "$rc" -eq 0 ]; then pass "list exits 0"; else fail "list exits 0" "exit status: $rc"; fi
for name in triangle.buss triangle.moller_trumbore triangle.woop_watertight \
  generic near_edge near_vertex parallel_plane far_origin shared_edge shared_vertex; do
  if grep -Eq "^[[:space:]]+${name//./\\.}([[:space:]]|\$)" "$WORK/list.out"; then
    pass "list names $name"
  else
    fail "list names $name" "stdout: $(tr '\n' '~' <"$WORK/list.out")"
  fi
done
if grep -q '^  classes' "$WORK/list.out"; then pass "list has a classes section"; else fail "list has a classes section"; fi
# Every kernel name in the listing (correct, FMA twins, deliberately wrong), for the replay checks.
mapfile -t all_kernels < <(grep -Eo '^[[:space:]]+triangle\.[A-Za-z0-9_.@]+' "$WORK/list.out" | sed 's/^[[:space:]]*//')
if [ "${#all_kernels[@]}" -ge 3 ]; then
  pass "list names ${#all_kernels[@]} kernel variants"
else
  fail "list names at least 3 kernel variants" "found: ${all_kernels[*]:-none}"
fi

# ---------------------------------------------------------------------------------
# usage errors
expect_usage_error "no verb" 
expect_usage_error "unknown top-level flag" --bogus
expect_usage_error "unknown verb" frobnicate
expect_usage_error "unknown run flag" run --bogus -o "$WORK/never"
expect_usage_error "unknown list flag" list --bogus
expect_usage_error "run --cases abc" run --cases abc -o "$WORK/never"
expect_usage_error "run --cases 0" run --cases 0 -o "$WORK/never"
expect_usage_error "run --cases -1" run --cases -1 -o "$WORK/never"
expect_usage_error "run --seed -1" run --seed -1 --cases 1 -o "$WORK/never"
expect_usage_error "run --threads abc" run --threads abc -o "$WORK/never"
expect_usage_error "run --kernels nosuch" run --kernels nosuch -o "$WORK/never"
expect_usage_error "run --classes nosuch" run --classes nosuch -o "$WORK/never"
if [ ! -e "$WORK/never/results.json" ]; then
  pass "failed runs wrote no results.json"
else
  fail "failed runs wrote no results.json"
fi

# Case files for replay. A valid float case, then broken variants of it.
good_case="$WORK/good_case.json"
cat >"$good_case" <<'EOF'
{
 "family": "triangle",
 "scalar": "float",
 "ray": {"origin": ["0x1p-2", "0x1p-2", "0x1p+0"], "direction": ["0x0p+0", "0x0p+0", "-0x1p+0"]},
 "triangles": [[["0x0p+0", "0x0p+0", "0x0p+0"], ["0x1p+0", "0x0p+0", "0x0p+0"], ["0x0p+0", "0x1p+0", "0x0p+0"]]]
}
EOF
# derive NAME PYTHON-STATEMENT: $WORK/NAME.json is the good case edited by the statement on d.
derive() {
  "$PY" -c '
import json, sys
with open(sys.argv[1]) as f:
    d = json.load(f)
exec(sys.argv[3])
with open(sys.argv[2], "w") as f:
    json.dump(d, f)
' "$good_case" "$WORK/$1.json" "$2"
}
derive missing_ray 'del d["ray"]'
derive missing_family 'del d["family"]'
derive missing_triangles 'del d["triangles"]'
derive missing_scalar 'del d["scalar"]'
derive bad_number 'd["ray"]["origin"][0] = "0x1.zzp+0"'
derive not_float 'd["ray"]["origin"][0] = "0x1.0000001p+0"'
derive bad_scalar 'd["scalar"] = "quad"'
derive short_vector 'd["ray"]["direction"] = ["0x1p+0", "0x1p+0"]'
derive bool_coordinate 'd["triangles"][0][1][0] = True'
derive inexact_json_number 'd["triangles"][0][1][0] = 0.1'
printf 'this is not JSON\n' >"$WORK/not_json.json"
printf '' >"$WORK/empty_file.json"
printf '[1, 2, 3]\n' >"$WORK/array.json"

expect_replay good_case "$good_case" '^exact: hit' \
  "replay of a hand-written case exits 0 with an exact hit"

expect_usage_error "replay of a missing file" replay "$WORK/no_such_case.json"
expect_usage_error "replay of a non-JSON file" replay "$WORK/not_json.json"
expect_usage_error "replay of an empty file" replay "$WORK/empty_file.json"
expect_usage_error "replay of a JSON array" replay "$WORK/array.json"
expect_usage_error "replay of a case without \"ray\"" replay "$WORK/missing_ray.json"
expect_usage_error "replay of a case without \"triangles\"" replay "$WORK/missing_triangles.json"
expect_usage_error "replay of a case without \"scalar\"" replay "$WORK/missing_scalar.json"
expect_usage_error "replay of a case with 0x1.zzp+0" replay "$WORK/bad_number.json"
expect_usage_error "replay of a float case with a value not representable in float" replay "$WORK/not_float.json"
expect_usage_error "replay of a case with scalar \"quad\"" replay "$WORK/bad_scalar.json"
expect_usage_error "replay of a case with a 2-vector" replay "$WORK/short_vector.json"
expect_usage_error "replay of a case with a boolean coordinate" replay "$WORK/bool_coordinate.json"
expect_usage_error "replay of a float case with the JSON number 0.1" replay "$WORK/inexact_json_number.json"
expect_usage_error "replay with neither file nor --class/--index" replay
expect_usage_error "replay --class without --family" replay --class generic --index 1
expect_usage_error "replay --class nosuch" replay --family triangle --class nosuch --index 1
expect_usage_error "replay --scalar quad" replay --family triangle --class generic --index 1 --scalar quad
expect_usage_error "replay --index abc" replay --family triangle --class generic --index abc
expect_usage_error "replay of a case without \"family\"" replay "$WORK/missing_family.json"

mkdir -p "$WORK/empty_dir"
expect_usage_error "report of a directory without results.json" report "$WORK/empty_dir"
expect_usage_error "report of a missing directory" report "$WORK/no_such_dir"
mkdir -p "$WORK/bad_results" "$WORK/bad_schema"
printf '{"schema_version": 1, "tallies": [' >"$WORK/bad_results/results.json"
expect_usage_error "report of a truncated results.json" report "$WORK/bad_results"
printf '{"tallies": []}\n' >"$WORK/bad_schema/results.json"
expect_usage_error "report of a results.json without schema_version" report "$WORK/bad_schema"
if [ ! -e "$WORK/empty_dir/report.md" ] && [ ! -e "$WORK/bad_results/report.md" ] &&
  [ ! -e "$WORK/bad_schema/report.md" ]; then
  pass "failed reports wrote no report.md"
else
  fail "failed reports wrote no report.md"
fi

# ---------------------------------------------------------------------------------
# a small campaign, its report, and nothing half-written
small="$WORK/small"
run_rr small_run run --seed 3 --cases 100 --classes 'generic,shared_edge' --threads 2 --mesh-rays 16 \
  --mesh-image 4 -q -o "$small"
if [ "$rc" -eq 0 ] && [ -s "$small/results.json" ]; then
  pass "run writes results.json"
else
  fail "run writes results.json" "exit status: $rc" "stderr: $(head -c 400 "$WORK/small_run.err")"
fi
# ULP maps: every correct triangle, sphere and bezier kernel, both scalars; none with
# --no-maps. 256 x 256 cells, 64 x 64 for the patch's silhouette.
ulp_map_count() {
  "$PY" -c '
import json, re, sys
maps = json.load(open(sys.argv[1]))["ulp_maps"]
# The cells run-length encoded (results schema 3): runs of a length and a code letter.
def cells(runs):
    assert re.fullmatch(r"([1-9][0-9]*[a-h])*", runs), runs[:80]
    return sum(int(n) for n in re.findall(r"[0-9]+", runs))
size = lambda m: 4096 if m["map"] == "bezier_silhouette" else 65536
assert all(cells(m["runs"]) == m["width"] * m["height"] == size(m) for m in maps)
print(len(maps))
' "$1"
}
if [ "$(ulp_map_count "$small/results.json" 2>&1)" = 32 ]; then
  pass "results.json holds 32 complete ULP maps"
else
  fail "results.json holds 32 complete ULP maps" "$(ulp_map_count "$small/results.json" 2>&1 | tail -n 1)"
fi
run_rr no_maps run --seed 3 --cases 1 --classes generic --policies none --no-maps --no-meshes -q \
  -o "$WORK/no_maps"
if [ "$rc" -eq 0 ] && [ "$(ulp_map_count "$WORK/no_maps/results.json" 2>&1)" = 0 ]; then
  pass "run --no-maps writes no ULP maps"
else
  fail "run --no-maps writes no ULP maps" "exit status: $rc" "stderr: $(head -c 400 "$WORK/no_maps.err")"
fi
run_rr small_report report --no-plots "$small"
if [ "$rc" -eq 0 ] && [ -s "$small/report.md" ] && [ -s "$small/index.html" ] &&
   [ "$(cat "$WORK/small_report.out")" = "$small/index.html" ]; then
  pass "report writes report.md and index.html, and prints the path of index.html"
else
  fail "report writes report.md" "exit status: $rc" "stderr: $(head -c 400 "$WORK/small_report.err")"
fi
# A missing plotting library: a clear message naming the package; Markdown and HTML are
# still written, without images. The fake interpreter is Debian's with matplotlib hidden.
mkdir -p "$WORK/shadow/matplotlib"
echo 'raise ImportError("hidden by the test")' >"$WORK/shadow/matplotlib/__init__.py"
printf '#!/bin/sh\nPYTHONPATH=%s exec /usr/bin/python3 "$@"\n' "$WORK/shadow" >"$WORK/fakepy"
chmod +x "$WORK/fakepy"
cp -r "$small" "$WORK/noplot"
run_rr noplot report --python "$WORK/fakepy" "$WORK/noplot"
if [ "$rc" -eq 0 ] && grep -q "python3-matplotlib" "$WORK/noplot.err" && [ -s "$WORK/noplot/index.html" ] &&
   grep -q "Plot not drawn" "$WORK/noplot/report.md" && ! grep -q "<img" "$WORK/noplot/index.html"; then
  pass "without matplotlib: the message names python3-matplotlib, report.md and index.html are written without images"
else
  fail "without matplotlib: the message names python3-matplotlib, report.md and index.html are written without images" \
    "exit status: $rc" "stderr: $(head -c 400 "$WORK/noplot.err")"
fi
run_rr nopython report --python /nonexistent/python3 "$WORK/noplot"
if [ "$rc" -eq 0 ] && grep -q "plots skipped" "$WORK/nopython.err" && [ -s "$WORK/noplot/index.html" ]; then
  pass "without the interpreter: plots skipped, said on stderr, the report still written"
else
  fail "without the interpreter: plots skipped, said on stderr, the report still written" "exit status: $rc"
fi
# With matplotlib: the plots as PNG only; with --svg an SVG beside each PNG, linked from
# report.md; a report without --svg again removes them.
if "$PY" -c 'import matplotlib' 2>/dev/null; then
  cp -r "$small" "$WORK/svg"
  count() { find "$WORK/svg/plots" -name "*.$1" | wc -l; }
  run_rr png_only report "$WORK/svg"
  png=$(count png)
  if [ "$rc" -eq 0 ] && [ "$png" -gt 0 ] && [ "$(count svg)" -eq 0 ] && ! grep -q '\[SVG\]' "$WORK/svg/report.md"; then
    pass "report draws the plots as PNG only ($png)"
  else
    fail "report draws the plots as PNG only" "exit status: $rc, $png PNG, $(count svg) SVG"
  fi
  run_rr with_svg report --svg "$WORK/svg"
  if [ "$rc" -eq 0 ] && [ "$(count png)" -eq "$png" ] && [ "$(count svg)" -eq "$png" ] &&
     [ "$(grep -c '(\[SVG\](plots/[a-z0-9_]*\.svg))' "$WORK/svg/report.md")" -eq "$png" ]; then
    pass "report --svg writes an SVG beside each PNG and links it from report.md"
  else
    fail "report --svg writes an SVG beside each PNG and links it from report.md" \
      "exit status: $rc, $(count png) PNG, $(count svg) SVG" "stderr: $(head -c 300 "$WORK/with_svg.err")"
  fi
  run_rr png_again report "$WORK/svg"
  if [ "$rc" -eq 0 ] && [ "$(count svg)" -eq 0 ]; then
    pass "a report without --svg removes the SVGs of the last one"
  else
    fail "a report without --svg removes the SVGs of the last one" "$(count svg) SVG left"
  fi
else
  pass "# SKIP --svg: $PY has no matplotlib"
fi
for heading in '### Family `triangle`' '## 6. Claims' '## 1. Summary'; do
  if grep -qF -- "$heading" "$small/report.md" 2>/dev/null; then
    pass "report.md contains \"$heading\""
  else
    fail "report.md contains \"$heading\""
  fi
done

# A report on a malformed results.json leaves the existing report.md as it was.
cp "$small/report.md" "$WORK/report_before.md"
cp "$small/results.json" "$WORK/results_good.json"
head -c 2000 "$WORK/results_good.json" >"$small/results.json"
expect_usage_error "report of a truncated results.json beside an existing report.md" report "$small"
if cmp -s "$WORK/report_before.md" "$small/report.md"; then
  pass "report.md unchanged after a report on a truncated results.json"
else
  fail "report.md unchanged after a report on a truncated results.json"
fi
"$PY" -c '
import json, sys
with open(sys.argv[1]) as f:
    d = json.load(f)
del d["tallies"][0]["outcomes"]
with open(sys.argv[2], "w") as f:
    json.dump(d, f)
' "$WORK/results_good.json" "$small/results.json"
expect_usage_error "report of a results.json with a tally missing \"outcomes\"" report "$small"
if cmp -s "$WORK/report_before.md" "$small/report.md"; then
  pass "report.md unchanged after a report on a structurally malformed results.json"
else
  fail "report.md unchanged after a report on a structurally malformed results.json"
fi
if [ -z "$(find "$small" -name '*.tmp')" ]; then
  pass "no temporary files left behind by failed reports"
else
  fail "no temporary files left behind by failed reports" "$(find "$small" -name '*.tmp')"
fi

# A run that fails with a usage error leaves an existing results.json as it was.
cp "$WORK/results_good.json" "$small/results.json"
for bad in "--kernels nosuch" "--classes nosuch" "--cases 0" "--cases abc" "--bogus"; do
  # shellcheck disable=SC2086
  expect_usage_error "run $bad over an existing results.json" run $bad -q -o "$small"
  if cmp -s "$WORK/results_good.json" "$small/results.json"; then
    pass "results.json unchanged after run $bad"
  else
    fail "results.json unchanged after run $bad"
  fi
done

# ---------------------------------------------------------------------------------
# determinism: the thread count changes nothing outside "timings"; the seed does
# (the mesh level too, small: its results must not depend on the threads either)
# Every family but bezier, whose certified oracle takes milliseconds a case (3000 cases of
# each of its classes made this test 3.5 times longer), and bilinear, whose exact rational
# oracle takes about 0.3 ms a case (about 18 s a run here); their results' independence of
# the threads and the chunks is Campaign.SlowFamiliesResultsDoNotDependOnThreadsOrChunks'.
FAST_FAMILIES=$("$RR" list | awk '/^family / && $2 != "bezier" && $2 != "bilinear" {printf "%s%s.*", sep, $2; sep = ","}')
MESH_SMALL=(--kernels "$FAST_FAMILIES" --mesh-rays 48 --mesh-image 8)
run_rr det1 run --seed 7 --cases 3000 --threads 1 "${MESH_SMALL[@]}" -q -o "$WORK/A"
rc1=$rc
run_rr det2 run --seed 7 --cases 3000 --threads 2 "${MESH_SMALL[@]}" -q -o "$WORK/B"
rc2=$rc
run_rr det3 run --seed 8 --cases 3000 --threads 2 "${MESH_SMALL[@]}" -q -o "$WORK/C"
rc3=$rc
if [ "$rc1" -eq 0 ] && [ "$rc2" -eq 0 ] && [ "$rc3" -eq 0 ]; then
  pass "determinism runs exit 0"
else
  fail "determinism runs exit 0" "exit status: $rc1 $rc2 $rc3" \
    "stderr: $(cat "$WORK/det1.err" "$WORK/det2.err" "$WORK/det3.err" | head -c 600)"
fi
json_without_timings "$WORK/A/results.json" >"$WORK/A.notimings" 2>"$WORK/A.pyerr"
pa=$?
json_without_timings "$WORK/B/results.json" >"$WORK/B.notimings" 2>"$WORK/B.pyerr"
pb=$?
if [ "$pa" -eq 0 ] && [ "$pb" -eq 0 ] && [ -s "$WORK/A.notimings" ] &&
  cmp -s "$WORK/A.notimings" "$WORK/B.notimings"; then
  pass "--threads 1 and --threads 2 give the same results.json outside \"timings\""
else
  fail "--threads 1 and --threads 2 give the same results.json outside \"timings\"" \
    "python: $pa $pb $(cat "$WORK/A.pyerr" "$WORK/B.pyerr" | head -c 300)"
fi

# A mesh-level example replays: its ray, the exact events, every kernel's brute force and the
# BVH's answers.
"$PY" -c '
import json, sys
m = json.load(open(sys.argv[1]))["meshes"]
for t in m["kernels"] + m["structures"]:
    for key in ("leak_example", "false_hit_example", "example"):
        if t.get(key) is not None:
            json.dump(m["examples"][t[key]], open(sys.argv[2], "w"))
            sys.exit(0)
sys.exit(1)' "$WORK/A/results.json" "$WORK/mesh_case.json"
found=$?
run_rr mesh_replay replay "$WORK/mesh_case.json"
if [ "$found" -eq 0 ] && [ "$rc" -eq 0 ] && grep -q '^exact: ' "$WORK/mesh_replay.out" &&
   grep -q '^brute force triangle.woop_watertight ' "$WORK/mesh_replay.out" &&
   grep -Eq '^bvh.sah +aabb.robust ' "$WORK/mesh_replay.out" &&
   grep -Eq '^bsp +aabb.robust +triangle.woop_watertight +\[wrong.first_leaf_hit\] ' "$WORK/mesh_replay.out"; then
  pass "a mesh-level example of results.json replays"
else
  fail "a mesh-level example of results.json replays" "found $found, exit $rc" \
    "$(head -c 400 "$WORK/mesh_replay.out" "$WORK/mesh_replay.err" 2>/dev/null)"
fi
if "$PY" -c '
import json, sys
with open(sys.argv[1]) as f:
    t = json.load(f)["timings"]
assert isinstance(t, dict) and "wall_seconds" in t
' "$WORK/A/results.json" 2>/dev/null; then
  pass "results.json keeps timings under \"timings\""
else
  fail "results.json keeps timings under \"timings\""
fi
if "$PY" -c '
import json, sys
def tallies(p):
    with open(p) as f:
        return json.load(f)["tallies"]
sys.exit(0 if tallies(sys.argv[1]) != tallies(sys.argv[2]) else 1)
' "$WORK/A/results.json" "$WORK/C/results.json"; then
  pass "--seed 7 and --seed 8 give different tallies"
else
  fail "--seed 7 and --seed 8 give different tallies"
fi

# ---------------------------------------------------------------------------------
# replay
run_rr replay_gen replay --family triangle --seed 1 --class near_edge --index 5 --scalar float
if [ "$rc" -eq 0 ]; then pass "replay --family triangle --seed 1 --class near_edge --index 5 --scalar float exits 0"; else
  fail "replay --family triangle --seed 1 --class near_edge --index 5 --scalar float exits 0" "exit status: $rc" \
    "stderr: $(head -c 400 "$WORK/replay_gen.err")"
fi
if [ "$(grep -c '^exact: ' "$WORK/replay_gen.out")" -eq 1 ]; then
  pass "replay prints one \"exact:\" line"
else
  fail "replay prints one \"exact:\" line" "stdout: $(head -c 600 "$WORK/replay_gen.out" | tr '\n' '~')"
fi
for k in "${all_kernels[@]}"; do
  n=$(grep -cE "^[[:space:]]*${k//./\\.}: " "$WORK/replay_gen.out")
  if [ "$n" -eq 1 ]; then pass "replay prints one line for $k"; else
    fail "replay prints one line for $k" "lines: $n"
  fi
done
# Every family's generated cases replay, with an exact line and its kernels' lines.
mapfile -t families < <(grep -Eo '^family [a-z_]+' "$WORK/list.out" | cut -d' ' -f2)
for fam in "${families[@]}"; do
  cls=$(awk -v f="$fam" '$1 == "family" {cur = $2} cur == f && /^  classes:/ {getline; print $1; exit}' "$WORK/list.out")
  run_rr "replay_$fam" replay --family "$fam" --seed 2 --class "$cls" --index 3 --scalar double
  first_kernel=$(grep -Eo "^[[:space:]]+${fam}\.[a-z_]+" "$WORK/list.out" | head -n 1 | tr -d ' ')
  if [ "$rc" -eq 0 ] && grep -q '^exact: ' "$WORK/replay_$fam.out" &&
     grep -qE "^${first_kernel//./\\.}: " "$WORK/replay_$fam.out"; then
    pass "replay --family $fam --class $cls works"
  else
    fail "replay --family $fam --class $cls works" "exit status: $rc" "stdout: $(head -c 400 "$WORK/replay_$fam.out" | tr '\n' '~')"
  fi
done
expect_usage_error "replay of an unknown family" replay --family nosuch --class generic --index 0
expect_usage_error "replay of a class the family lacks" replay --family sphere --class shared_edge --index 0

# The same case twice gives the same output.
run_rr replay_gen2 replay --family triangle --seed 1 --class near_edge --index 5 --scalar float
if cmp -s "$WORK/replay_gen.out" "$WORK/replay_gen2.out"; then
  pass "replay is deterministic"
else
  fail "replay is deterministic"
fi

# A worst-case record from a results.json replays, and says what the campaign said.
worst="$WORK/worst_case.json"
if "$PY" -c '
import json, sys
with open(sys.argv[1]) as f:
    d = json.load(f)
# The most severe worst case of any tally (a leak or a wrong decision if there is one).
best = None
for t in d["tallies"]:
    if t["worst"] and (best is None or t["worst"][0]["rank"] > best["rank"]):
        best = t["worst"][0]
if best is None:
    sys.exit(1)
with open(sys.argv[2], "w") as f:
    json.dump(best["case"], f, indent=1)
print(best["case"]["kernel"], best["case"]["outcome"])
' "$WORK/A/results.json" "$worst" >"$WORK/worst_kernel.txt"; then
  read -r worst_kernel worst_outcome <"$WORK/worst_kernel.txt"
  expect_replay replay_worst "$worst" '^exact: ' \
    "a worst-case record from results.json replays with exit 0"
  if grep -qE "^[[:space:]]*${worst_kernel//./\\.}: .*-> ${worst_outcome}(,|\$)" "$WORK/replay_worst.out"; then
    pass "the replayed worst case gives $worst_kernel the campaign's outcome ($worst_outcome)"
  else
    fail "the replayed worst case gives $worst_kernel the campaign's outcome ($worst_outcome)" \
      "stdout: $(head -c 800 "$WORK/replay_worst.out" | tr '\n' '~')"
  fi
  # Its input object alone replays too.
  "$PY" -c '
import json, sys
with open(sys.argv[1]) as f:
    d = json.load(f)
with open(sys.argv[2], "w") as f:
    json.dump(d["input"], f)
' "$worst" "$WORK/worst_input.json"
  run_rr replay_input replay "$WORK/worst_input.json"
  if [ "$rc" -eq 0 ] && cmp -s "$WORK/replay_worst.out" "$WORK/replay_input.out"; then
    pass "the record's \"input\" alone replays the same"
  else
    fail "the record's \"input\" alone replays the same" "exit status: $rc"
  fi
else
  fail "results.json of the determinism run has a worst case to replay"
fi

# ---------------------------------------------------------------------------------
# recommend: reads the determinism run's secondary-ray tallies
run_rr rec1 recommend "$WORK/A"
if [ "$rc" -eq 0 ] && grep -q "triangle.moller_trumbore | float | offset_error_bound | offset_error_bound | 0 / " "$WORK/rec1.out" &&
   grep -q "tmin_abs" "$WORK/rec1.out"; then
  pass "recommend names a clean offset_error_bound for moller_trumbore in float, and tmin_abs rows"
else
  fail "recommend names a clean offset_error_bound for moller_trumbore in float, and tmin_abs rows" \
    "exit status: $rc" "stdout: $(head -c 600 "$WORK/rec1.out" | tr '\n' '~')" "stderr: $(cat "$WORK/rec1.err")"
fi
run_rr rec2 recommend "$WORK/A" --kernel triangle.woop_watertight --scale 2^-20
if [ "$rc" -eq 0 ] && ! grep -q "moller_trumbore" "$WORK/rec2.out" && grep -q "woop_watertight" "$WORK/rec2.out"; then
  pass "recommend --kernel --scale keeps only that kernel"
else
  fail "recommend --kernel --scale keeps only that kernel" "exit status: $rc"
fi
expect_usage_error "recommend --scale that is no power of two" recommend "$WORK/A" --scale 3.5
expect_usage_error "recommend on a directory without results" recommend "$WORK/nothing_here"
expect_usage_error "recommend for an unknown kernel" recommend "$WORK/A" --kernel triangle.nope
expect_usage_error "run --policies matching nothing" run --policies bogus -o "$WORK/never"

# the FMA twins: never in the default campaign; offered, and run, only where the CPU has FMA
if "$PY" -c '
import json, sys
with open(sys.argv[1]) as f:
    kernels = json.load(f)["kernels"]
sys.exit(0 if kernels and all(k["build"] == "" and "@fma" not in k["name"] for k in kernels) else 1)
' "$WORK/A/results.json"; then
  pass "the default campaign runs no FMA twin"
else
  fail "the default campaign runs no FMA twin"
fi
export RAYROBUST_NO_FMA=1
run_rr list_no_fma list
if [ "$rc" -eq 0 ] && ! grep -q '@fma' "$WORK/list_no_fma.out" &&
  [ "$(tail -n 1 "$WORK/list_no_fma.out")" = "no FMA build variants: the FMA variants are refused here: RAYROBUST_NO_FMA is set" ]; then
  pass "without FMA, list offers no twin and says why"
else
  fail "without FMA, list offers no twin and says why" "exit status: $rc" \
    "last line: $(tail -n 1 "$WORK/list_no_fma.out")"
fi
expect_usage_error "run --fma without FMA" run --fma --cases 1 -q -o "$WORK/never"
expect_usage_error "run --kernels '*@fma' without FMA" run --kernels '*@fma' --cases 1 -q -o "$WORK/never"
unset RAYROBUST_NO_FMA
if grep -q '@fma' "$WORK/list.out"; then
  run_rr fma_run run --kernels 'triangle.woop*' --fma --classes shared_edge --cases 50 -q -o "$WORK/fma"
  if [ "$rc" -eq 0 ] && "$PY" -c '
import json, sys
with open(sys.argv[1]) as f:
    d = json.load(f)
builds = {k["name"]: k["build"] for k in d["kernels"]}
env = d["environment"]["fma_contraction"]
assert builds == {"triangle.woop_watertight": "", "triangle.woop_watertight@fma": "fma"}, builds
assert env["kernels"] is False and env["fma_variants"] is True and env["cpu_has_fma"] is True, env
assert "-ffp-contract=fast" in env["fma_flags"] and "-mfma" in env["fma_flags"], env
' "$WORK/fma/results.json"; then
    pass "run --fma runs each selected kernel and its FMA twin, and records the FMA build"
  else
    fail "run --fma runs each selected kernel and its FMA twin, and records the FMA build" \
      "exit status: $rc" "stderr: $(head -c 400 "$WORK/fma_run.err")"
  fi
else
  pass "# SKIP the FMA twins are not offered here: $(tail -n 1 "$WORK/list.out")"
fi

# ---------------------------------------------------------------------------------
# histogram: what the generators draw, the same on every run
run_rr hist1 histogram --family triangle --classes generic --cases 400 --bin 8
cp "$WORK/hist1.out" "$WORK/hist1.first"
run_rr hist2 histogram --family triangle --classes generic --cases 400 --bin 8
if [ "$rc" -eq 0 ] && grep -q '^family triangle (double, seed 1, 400 cases per class: generic)' \
  "$WORK/hist1.first" && grep -q '^  cases 400, with an exact t ahead [0-9]' "$WORK/hist1.first" &&
  cmp -s "$WORK/hist1.first" "$WORK/hist2.out"; then
  pass "histogram prints a family's draws, identically on every run"
else
  fail "histogram prints a family's draws, identically on every run" "exit status: $rc" \
    "stdout: $(head -c 400 "$WORK/hist1.first" | tr '\n' '~')"
fi
# Exact t reaches far below 1/8 and far above 8 (directions 2^-40 .. 2^40 times the aim).
if "$PY" -c '
import re, sys
rows = [tuple(map(int, m.groups())) for m in
        (re.match(r"\s+(-?\d+) \.\. -?\d+\s+(\d+)\s+(\d+)$", l) for l in open(sys.argv[1])) if m]
t_exponents = [k for k, t, d in rows if t > 0]
assert min(t_exponents) <= -24 and max(t_exponents) >= 24, rows
' "$WORK/hist1.first"; then
  pass "histogram: generic triangle cases have exact t below 2^-24 and above 2^24"
else
  fail "histogram: generic triangle cases have exact t below 2^-24 and above 2^24" \
    "stdout: $(head -c 600 "$WORK/hist1.first" | tr '\n' '~')"
fi
expect_usage_error "histogram of an unknown family" histogram --family nosuch
expect_usage_error "histogram with --bin 0" histogram --bin 0
expect_usage_error "histogram with --scalar half" histogram --scalar half

echo "# $checks checks, $failures failed"
[ "$failures" -eq 0 ]
