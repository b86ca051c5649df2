#!/usr/bin/env bash
# Plugins end to end (include/rayrobust/plugin.h, issue 12): a C plugin's kernels listed,
# run and replayed beside the built-in ones, deterministic across threads, a kernel in one
# scalar only; and every broken plugin refused with one line and exit status 2.
# Usage: plugin_test.sh RAYROBUST PLUGIN_DIR WORKDIR
set -u
. "$(dirname "$0")/../support/checks.sh"  # need_args, pass, fail, $failures, $checks
need_args 3 "RAYROBUST PLUGIN_DIR WORKDIR" "$@"
RR=$1
DIR=$2
WORK=$3
rm -rf "$WORK" && mkdir -p "$WORK"
PY=/usr/bin/python3 # Debian's interpreter (the one first on PATH may be another)
GOOD="$DIR/cmt_plugin.so"

# --- listed ---------------------------------------------------------------------------
if "$RR" list --plugin "$GOOD" >"$WORK/list.out" 2>"$WORK/list.err" &&
  grep -q '^plugin cmt 1.0 (.*cmt_plugin.so): 2 kernels$' "$WORK/list.out" &&
  grep -q '^    cmt:moller_trumbore$' "$WORK/list.out" &&
  grep -q '^    cmt:textbook  \[double only\]$' "$WORK/list.out"; then
  pass "list --plugin shows the plugin and its kernels"
else
  fail "list --plugin" "$(head -c 400 "$WORK/list.err")" "$(grep -n cmt "$WORK/list.out")"
fi
if "$RR" list --claims | grep -q '^generic_decisions: '; then
  pass "list --claims names the catalogue"
else
  fail "list --claims"
fi

# --- run: judged like a built-in kernel, the same results whatever the thread count ------
RUN=(run --plugin "$GOOD" --kernels 'cmt:*,triangle.moller_trumbore' --classes generic,near_edge
  --cases 3000 --no-maps --policies none -q)
if "$RR" "${RUN[@]}" --threads 1 -o "$WORK/t1" 2>"$WORK/t1.err" &&
  "$RR" "${RUN[@]}" --threads 2 -o "$WORK/t2" 2>"$WORK/t2.err"; then
  pass "run --plugin exits 0"
else
  fail "run --plugin" "$(head -c 400 "$WORK/t1.err")" "$(head -c 400 "$WORK/t2.err")"
fi
if "$PY" - "$WORK/t1/results.json" "$WORK/t2/results.json" <<'PYEOF'; then
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for r in (a, b):
    r.pop("timings", None); r.pop("environment", None)
assert a == b, "results differ between --threads 1 and 2"
tallies = {(t["kernel"], t["scalar"], t["class"]) for t in a["tallies"]}
for s in ("float", "double"):
    assert ("cmt:moller_trumbore", s, "near_edge") in tallies, s
assert ("cmt:textbook", "double", "generic") in tallies  # the sphere family's class
assert ("cmt:textbook", "float", "generic") not in tallies  # it has no float kernel
claims = {(c["kernel"], c["scalar"], c["claim"]): c for c in a["claims"]}
g = claims[("cmt:moller_trumbore", "float", "generic_decisions")]
assert g["tried"] > 0 and g["broken"] == 0, g
# A plugin kernel's worst cases replay with its plugin.
worst = [w["case"] for t in a["tallies"] if t["kernel"] == "cmt:moller_trumbore" for w in t["worst"]]
assert worst and all(w["replay"].startswith("rayrobust replay --plugin ") for w in worst), worst[:1]
# Every case of every class and scalar was judged.
out = {(t["kernel"], t["scalar"], t["class"]): t["outcomes"] for t in a["tallies"]}
for (k, s, c), o in out.items():
    if k == "cmt:moller_trumbore":
        assert sum(o.values()) == 3000, (k, s, c)
PYEOF
  pass "plugin kernels are tallied and their claims checked, identically at 1 and 2 threads"
else
  fail "plugin results"
