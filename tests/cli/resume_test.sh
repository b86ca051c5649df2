#!/usr/bin/env bash
# Resume after a crash (issue 10): a campaign killed with kill -9 at several points, or
# stopped by SIGINT, and then finished with `rayrobust run --resume DIR`, gives results
# byte-identical (outside timings) to an uninterrupted run; a resume that cannot be is
# refused. Usage: resume_test.sh RAYROBUST WORKDIR
set -u
. "$(dirname "$0")/../support/checks.sh"  # need_args, pass, fail, $failures, $checks
. "$(dirname "$0")/cli_setup.sh"          # $RR, $WORK (fresh), $PY

# A campaign of a few seconds with every kind of group: primary classes, policy sweeps
# and the secondary class, two families.
CAMPAIGN=(--kernels 'sphere.*,plane.*' --cases 20000 --policy-cases 2000 --no-maps -q)

# stripped FILE: the results without their timings, as one line of sorted JSON.
stripped() {
  $PY -c 'import json,sys; r=json.load(open(sys.argv[1])); r.pop("timings"); print(json.dumps(r, sort_keys=True))' "$1"
}

"$RR" run "${CAMPAIGN[@]}" -o "$WORK/whole" 2>"$WORK/whole.err" || fail "the uninterrupted run" "$(cat "$WORK/whole.err")"
stripped "$WORK/whole/results.json" >"$WORK/whole.txt"

# Waits until the run PID has written its checkpoint's campaign into DIR (or has ended):
# kill points are counted from there, so that they fall inside the campaign however
# slowly the machine (or a sanitizer build) starts it.
await_checkpoint() {
  local pid=$1 dir=$2
  for _ in $(seq 1 600); do
    [ -f "$dir/.checkpoint/campaign.json" ] && return 0
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.1
  done
}

# kill -9 at once: before the run has a checkpoint, --resume refuses and says there is
# none; if the run got as far as writing one, the resume finishes it.
dir="$WORK/killed_at_once"
"$RR" run "${CAMPAIGN[@]}" --checkpoint-seconds 0 -o "$dir" 2>/dev/null &
pid=$!
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
"$RR" run --resume "$dir" -q 2>"$dir.err"
rc=$?
if { [ "$rc" -eq 2 ] && grep -q "no checkpoint there" "$dir.err" && [ ! -e "$dir/results.json" ]; } ||
  { [ "$rc" -eq 0 ] && stripped "$dir/results.json" | cmp -s - "$WORK/whole.txt"; }; then
  pass "kill -9 at once: --resume refuses (no checkpoint yet) or finishes the same results"
else
  fail "kill -9 at once, then --resume" "exit status: $rc" "$(head -c 300 "$dir.err")"
fi

# kill -9 at a point in time after the checkpoint is there, then resume (itself killed
# once, at the second point, when one is given), then resume to the end.
for points in "0.2" "0.7" "1.5" "3" "1 0.5" "2 1"; do
  set -- $points
  dir="$WORK/killed_${1}_${2:-none}"
  "$RR" run "${CAMPAIGN[@]}" --checkpoint-seconds 0 -o "$dir" 2>/dev/null &
  pid=$!
  await_checkpoint "$pid" "$dir"
  sleep "$1"
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  if [ -n "${2:-}" ]; then
    "$RR" run --resume "$dir" --checkpoint-seconds 0 -q 2>/dev/null &
    pid=$!
    sleep "$2"
    kill -9 "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  fi
  if [ -e "$dir/results.json" ] && [ ! -d "$dir/.checkpoint" ]; then
    # The run finished before the kill: nothing to resume, and nothing to test.
    echo "# kill at $points s came after the run had finished"
    resumed=0
  else
    "$RR" run --resume "$dir" -q 2>"$dir.err"
    resumed=$?
  fi
  if [ "$resumed" -eq 0 ] && stripped "$dir/results.json" | cmp -s - "$WORK/whole.txt" &&
    [ ! -d "$dir/.checkpoint" ]; then
    pass "kill -9 at $points s, then --resume: the uninterrupted results, checkpoint removed"
  else
    fail "kill -9 at $points s, then --resume" "exit status: $resumed" "$(head -c 300 "$dir.err" 2>/dev/null)"
  fi
done

# SIGINT: exit 130, the resume command printed, the checkpoint kept; the resume finishes.
dir="$WORK/sigint"
"$RR" run "${CAMPAIGN[@]}" --checkpoint-seconds 0 -o "$dir" 2>"$WORK/sigint.err" &
pid=$!
await_checkpoint "$pid" "$dir"
sleep 0.5
kill -INT "$pid"
wait "$pid"
rc=$?
if [ "$rc" -eq 130 ] && grep -q "Resume with: rayrobust run --resume $dir" "$WORK/sigint.err" &&
  [ -f "$dir/.checkpoint/campaign.json" ] && [ ! -e "$dir/results.json" ]; then
  pass "SIGINT: exit 130, the checkpoint kept and the resume command printed"
else
  fail "SIGINT keeps the checkpoint" "exit status: $rc" "$(head -c 300 "$WORK/sigint.err")"
fi
"$RR" run --resume "$dir" -q 2>/dev/null
if stripped "$dir/results.json" | cmp -s - "$WORK/whole.txt"; then
  pass "after SIGINT, --resume gives the uninterrupted results"
else fail "after SIGINT, --resume gives the uninterrupted results"; fi

# Resumes that cannot be.
refuse() {
  local name=$1 pattern=$2
  shift 2
  "$RR" "$@" >/dev/null 2>"$WORK/$name.err"
  local rc=$?
  if [ "$rc" -eq 2 ] && grep -Eq -e "$pattern" "$WORK/$name.err"; then pass "$name: refused"; else
    fail "$name: refused with /$pattern/" "exit status: $rc" "$(head -c 300 "$WORK/$name.err")"
  fi
}
refuse resume_finished 'no checkpoint there' run --resume "$WORK/whole"
refuse resume_with_flags '--cases cannot be given with it' run --resume "$WORK/whole" --cases 5
dir="$WORK/other"
"$RR" run "${CAMPAIGN[@]}" --checkpoint-seconds 0 -o "$dir" 2>/dev/null &
pid=$!
await_checkpoint "$pid" "$dir"
sleep 0.2
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
if [ -f "$dir/.checkpoint/campaign.json" ]; then
  sed -i 's/"seed":1/"seed":2/' "$dir/.checkpoint/campaign.json"
  refuse resume_other_campaign 'of another campaign' run --resume "$dir"
else
  fail "a killed run leaves a checkpoint" "$(ls -A "$dir")"
fi

echo "# $checks checks, $failures failed"
[ "$failures" -eq 0 ]
