# What the command-line tests share, sourced after tests/support/checks.sh with the
# script's own arguments (RAYROBUST WORKDIR): the rayrobust under test as $RR, a fresh
# empty $WORK for everything the checks write, and the Python they run their JSON checks
# with, $PY (the system's, whose packages .ci/install-deps installs).
need_args 2 "RAYROBUST WORKDIR" "$@"
RR=$1
WORK=$2
PY=/usr/bin/python3

rm -rf "$WORK"
mkdir -p "$WORK" || exit 2