fi
if "$RR" run --plugin "$GOOD" --kernels 'cmt:textbook' --classes generic --cases 500 --no-maps \
  --policies none -q -o "$WORK/sphere" 2>"$WORK/sphere.err" &&
  "$PY" -c "
import json,sys
r=json.load(open('$WORK/sphere/results.json'))
s={t['scalar'] for t in r['tallies'] if t['kernel']=='cmt:textbook'}
sys.exit(0 if s=={'double'} else 1)"; then
  pass "a kernel in double only runs in double only"
else
  fail "double-only kernel" "$(head -c 400 "$WORK/sphere.err")"
fi
if "$RR" replay --plugin "$GOOD" --family triangle --class generic --index 7 --scalar float \
  >"$WORK/replay.out" 2>&1 && grep -q '^cmt:moller_trumbore: ' "$WORK/replay.out"; then
  pass "replay --plugin runs the plugin's kernel on the case"
else
  fail "replay --plugin" "$(head -c 400 "$WORK/replay.out")"
fi

# --- a scene kernel: one call over the whole mesh ------------------------------------------
# scn:mesh is the float Moller-Trumbore of cmt as a scene kernel (the nearest of its hits on the
# case's mesh): every tally, the policies' too, must be the same as cmt's, and it names the
# triangle hit (the barycentrics are judged against that triangle's).
if "$RR" run --plugin "$GOOD" --plugin "$DIR/scene_plugin.so" --kernels 'cmt:moller_trumbore,scn:mesh' \
  --classes generic,shared_edge,shared_vertex,secondary --cases 2000 --policy-cases 500 --no-maps \
  -q -o "$WORK/scene" 2>"$WORK/scene.err" && "$PY" - "$WORK/scene/results.json" <<'PYEOF'; then
import json, sys
r = json.load(open(sys.argv[1]))
def tallies(kernel):
    out = {}
    for t in r["tallies"]:
        if t["kernel"] == kernel and t["scalar"] == "float":
            t = dict(t); t.pop("kernel")
            for w in t.get("worst", []):
                w["case"].pop("kernel", None); w["case"].pop("replay", None)
                w["case"]["input"].pop("kernel", None)
            out[(t["class"], t["policy"], t["param"])] = t
    return out
a, b = tallies("cmt:moller_trumbore"), tallies("scn:mesh")
assert a.keys() == b.keys() and len(a) > 8, sorted(a)
for k in a:
    assert a[k] == b[k], k
leaks = sum(t["outcomes"]["leak"] + t["outcomes"]["correct_hit"] for k, t in b.items()
            if k[0] == "shared_edge" and k[1] == "none")
assert leaks > 0
assert any(k[0] == "secondary" for k in b), "no secondary tallies for the scene kernel"
PYEOF
  pass "a scene kernel over the whole mesh gives what the same kernel gives triangle by triangle"
else
  fail "scene kernel" "$(head -c 400 "$WORK/scene.err")"
fi

# At the mesh level a library's scene kernel is asked every ray of a scene over one scene built
# for them: scn:mesh (Moller-Trumbore over the whole mesh) must give what the built-in brute
# force of the same kernel gives, row for row; crs:mesh, the same crashing on about one ray in a
# thousand, keeps every other ray's answer and counts the rays it crashed on as failures.
if "$RR" run --plugin "$DIR/scene_plugin.so" --plugin "$DIR/crash_scene_plugin.so" \
  --kernels 'aabb.robust,triangle.moller_trumbore,scn:mesh,crs:mesh' --classes generic --cases 1 \
  --policies none --no-maps --mesh-rays 64 --mesh-image 16 -q -o "$WORK/mesh" \
  2>"$WORK/mesh.err" && "$PY" - "$WORK/mesh/results.json" <<'PYEOF'; then
