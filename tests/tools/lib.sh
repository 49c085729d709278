# Shared by every tests/tools/*.sh (sourced, not run): a work folder, failure counting, and the one
# strict expectation for a tool run that must fail (docs/architecture.md, "Conventions").
#
#   source "$(dirname "$0")/lib.sh"     # sets WORK (removed on exit), fail, expect, finish
#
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

WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
mkdir -p "$WORK/.expect"
EXPECT_STDOUT=$WORK/.expect/stdout
EXPECT_STDERR=$WORK/.expect/stderr
failures=0

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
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
