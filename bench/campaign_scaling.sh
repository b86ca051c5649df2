#!/bin/bash
# Campaign throughput (issue 13), never part of the test suite: the default campaign run
# with 1, 2, ... threads (wall time, user + system CPU time, peak resident memory), the
# speed-up over one thread, and the peak memory of a 1-thread run of CASES and of 4 CASES
# cases per class (flat memory: the two peaks should be close). Run it on an idle machine.
#   bench/campaign_scaling.sh [RAYROBUST [THREADS... ]]   (default: build/default's, 1 2)
# Environment: CASES (default: the default campaign's), OUT (scratch dir, default a mktemp).
set -uo pipefail
bin=${1:-build/default/src/cli/rayrobust}
shift $(($# > 0 ? 1 : 0))
threads=("$@")
[ ${#threads[@]} -eq 0 ] && threads=(1 2)
[ -x "$bin" ] || { echo "campaign_scaling: $bin is not an executable" >&2; exit 2; }
out=${OUT:-$(mktemp -d)}
cases_flag=()
[ -n "${CASES:-}" ] && cases_flag=(--cases "$CASES")

# One run: prints "wall user+sys peak_kib".
run() {
  local dir=$1
  shift
  rm -rf "$dir"
  /usr/bin/time -f '%e %U %S %M' -o "$dir.time" "$bin" run "$@" -o "$dir" >/dev/null 2>"$dir.err" ||
    { echo "campaign_scaling: run $* failed:" >&2; tail -5 "$dir.err" >&2; exit 1; }
  awk '{printf "%s %.2f %s\n", $1, $2 + $3, $4}' "$dir.time"
}

echo "rayrobust run ${cases_flag[*]} (the default campaign) on $(nproc) cores: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
printf '%8s %10s %10s %10s %9s\n' threads wall_s cpu_s peak_MiB speed-up
base=""
for t in "${threads[@]}"; do
  read -r wall cpu kib < <(run "$out/t$t" "${cases_flag[@]}" --threads "$t")
  [ -z "$base" ] && base=$wall
  printf '%8s %10s %10s %10d %9.2f\n' "$t" "$wall" "$cpu" $((kib / 1024)) \
    "$(echo "$base / $wall" | bc -l)"
done
# Memory against the number of cases, one thread.
n=${CASES:-$(grep -oE '"cases_per_class": *[0-9]+' "$out/t${threads[0]}/results.json" | grep -oE '[0-9]+$')}
if [ -n "$n" ]; then
  read -r _ _ kib1 < <(run "$out/m1" --cases "$n" --threads 1)
  read -r _ _ kib4 < <(run "$out/m4" --cases $((4 * n)) --threads 1)
  printf 'peak memory, 1 thread: %d MiB at %d cases per class, %d MiB at %d\n' \
    $((kib1 / 1024)) "$n" $((kib4 / 1024)) $((4 * n))
fi
[ -z "${OUT:-}" ] && rm -rf "$out"
exit 0
