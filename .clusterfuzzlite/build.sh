#!/bin/bash -eu
# OSS-Fuzz / ClusterFuzzLite build script: every fuzz target of rayrobust into $OUT, each
# with its <target>_seed_corpus.zip (fuzz/corpus/<family>/), <target>.dict and
# <target>.options. Run from the source tree (OSS-Fuzz's WORKDIR, $SRC/rayrobust), with the
# environment OSS-Fuzz gives: $CC, $CXX, $CFLAGS, $CXXFLAGS (sanitizers and
# -fsanitize=fuzzer-no-link), $LIB_FUZZING_ENGINE, $OUT, $WORK ($SRC is where the sources
# were checked out). Outside OSS-Fuzz, tests/fuzz/oss_fuzz_build_test.sh and fuzz/fuzz-all.sh
# set that environment themselves.
#
# The targets are those the build defines (fuzz/CMakeLists.txt: one per family of
# cmake/Families.cmake, and the readers'), listed by it in fuzz/fuzz_targets.tsv: nothing
# here names a target. RAYROBUST_FUZZ_ONLY builds them and only the libraries they link.
# Needs cmake, ninja and zip; BUILD_JOBS (default: all cores) bounds the build's jobs.
: "${CC:?}" "${CXX:?}" "${CFLAGS?}" "${CXXFLAGS?}" "${LIB_FUZZING_ENGINE:?}" "${OUT:?}" "${WORK:?}"
src=$PWD
if [ ! -f "$src/fuzz/CMakeLists.txt" ] || [ ! -f "$src/cmake/Families.cmake" ]; then
  echo "build.sh: run it from the rayrobust source tree (not $src)" >&2
  exit 2
fi
# The kernels divide by zero on purpose (a slab test's 1 / 0 = inf), as IEEE 754 defines;
# OSS-Fuzz's undefined build adds float-divide-by-zero, which -fsanitize=undefined leaves
# out for that reason, and which would report every such division as a crash.
no_fp_trap=-fno-sanitize=float-divide-by-zero
# The flags are OSS-Fuzz's alone (no build type adds its own; CGAL would warn about that).
build=$WORK/rayrobust-build
cmake -S "$src" -B "$build" -G Ninja \
  -DCMAKE_C_COMPILER="$CC" -DCMAKE_CXX_COMPILER="$CXX" \
  -DCMAKE_C_FLAGS="$CFLAGS $no_fp_trap" -DCMAKE_CXX_FLAGS="$CXXFLAGS $no_fp_trap" \
  -DCMAKE_BUILD_TYPE= -DCGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE=TRUE \
  -DRAYROBUST_FUZZ_ONLY=ON -DRAYROBUST_LIBFUZZER=ON \
  -DRAYROBUST_FUZZING_ENGINE="$LIB_FUZZING_ENGINE"
cmake --build "$build" ${BUILD_JOBS:+-j "$BUILD_JOBS"}

manifest=$build/fuzz/fuzz_targets.tsv
[ -s "$manifest" ] || { echo "build.sh: the build listed no fuzz target ($manifest)" >&2; exit 1; }
mkdir -p "$OUT"
while IFS=$'\t' read -r name binary corpus dict options; do
  cp "$binary" "$OUT/$name"
  cp "$dict" "$OUT/$name.dict"
  cp "$options" "$OUT/$name.options"
  rm -f "$OUT/${name}_seed_corpus.zip"
  (cd "$corpus" && zip -q -r -X "$OUT/${name}_seed_corpus.zip" .)
  echo "build.sh: $OUT/$name ($(find "$corpus" -type f | wc -l) seeds)"
done <"$manifest"
