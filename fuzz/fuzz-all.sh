#!/usr/bin/env bash
# Fuzzes every fuzz target for SECONDS each, with JOBS parallel libFuzzer workers
# (-fork=JOBS), built by .clusterfuzzlite/build.sh with clang-14, ASan + UBSan
# (.clusterfuzzlite/local-env.sh), from a working corpus kept between runs and seeded with
# the target's committed corpus, its dictionary and its options. Crash inputs go to
# FINDINGS/<target>/ (the run goes on after one: -ignore_crashes=1), each target's log to
# FINDINGS/<target>.log; the end is one line per target: seconds, executions, exec/s, the
# coverage (cov, ft) and the crashes. Exits 1 if any target crashed.
# Usage: fuzz/fuzz-all.sh SECONDS JOBS [FINDINGS]   (e.g. fuzz/fuzz-all.sh 3600 2)
# Environment: FUZZ_DIR (default build/oss-fuzz: out/, work/, corpus/ and findings/),
#   TARGETS (a space-separated subset), NO_BUILD=1 (use FUZZ_DIR/out as it is).
set -euo pipefail
if [ $# -lt 2 ] || ! [[ $1 =~ ^[0-9]+$ && $2 =~ ^[0-9]+$ ]] || [ "$2" -lt 1 ]; then
  echo "usage: $0 SECONDS JOBS [FINDINGS]" >&2
  exit 2
fi
seconds=$1 jobs=$2
cd "$(dirname "${BASH_SOURCE[0]}")/.."
dir=$(realpath -m "${FUZZ_DIR:-build/oss-fuzz}")
findings=$(realpath -m "${3:-$dir/findings}")
if [ "${NO_BUILD:-0}" != 1 ]; then
  mkdir -p "$dir/out" "$dir/work"
  (. .clusterfuzzlite/local-env.sh && OUT="$dir/out" WORK="$dir/work" SRC="$(dirname "$PWD")" \
    BUILD_JOBS="$jobs" bash .clusterfuzzlite/build.sh) >"$dir/build.log" 2>&1 ||
    { tail -c 3000 "$dir/build.log" >&2; echo "fuzz-all: build.sh failed ($dir/build.log)" >&2; exit 1; }
fi
targets=${TARGETS:-$(cd "$dir/out" && ls -- *.options | sed 's/\.options$//')}
crashed=0
summary=()
for t in $targets; do
  out=$dir/out
  [ -x "$out/$t" ] || { echo "fuzz-all: no target $out/$t" >&2; exit 2; }
  corpus=$dir/corpus/$t
  mkdir -p "$corpus" "$findings/$t"
  seeds=$(mktemp -d)
  unzip -q "$out/${t}_seed_corpus.zip" -d "$seeds"
  max_len=$(sed -n 's/^max_len = //p' "$out/$t.options")
  echo "fuzz-all: $t for $seconds s, $jobs jobs" >&2
  "$out/$t" -fork="$jobs" -ignore_crashes=1 -max_total_time="$seconds" -dict="$out/$t.dict" \
    -max_len="$max_len" -rss_limit_mb=4096 -print_final_stats=1 -artifact_prefix="$findings/$t/" \
    "$corpus" "$seeds" >"$findings/$t.log" 2>&1 || true
  rm -rf "$seeds"
  # Fork mode's last status line: #EXECS: cov: C ft: F corp: N exec/s E ... time: Ts ...
  # (E is the last job's rate; the run's is EXECS / T).
  status=$(grep -E '^#[0-9]+: cov: ' "$findings/$t.log" | tail -1)
  crashes=$(find "$findings/$t" -type f | wc -l)
  [ "$crashes" -eq 0 ] || crashed=1
  summary+=("$(awk -v t="$t" -v c="$crashes" '{
      execs = substr($1, 2, length($1) - 2)
      for (i = 2; i < NF; ++i) {
        if ($i == "cov:") cov = $(i + 1)
        if ($i == "ft:") ft = $(i + 1)
        if ($i == "time:") time = $(i + 1) + 0
      }
      printf "%s\t%d s\t%d executions\t%.0f exec/s\tcov %s\tft %s\t%d crash inputs\n",
        t, time, execs, time ? execs / time : 0, cov, ft, c }' <<<"${status:-#0: cov: - ft: - time: 0s}")")
done
printf '%s\n' "${summary[@]}"
exit "$crashed"
