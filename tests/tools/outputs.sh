#!/bin/bash
# Every tool checks that it can write its outputs before it starts the work (docs/testing.md,
# "Atomic outputs and failing early"): a missing output folder, a folder that is a file, an output that is a folder, a
# read-only folder, simulate's snapshot folder and fit-master-curve's --plot files fail at once
# with exit 2 and a message naming the path, and leave nothing behind. simulate is asked for a
# run of 1 s simulated time (hours of work): it must fail within the timeout all the same.
set -u
BIN=$(cd "$1" && pwd)
SRC=$(cd "$2" && pwd)
WORK=$(mktemp -d)
RO=$WORK/readonly
mkdir -p "$RO"
mounted=0
cleanup() {
  [ "$mounted" = 1 ] && umount "$RO" 2>/dev/null
  rm -rf "$WORK"
}
trap cleanup EXIT
fails=0 cases=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
. "$SRC/tests/tools/faults.bash"

DIR=$WORK/in
make_chain "$DIR" "$SRC/data/scenes/e2e.json" 12 45 || fail "making the e2e chain"
C=$DIR/v12_a45
$PY "$SRC/tests/data/fit/make_psd.py" "$WORK/psd" >/dev/null || fail "making psd files"
SCENE=$SRC/data/scenes/e2e.json
touch "$WORK/afile"
mkdir -p "$WORK/adir" "$WORK/ok"
if mount -t tmpfs -o ro,size=64k tmpfs "$RO" 2>/dev/null; then mounted=1; fi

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

# args_of TOOL OUT: a valid command line of TOOL writing OUT.
args_of() {
  case $1 in
    pack) echo "$SCENE -o $2" ;;
    bond) echo "$SCENE $DIR/packing.h5 -o $2" ;;
    simulate) echo "$SCENE $DIR/assembly.h5 --velocity 12 --angle 45 --end-time 1 --threads 1 -o $2" ;;
    label-fragments) echo "$C/impact.h5 -o $2" ;;
    fit-ellipsoid) echo "$C/impact.h5 $C/fragments.h5 -o $2" ;;
    size-distribution) echo "$C/impact.h5 $C/fragments.h5 $C/sizes.h5 -o $2" ;;
    fit-master-curve) echo "$(echo "$WORK"/psd/psd_*.json) -o $2" ;;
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
echo "outputs: $cases cases (read-only mount: $([ "$mounted" = 1 ] && echo yes || echo no)), $fails failures"
[ "$fails" = 0 ]
