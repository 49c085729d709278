# Shared by the tests/tools/*.sh and tests/e2e/*.sh that source it (not run): the tool and source
# folders, a work folder, failure counting, and the one strict expectation for a tool run that must
# fail (docs/architecture.md, "Conventions").
#
#   source "$(dirname "$0")/lib.sh"     # in a script run as `bash SCRIPT BIN_DIR SOURCE_DIR`
#
# BIN, SRC: BIN_DIR and SOURCE_DIR as absolute paths (a script may cd); PY: the system python3.
# WORK: a temporary folder, removed on exit. failures: how many checks failed so far.
# fail MESSAGE...
#   Prints "FAIL: MESSAGE" and counts the failure.
# mount_tmpfs DIR OPTIONS
#   Mounts a tmpfs on DIR (`mount -o OPTIONS`), unmounted on exit before WORK is removed; status 1,
#   and nothing mounted, without the permission to mount.
# expect CODE MESSAGE PROGRAM ARGS...
#   Runs PROGRAM ARGS... (prefixed by $RUN_WITH when that is set, e.g. RUN_WITH="env PATH=/x")
#   and checks all of:
#   - the exit status is CODE;
#   - the first line of stderr starts with "<tool>: error: " (<tool> the basename of PROGRAM),
#     and stderr contains MESSAGE (a fixed string);
#   - stdout is empty;
#   - nothing is left behind: each output named by -o/--output FILE or --plot FILE is removed
#     before the run, and its folder holds the same names after the run as before (no output, no
#     temporary <FILE>.tmp.<pid>, no sidecar such as <stem>.vtu).
#   stdout and stderr stay in $EXPECT_STDOUT and $EXPECT_STDERR for further checks.
# finish NAME
#   Prints the result and exits 0 when nothing failed, else 1.

BIN=$(cd "$1" && pwd)
SRC=$(cd "$2" && pwd)
PY=/usr/bin/python3
WORK=$(mktemp -d)
MOUNTED=()
cleanup() {
  local m
  for m in ${MOUNTED[@]+"${MOUNTED[@]}"}; do umount "$m" 2>/dev/null; done
  rm -rf "$WORK"
}
trap cleanup EXIT
mkdir -p "$WORK/.expect"
EXPECT_STDOUT=$WORK/.expect/stdout
EXPECT_STDERR=$WORK/.expect/stderr
failures=0

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

mount_tmpfs() {
  mount -t tmpfs -o "$2" tmpfs "$1" 2>/dev/null || return 1
  MOUNTED+=("$1")
}

expect() {
  local code=$1 message=$2 program=$3
  shift 3
  local tool
  tool=$(basename "$program")
  local outputs=() prev="" arg
  for arg in "$@"; do
    case $prev in -o | --output | --plot) outputs+=("$arg") ;; esac
    prev=$arg
  done
  local out before=()
  for out in "${outputs[@]}"; do
    rm -f "$out"
    before+=("$(LC_ALL=C ls -A "$(dirname "$out")" 2>/dev/null)")
  done
  ${RUN_WITH:-} "$program" "$@" >"$EXPECT_STDOUT" 2>"$EXPECT_STDERR"
  local rc=$?
  local what="$tool $*"
  [ "$rc" = "$code" ] || fail "$what: exit $rc, expected $code ($(head -c 300 "$EXPECT_STDERR"))"
  head -n 1 "$EXPECT_STDERR" | grep -q "^$tool: error: " ||
    fail "$what: stderr does not start with '$tool: error: ': $(head -c 300 "$EXPECT_STDERR")"
  grep -qF -- "$message" "$EXPECT_STDERR" || fail "$what: stderr lacks '$message': $(head -c 300 "$EXPECT_STDERR")"
  [ ! -s "$EXPECT_STDOUT" ] || fail "$what: printed on stdout: $(head -c 200 "$EXPECT_STDOUT")"
  local k
  for k in "${!outputs[@]}"; do
    out=${outputs[$k]}
    [ ! -e "$out" ] || fail "$what: left $out behind"
    local after
    after=$(LC_ALL=C ls -A "$(dirname "$out")" 2>/dev/null)
    [ "$after" = "${before[$k]}" ] ||
      fail "$what: left files behind in $(dirname "$out"): $(comm -13 <(echo "${before[$k]}") <(echo "$after") | tr '\n' ' ')"
  done
  return 0
}

finish() {
  if [ "$failures" -ne 0 ]; then
    echo "$1: $failures failure(s)"
    exit 1
  fi
  echo "$1: all checks passed"
  exit 0
}
