# ClusterFuzzLite / OSS-Fuzz build image (untested here: this machine has no Docker daemon
# and no GitHub; tests/fuzz/oss_fuzz_build_test.sh runs build.sh in the same environment
# with Debian 12's clang-14 instead).
# Ubuntu 24.04's base-builder (project.yaml: base_os_version), because rayrobust needs
# CMake >= 3.25, Boost >= 1.74, CGAL 5 and a C++20 standard library, which 20.04's lacks.
# The packages are Ubuntu's names for those of .ci/debian-packages.txt that the fuzz
# targets link (RAYROBUST_FUZZ_ONLY needs no more), and zip for the seed corpora.
FROM gcr.io/oss-fuzz-base/base-builder:ubuntu-24-04
RUN apt-get update && apt-get install -y --no-install-recommends \
      cmake ninja-build zip libcgal-dev libgmp-dev libmpfr-dev libboost-dev nlohmann-json3-dev
COPY . $SRC/rayrobust
WORKDIR $SRC/rayrobust
COPY .clusterfuzzlite/build.sh $SRC/
