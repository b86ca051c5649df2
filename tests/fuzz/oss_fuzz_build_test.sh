#!/usr/bin/env bash
# .clusterfuzzlite/build.sh as OSS-Fuzz runs it (clang-14, libFuzzer, ASan + UBSan, the
# environment of its base-builder image), then every target it produced, for a few
# seconds each from its zipped seed corpus with its dictionary and options. The targets
# expected are the sources that define one (fuzz/*_fuzz.cpp), not the build's own list, so
# a target the build forgets fails here. Skipped (exit 77) only when clang-14 is absent.
# Usage: oss_fuzz_build_test.sh SOURCE_DIR WORKDIR SECONDS_PER_TARGET (BUILD_JOBS: default 2)
set -u
. "$(dirname "$0")/../support/checks.sh"  # need_args, pass, fail, $failures, $checks
need_args 3 "SOURCE_DIR WORKDIR SECONDS_PER_TARGET" "$@"
SRC_DIR=$1
TMP=$2
SECONDS_PER_TARGET=$3
for tool in clang-14 clang++-14; do
  if ! command -v "$tool" >/dev/null; then
    echo "SKIP: $tool not found (Debian package clang-14, .ci/debian-packages.txt): no libFuzzer build"
    exit 77
  fi
done
rm -rf "$TMP" && mkdir -p "$TMP/out" "$TMP/work" "$TMP/run"

start=$(date +%s)
if (cd "$SRC_DIR" && . .clusterfuzzlite/local-env.sh && SRC="$(dirname "$SRC_DIR")" OUT="$TMP/out" \
  WORK="$TMP/work" BUILD_JOBS="${BUILD_JOBS:-2}" bash .clusterfuzzlite/build.sh) >"$TMP/build.log" 2>&1; then
  times >"$TMP/times"  # in this shell: its children's user and system time, the build's CPU
  pass "build.sh builds (in $(($(date +%s) - start)) s; CPU user, system: $(tail -1 "$TMP/times"))"
else
  fail "build.sh" "$(tail -c 2000 "$TMP/build.log")"
fi

mapfile -t targets < <(grep -l 'LLVMFuzzerTestOneInput\|RAYROBUST_FUZZ_TARGET(' "$SRC_DIR"/fuzz/*_fuzz.cpp |
  xargs -n1 basename | sed 's/\.cpp$//')
[ "${#targets[@]}" -gt 0 ] || fail "no fuzz/*_fuzz.cpp defines a target"
for t in "${targets[@]}"; do
  family=${t%_fuzz}
  exe="$TMP/out/$t" zip="$TMP/out/${t}_seed_corpus.zip" dict="$TMP/out/$t.dict" options="$TMP/out/$t.options"
  missing=()
  for f in "$zip" "$dict" "$options"; do [ -s "$f" ] || missing+=("$(basename "$f")"); done
  [ -x "$exe" ] || missing+=("$t")
  if ((${#missing[@]})); then
    fail "$t: build.sh left out ${missing[*]}"
    continue
  fi
  # The zip holds exactly the committed corpus, byte for byte.
  seeds="$TMP/run/$t.seeds"
  mkdir -p "$seeds" "$TMP/run/$t.corpus" "$TMP/run/$t.artifacts"
  if unzip -q "$zip" -d "$seeds" && diff -r "$seeds" "$SRC_DIR/fuzz/corpus/$family" >/dev/null; then
    pass "$t: ${t}_seed_corpus.zip is fuzz/corpus/$family ($(find "$seeds" -type f | wc -l) seeds)"
  else
    fail "$t: ${t}_seed_corpus.zip differs from fuzz/corpus/$family"
  fi
  # Options: the dictionary beside the target and a max_len that no seed exceeds (a longer
  # seed would be cut, and a pinned crash input would no longer reproduce).
  max_len=$(sed -n 's/^max_len = \([0-9][0-9]*\)$/\1/p' "$options")
  longest=$(find "$seeds" -type f -printf '%s\n' | sort -n | tail -1)
  if [ "$(head -1 "$options")" = "[libfuzzer]" ] && grep -qx "dict = $t.dict" "$options" &&
    [ -n "$max_len" ] && [ "$max_len" -ge "${longest:-0}" ]; then
    pass "$t: $t.options (max_len $max_len, longest seed $longest bytes)"
  else
    fail "$t: $t.options" "$(cat "$options")" "longest seed: $longest bytes"
  fi
  # Dictionary: libFuzzer's syntax on every line that is not a comment.
  entries=$(grep -c '^[A-Za-z0-9_]*="\([^"\\]\|\\x[0-9A-F][0-9A-F]\|\\\\\|\\"\)*"$' "$dict")
  others=$(grep -v '^#' "$dict" | grep -vc '^[A-Za-z0-9_]*="\([^"\\]\|\\x[0-9A-F][0-9A-F]\|\\\\\|\\"\)*"$')
  if [ "$entries" -gt 0 ] && [ "$others" -eq 0 ]; then
    pass "$t: $t.dict ($entries entries)"
  else
    fail "$t: $t.dict: $entries entries, $others lines that are not entries"
  fi
  # A short run from the unzipped seeds, as ClusterFuzzLite starts one.
  log="$TMP/run/$t.log"
  "$exe" -max_total_time="$SECONDS_PER_TARGET" -dict="$dict" -max_len="$max_len" -print_final_stats=1 \
    -artifact_prefix="$TMP/run/$t.artifacts/" "$TMP/run/$t.corpus" "$seeds" >"$log" 2>&1
  rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  dict_used=$(sed -n 's/^Dictionary: \([0-9]*\) entries$/\1/p' "$log")
  if [ "$rc" -eq 0 ] && [ -n "$runs" ] && [ "$dict_used" = "$entries" ] &&
    [ -z "$(ls -A "$TMP/run/$t.artifacts")" ]; then
    pass "$t: ran ${SECONDS_PER_TARGET} s from its seeds: $runs executions, $(grep -o 'cov: [0-9]*' "$log" | tail -1), exit 0"
  else
    fail "$t: run from its seeds" "exit $rc, dictionary entries read: ${dict_used:-none}" \
      "artifacts: $(ls "$TMP/run/$t.artifacts")" "$(tail -c 1500 "$log")"
  fi
done
# Nothing in $OUT that the sources do not define.
for f in "$TMP/out"/*; do
  name=$(basename "$f")
  base=${name%_seed_corpus.zip}
  base=${base%.dict}
  base=${base%.options}
  printf '%s\n' "${targets[@]}" | grep -qx "$base" || fail "build.sh wrote $name, which no fuzz/*_fuzz.cpp defines"
done

echo "# $checks checks, $failures failed"
[ "$failures" -eq 0 ]