import json, sys
m = json.load(open(sys.argv[1]))["meshes"]
failures = m["kernel_columns"].index("failures")  # by name, not position
rows = {(k["scene"], k["scalar"], k["kernel"]): k for k in m["kernels"]}
scenes = {s["name"] for s in m["scenes"]}
assert len(scenes) >= 4, scenes
failed = 0
for s in scenes:
    mt, scn, crs = (rows[(s, "float", k)] for k in ("triangle.moller_trumbore", "scn:mesh", "crs:mesh"))
    assert scn.get("library") and crs.get("library") and not mt.get("library")
    assert scn["by_class"] == mt["by_class"], (s, scn["by_class"], mt["by_class"])
    assert (s, "double", "scn:mesh") not in rows  # it has no double kernel
    for a, b in zip(crs["by_class"], mt["by_class"]):
        assert a[0] == b[0], (s, a, b)  # every ray counted, answered or failed
        failed += a[failures]
    if crs["failure_example"] is not None:
        example = m["examples"][crs["failure_example"]]
        assert example["failure"].startswith("signal 11"), example
assert failed > 0, "no ray of crs:mesh failed"
PYEOF
  pass "the mesh level asks a library's scene of every ray: the same answers as its brute force, crashes counted per ray"
else
  fail "mesh level library" "$(head -c 400 "$WORK/mesh.err")"
fi

# --- a kernel that crashes or hangs: the run goes on, the case is named ----------------
CRASH="$DIR/crash_plugin.so"
# With the policies, whose tallies the kernels' own runs must put back in place.
BOTH=(--kernels 'crash:*,triangle.moller_trumbore' --classes generic,near_edge --cases 3000
  --no-maps --policy-cases 1000 -q)
if "$RR" run --plugin "$CRASH" "${BOTH[@]}" -o "$WORK/crash" 2>"$WORK/crash.err" &&
  "$RR" run --kernels triangle.moller_trumbore --classes generic,near_edge --cases 3000 --no-maps \
    --policy-cases 1000 -q -o "$WORK/alone" 2>>"$WORK/crash.err" &&
  "$PY" - "$WORK/crash/results.json" "$WORK/alone/results.json" >"$WORK/crash.replay" <<'PYEOF'; then
import json, sys
crash, alone = (json.load(open(p)) for p in sys.argv[1:3])
t = [t for t in crash["tallies"] if t["kernel"] == "crash:moller_trumbore" and t["scalar"] == "float"]
crashes = [c for x in t for c in x.get("crashes", [])]
assert crashes, "no crash recorded"
assert all("signal 11" in c["failure"] and c["replay"].startswith("rayrobust replay --plugin ")
           for c in crashes), crashes
# every case is counted once: the crashed ones in crashed, the others in the tally; the
# examples are the first 5 crashed cases by index (results schema 3)
plain = [x for x in t if x["policy"] == "none"]
assert plain and all(x["cases"] + x.get("crashed", 0) == 3000 for x in plain), plain
assert all(len(x.get("crashes", [])) == min(x.get("crashed", 0), 5) and
           [c["index"] for c in x.get("crashes", [])] == sorted(c["index"] for c in x.get("crashes", []))
           for x in t), t
# its policy points are those of t_min (the only bound ABI 1 carries), not edge tolerances
points = {x["policy"] for x in t} - {"none"}
assert points == {"tmin_abs", "tmin_rel"}, points
# every claim of the kernel in float is broken, a crash its counterexample
claims = [c for c in crash["claims"] if c["kernel"] == "crash:moller_trumbore" and
          c["scalar"] == "float" and c["policy"] == ""]
plain_crashes = sum(x.get("crashed", 0) for x in t if x["policy"] == "none")
assert claims and all(c["broken"] >= plain_crashes and
                      c["counterexample"]["outcome"] == "crashed" for c in claims), claims
# the other kernels' results are those of a run without the plugin
mine = lambda r: [x for x in r["tallies"] if x["kernel"] == "triangle.moller_trumbore"]
assert mine(crash) == mine(alone), "the built-in kernel's tallies changed"
print(crashes[0]["replay"])
PYEOF
  pass "a crashing plugin kernel: the run finishes, names the cases, keeps the other kernels' results"
else
  fail "crashing plugin" "$(head -c 400 "$WORK/crash.err")"
