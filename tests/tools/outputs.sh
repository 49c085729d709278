#!/bin/bash
# Every tool checks that it can write its outputs before it starts the work (docs/testing.md,
# "Atomic outputs and failing early"): a missing output folder, a folder that is a file, an output that is a folder, a
# read-only folder, simulate's snapshot folder and fit-master-curve's --plot files fail at once
# with exit 2 and a message naming the path, and leave nothing behind. simulate is asked for a
# run of 1 s simulated time (hours of work): it must fail within the timeout all the same.
set -u
source "$(dirname "$0")/faults.bash"
cases=0
every_input
RO=$WORK/readonly
mkdir -p "$RO"
touch "$WORK/afile"
mkdir -p "$WORK/adir" "$WORK/ok"
mounted=0
if mount_tmpfs "$RO" ro,size=64k; then mounted=1; fi

# expect_refused PATH MESSAGE TOOL ARGS...: exit 2 within 20 s, MESSAGE and PATH on stderr, no output.
expect_refused() {
  local path=$1 msg=$2 tool=$3
  shift 3
  cases=$((cases + 1))
  timeout 20 "$BIN/$tool" "$@" >"$WORK/stdout" 2>"$WORK/stderr"
  local rc=$?
  [ "$rc" = 2 ] || fail "$tool -> $path: exit $rc, expected 2 (124: it started the work): $(head -c 300 "$WORK/stderr")"
  grep -qF -- "$tool: error: $path" "$WORK/stderr" || fail "$tool -> $path: stderr does not start with the path: $(cat "$WORK/stderr")"
  grep -qF -- "$msg" "$WORK/stderr" || fail "$tool -> $path: stderr lacks '$msg': $(cat "$WORK/stderr")"
  [ ! -s "$WORK/stdout" ] || fail "$tool -> $path: wrote on stdout"
  local left
  left=$(find "$WORK/ok" "$WORK/adir" -mindepth 1 ! -path "$path")
  [ -z "$left" ] || fail "$tool -> $path: left $left"
}

# args_of TOOL OUT: a valid command line of TOOL writing OUT (simulate's asks for 1 s of
# simulated time).
args_of() {
  case $1 in
    fit-master-curve) echo "$(echo "$WORK"/psd/psd_*.json) -o $2" ;;
    simulate) step "$DIR" "$SCENE" 12 45 simulate && echo "${STEP_ARGS[*]} --end-time 1 -o $2" ;;
    *) step "$DIR" "$SCENE" 12 45 "$1" && echo "${STEP_ARGS[*]} -o $2" ;;
  esac
}

for tool in pack bond simulate label-fragments fit-ellipsoid size-distribution fit-master-curve; do
  # shellcheck disable=SC2046  # word splitting of args_of is intended (no spaces in the paths)
  {
    expect_refused "$WORK/missing/out.h5" "output folder $WORK/missing does not exist" $tool $(args_of $tool "$WORK/missing/out.h5")
    expect_refused "$WORK/afile/out.h5" "$WORK/afile is not a folder" $tool $(args_of $tool "$WORK/afile/out.h5")
    expect_refused "$WORK/adir" "is a folder, not a file" $tool $(args_of $tool "$WORK/adir")
    if [ "$mounted" = 1 ]; then
      expect_refused "$RO/out.h5" "cannot write in the output folder $RO: Read-only file system" $tool $(args_of $tool "$RO/out.h5")
    fi
  }
done
# simulate's snapshot folder, and fit-master-curve's figures.
touch "$WORK/ok/impact_snapshots"
# shellcheck disable=SC2046
expect_refused "$WORK/ok/impact_snapshots" "exists and is not a folder" simulate $(args_of simulate "$WORK/ok/impact.h5") --snapshots 4
rm -f "$WORK/ok/impact_snapshots"
# shellcheck disable=SC2046
expect_refused "$WORK/missing/fig.png" "output folder $WORK/missing does not exist" fit-master-curve \
  $(args_of fit-master-curve "$WORK/ok/mc.json") --plot "$WORK/missing/fig.png"
echo "outputs: $cases cases (read-only mount: $([ "$mounted" = 1 ] && echo yes || echo no)), $failures failures"
[ "$failures" = 0 ]
