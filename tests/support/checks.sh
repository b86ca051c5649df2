# What the shell tests under tests/ share, sourced by each:
#   . "$(dirname "$0")/../support/checks.sh"
# the check of the script's arguments, one "ok - ..." or "not ok - ..." line per
# check (details as "#   ..." lines), counted in $checks and $failures so that the
# script can end with [ "$failures" -eq 0 ] as its exit status; and `refused`, the check
# that a command is refused with one line and exit status 2 (it reads $RR and $WORK).

# need_args COUNT USAGE ARGS...: exits 2 with "usage: SCRIPT USAGE" on stderr unless
# ARGS are COUNT words (a mistake in the test's registration, not a failed check).
need_args() {
  local count=$1 usage=$2
  shift 2
  if [ $# -ne "$count" ]; then
    echo "usage: $0 $usage" >&2
    exit 2
  fi
}

failures=0
checks=0

# pass DESCRIPTION; fail DESCRIPTION [DETAIL...]: the line of one check.
pass() { checks=$((checks + 1)); echo "ok - $1"; }
fail() {
  checks=$((checks + 1)); failures=$((failures + 1)); echo "not ok - $1"
  shift
  for line in "$@"; do echo "#   $line"; done
}

# refused NAME PATTERN ARGS...: "$RR" ARGS exits 2 with one line on stderr matching PATTERN
# (grep -E), writes nothing on stdout, and does not abort; its output goes to $WORK/NAME.*.
refused() {
  local name=$1 pattern=$2
  shift 2
  "$RR" "$@" >"$WORK/$name.out" 2>"$WORK/$name.err"
  local rc=$?
  if [ "$rc" -eq 2 ] && [ "$(wc -l <"$WORK/$name.err")" -eq 1 ] &&
    grep -Eq -e "$pattern" "$WORK/$name.err" && [ ! -s "$WORK/$name.out" ]; then
    pass "$name: refused ($(head -c 160 "$WORK/$name.err"))"
  else
    fail "$name: refused with /$pattern/" "exit status: $rc" "stderr: $(head -c 400 "$WORK/$name.err")" \
      "stdout: $(head -c 200 "$WORK/$name.out")"
  fi
}