fi
if "$RR" run --plugin "$CRASH" "${BOTH[@]}" --threads 1 -o "$WORK/crash1" 2>"$WORK/crash1.err" &&
  "$PY" - "$WORK/crash/results.json" "$WORK/crash1/results.json" <<'PYEOF'; then
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for r in (a, b):
    r.pop("timings", None); r.pop("environment", None)
assert a == b
PYEOF
  pass "with a crashing kernel the results are the same at 1 and 2 threads"
else
  fail "crashing kernel: results differ between thread counts" "$(head -c 300 "$WORK/crash1.err")"
fi
SCHEMA="$(dirname "$0")/../../reports/results.schema.json"
if "$PY" "$(dirname "$0")/../report/schema_test.py" "$SCHEMA" "$WORK/crash/results.json" \
  >"$WORK/schema.out" 2>&1 && "$RR" report --no-plots "$WORK/crash" >"$WORK/report.out" 2>&1; then
  pass "the results with crashes match the schema, and the report reads them"
else
  fail "results with crashes" "$(tail -c 400 "$WORK/schema.out")" "$(tail -c 400 "$WORK/report.out")"
fi
# The replay command reproduces the crash (the rayrobust binary of this test for "rayrobust").
REPLAY=$(head -1 "$WORK/crash.replay")
read -r -a replay_args <<<"${REPLAY#rayrobust }"
("$RR" "${replay_args[@]}" >"$WORK/replay_crash.out" 2>&1)
rc=$?
[ "$rc" -eq 139 ] && pass "its replay command reproduces the crash (status $rc)" ||
  fail "replay of the crashed case" "status $rc" "$(head -c 300 "$WORK/replay_crash.out")"
if "$RR" run --plugin "$DIR/hang_plugin.so" --kernels 'hang:*' --classes generic --cases 300 \
  --no-maps --policies none -q -o "$WORK/hang" 2>"$WORK/hang.err"; then
  if "$PY" -c "
import json,sys
r=json.load(open('$WORK/hang/results.json'))
c=[c for t in r['tallies'] if t['scalar']=='float' for c in t.get('crashes',[])]
sys.exit(0 if c and all('(a hang)' in x['failure'] for x in c) else 1)"; then
    pass "a hanging plugin kernel: the run finishes and names the case"
  else
    fail "hanging plugin: no hang recorded"
  fi
else
  fail "hanging plugin" "$(head -c 400 "$WORK/hang.err")"
fi

# A hang is work past the limit, not time: a case that sleeps (as a worker does on a loaded
# machine, where it gets part of a core) past the unit's limit is not a hang, and a unit of many
# slow cases, none a hang alone, records none; either kernel's results are those of the plain
# plugin (cmt) in the same run. (300 cases, two kernels: the unit's limit is 2.8 s of processor
# time; the sleeper sleeps 4 s on one case, the slow one works 3 s.)
for k in sleep slow; do
  if "$RR" run --plugin "$DIR/${k}_plugin.so" --plugin "$DIR/cmt_plugin.so" \
    --kernels "$k:moller_trumbore,cmt:moller_trumbore" --classes generic --cases 300 --no-maps \
    --policies none -q -o "$WORK/$k" 2>"$WORK/$k.err" &&
    "$PY" - "$WORK/$k/results.json" "$k" <<'PYEOF'; then
import json, sys
r = json.load(open(sys.argv[1]))
def tallies(prefix):  # in the words of cmt (its kernel names and replay commands)
    t = [x for x in r["tallies"] if x["kernel"].startswith(prefix + ":")]
    return json.loads(json.dumps(t).replace(prefix + ":", "cmt:").replace(prefix + "_plugin", "cmt_plugin"))
cmt = tallies("cmt")
assert cmt and all(x["cases"] == 300 and not x.get("crashed") for x in cmt), cmt
mine = tallies(sys.argv[2])
assert mine == cmt, [x.get("crashes") for x in mine]
PYEOF
    pass "a kernel that is $k records no hang: the results of the plain kernel"
  else
    fail "$k plugin: a hang recorded, or results differ" "$(head -c 400 "$WORK/$k.err")"
  fi
