# ClusterFuzzLite's project file (untested here: no GitHub, no Docker daemon).
language: c++
base_os_version: ubuntu-24-04
sanitizers:
  - address
  - undefined
