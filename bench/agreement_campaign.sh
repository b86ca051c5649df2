#!/bin/bash
# The long agreement campaign (issue 13), never part of the test suite: every family's
# primary and independent oracles judged side by side on at least CASES cases (default
# 10^6) per family, across the family's agreement properties (tests/oracle/*: every
# generated class, exact boundaries, extreme magnitudes, raw bit patterns), each property
# with ceil(CASES / properties) RapidCheck cases. Prints per family the cases RapidCheck
# reports as passed, their sum, and the time; exits 1 if a property fails or a family
# falls short of CASES. A family whose tests print what their cases came to (bezier: cases
# judged, patches both oracles decided) has those lines shown too. With JOBS=N in the
# environment, each family's tests run as separate processes, N at a time.
#   [JOBS=N] bench/agreement_campaign.sh [BUILD_DIR [CASES [FAMILY...]]]
set -uo pipefail
build=${1:-build/default}
cases=${2:-1000000}
shift $(($# > 2 ? 2 : $#))
families=("$@")
[ ${#families[@]} -eq 0 ] && families=(triangle sphere plane quadric convex cylinder aabb bezier)
jobs=${JOBS:-1}
if ! [[ $cases =~ ^[1-9][0-9]*$ ]]; then
  echo "agreement_campaign: CASES must be a positive whole number, not '$cases'" >&2
  exit 2
fi
if ! [[ $jobs =~ ^[1-9][0-9]*$ ]]; then
  echo "agreement_campaign: JOBS must be a positive whole number, not '$jobs'" >&2
  exit 2
fi
# Runs the tests of $bin that $filter selects with RC_PARAMS max_success=$1, all their
# output into the file $2: in one process, or with JOBS > 1 one process a test, JOBS at a
# time (each test's output kept whole). Returns non-zero if any process failed.
run_tests() {
  if [ "$jobs" -eq 1 ]; then
    RC_PARAMS="max_success=$1" "$bin" --gtest_filter="$filter" >"$2" 2>&1
    return
  fi
  local dir
  dir=$(mktemp -d)
  # --gtest_list_tests: "Suite." lines, then "  Test  # GetParam() = ..." lines.
  "$bin" --gtest_filter="$filter" --gtest_list_tests |
    awk '/^[^ ]/ {suite = $1} /^  / {print suite $1}' |
    RC_PARAMS="max_success=$1" xargs -P "$jobs" -I{} sh -c \
      '"$0" --gtest_filter="$1" >"$2/$(echo "$1" | tr "/" "_").log" 2>&1' "$bin" {} "$dir"
  local rc=$?
  cat "$dir"/*.log >"$2"
  rm -rf "$dir"
  return $rc
}
status=0
for f in "${families[@]}"; do
  bin=$build/tests/oracle/${f}_oracle_agreement_test
  filter='*'
  if [ "$f" = aabb ]; then  # the box's agreement properties live in its oracle test
    bin=$build/tests/oracle/aabb_oracle_test
    filter='*Agreement*'
  fi
  if [ ! -x "$bin" ]; then
    echo "agreement_campaign: $bin is missing (build the tests first)" >&2
    exit 2
  fi
  # The RapidCheck properties among the tests (a plain test prints no "OK, passed").
  properties=$(RC_PARAMS="max_success=1" "$bin" --gtest_filter="$filter" 2>&1 |
    grep -c 'OK, passed')
  [ "$properties" -gt 0 ] || { echo "agreement_campaign: $bin has no properties" >&2; exit 2; }
  each=$(((cases + properties - 1) / properties))
  log=$(mktemp)
  start=$(date +%s)
  run_tests "$each" "$log"
  rc=$?
  seconds=$(($(date +%s) - start))
  passed=$(grep -oE 'OK, passed [0-9]+ tests' "$log" | awk '{s += $3} END {print s + 0}')
  printf '%-9s %2d properties x %7d: %9d cases passed, %5d s\n' "$f" "$properties" "$each" \
    "$passed" "$seconds"
  grep -E '^[a-z_]+ agreement on .*: [0-9]+ cases judged' "$log" | sed 's/^/  /'
  if [ $rc -ne 0 ] || [ "$passed" -lt "$cases" ]; then
    status=1
    grep -E 'Falsifiable|FAILED|Failure' "$log" | head -20
    echo "  log kept: $log"
  else
    rm -f "$log"
  fi
done
exit $status