done

# A kernel's error status is a failure of that case, recorded as a crash is, in a worker and
# out of one alike (the crash plugin's cases, with the same indices).
if "$RR" run --plugin "$DIR/status_plugin.so" --plugin "$CRASH" --kernels 'status:*,crash:*' \
  --classes generic --cases 3000 --no-maps --policies none -q -o "$WORK/status" \
  2>"$WORK/status.err" && "$PY" - "$WORK/status/results.json" <<'PYEOF'; then
import json, sys
r = json.load(open(sys.argv[1]))
def crashes(kernel):
    return {c["index"]: c["failure"] for t in r["tallies"] if t["kernel"] == kernel
            and t["scalar"] == "float" for c in t.get("crashes", [])}
s, c = crashes("status:moller_trumbore"), crashes("crash:moller_trumbore")
assert s and s.keys() == c.keys(), (s, c)
assert all(f == "the kernel returned the error status 7" for f in s.values()), s
assert all(f.startswith("signal 11 (Segmentation fault)") for f in c.values()), c
PYEOF
  pass "an error status is recorded per case like a crash (the same cases, its own words)"
else
  fail "error status" "$(head -c 400 "$WORK/status.err")"
fi

# RAYROBUST_UNSUPPORTED is no failure: those cases (the crash plugin's, the same indices) are
# left out of the kernel's outcomes and counted as "unsupported", none recorded as a crash.
if "$RR" run --plugin "$DIR/unsupported_plugin.so" --plugin "$CRASH" \
  --kernels 'unsup:*,crash:*' --classes generic --cases 3000 --no-maps --policies none -q \
  -o "$WORK/unsup" 2>"$WORK/unsup.err" && "$PY" - "$WORK/unsup/results.json" <<'PYEOF'; then
import json, sys
r = json.load(open(sys.argv[1]))
def tally(kernel):
    return [t for t in r["tallies"] if t["kernel"] == kernel and t["scalar"] == "float"][0]
u, c = tally("unsup:moller_trumbore"), tally("crash:moller_trumbore")
crashed = c.get("crashed", 0)
assert crashed > 0 and not u.get("crashes"), (u.get("crashes"), crashed)
assert u["counters"].get("unsupported") == crashed, (u["counters"], crashed)
assert sum(u["outcomes"].values()) == 3000 - crashed, u["outcomes"]
PYEOF
  pass "an unsupported primitive is counted apart, not as a crash"
else
  fail "unsupported status" "$(head -c 400 "$WORK/unsup.err")"
fi

# --- refused ----------------------------------------------------------------------------
refused missing_file "plugin $WORK/none.so: cannot load it: " list --plugin "$WORK/none.so"
refused not_a_library "cannot load it: " list --plugin "$WORK/list.out"
refused no_entry "exports no rayrobust_plugin_entry" list --plugin "$DIR/no_entry_plugin.so"
refused wrong_version "built for plugin ABI version 99; this rayrobust reads version 2" \
  list --plugin "$DIR/bad_version_plugin.so"
refused unknown_family 'kernel moller_trumbore: unknown family "torus" \(there are: triangle, ' \
  run --plugin "$DIR/bad_family_plugin.so" -o "$WORK/never"
refused unknown_claim 'kernel moller_trumbore: unknown claim "never_wrong"' \
  list --plugin "$DIR/bad_claim_plugin.so"
refused bound_claim 'claim t_accuracy is checked against the kernel.s own derived error bound' \
  list --plugin "$DIR/bound_claim_plugin.so"
refused half_scene 'kernel mesh: a scene kernel needs all three of scene_build, ' \
  list --plugin "$DIR/half_scene_plugin.so"
refused loaded_twice 'a plugin named cmt is loaded already' list --plugin "$GOOD" --plugin "$GOOD"
[ ! -e "$WORK/never" ] && pass "a refused plugin writes no output directory" ||
  fail "a refused plugin left $WORK/never"

echo "# $checks checks, $failures failed"
[ "$failures" -eq 0 ]
