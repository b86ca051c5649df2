# The environment OSS-Fuzz's base-builder gives build.sh, for a local build with Debian's
# clang-14 (libFuzzer, ASan + UBSan in one build, as OSS-Fuzz's address and undefined
# builds set them): sourced by tests/fuzz/oss_fuzz_build_test.sh and fuzz/fuzz-all.sh,
# which set OUT and WORK themselves.
export CC=clang-14 CXX=clang++-14
export LIB_FUZZING_ENGINE=-fsanitize=fuzzer
CFLAGS="-O1 -fno-omit-frame-pointer -gline-tables-only -DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION"
CFLAGS+=" -fsanitize=address,undefined -fsanitize-address-use-after-scope"
CFLAGS+=" -fno-sanitize-recover=undefined -fsanitize=fuzzer-no-link"
export CFLAGS CXXFLAGS="$CFLAGS"
