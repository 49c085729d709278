#!/bin/bash
# Every writer on a full file system (a 512 KiB tmpfs mounted here, filled to leave a few sizes
# of free space; without mount permission, `ulimit -f` instead): each run either succeeds with
# every output complete and valid, or exits 1 with "No space left on device" (or "File too
# large") naming the file, leaving no output under its final name and no temporary file.
set -u
source "$(dirname "$0")/faults.bash"
runs=0 refused=0
every_input
FULL=$WORK/full
mkdir -p "$FULL"

if mount_tmpfs "$FULL" size=512k; then
  mode=tmpfs
else
  mode=ulimit
fi

# fill FREE: leave FREE bytes free on the tmpfs (ulimit mode: allow files of FREE bytes).
fill() {
  rm -rf "${FULL:?}"/*
  if [ "$mode" = tmpfs ]; then
    dd if=/dev/zero of="$FULL/.fill" bs=4096 2>/dev/null
    [ "$1" -gt 0 ] && truncate -s "-$1" "$FULL/.fill"
  fi
}

# writer NAME OUTPUTS -- COMMAND...: runs COMMAND at each level of free space; OUTPUTS (space-
# separated, under $FULL) are the files it writes, the first the one make keys on.
writer() {
  local name=$1 outputs=$2
  shift 3
  local free failed=0
  for free in 0 4096 16384 65536 262144; do
    fill "$free"
    runs=$((runs + 1))
    if [ "$mode" = tmpfs ]; then
      "$@" >"$WORK/stdout" 2>"$WORK/stderr"
    else
      (trap '' XFSZ; ulimit -f $(((free + 1023) / 1024)); exec "$@") >"$WORK/stdout" 2>"$WORK/stderr"
    fi
    local rc=$?
    local leftovers
    leftovers=$(find "$FULL" -name '*.tmp.*' -o -name '.dembreak-probe*')
    [ -z "$leftovers" ] || fail "$name, $free B free: temporary files left: $leftovers"
    if [ "$rc" = 0 ]; then
      local o
      for o in $outputs; do
        [ -e "$FULL/$o" ] || fail "$name, $free B free: exit 0 without $o"
      done
      # shellcheck disable=SC2046
      $PY "$SRC/tests/tools/check_output.py" $(find "$FULL" -type f ! -name .fill) ||
        fail "$name, $free B free: exit 0 with an incomplete output"
      continue
    fi
    failed=$((failed + 1))
    refused=$((refused + 1))
    [ "$rc" = 1 ] || fail "$name, $free B free: exit $rc, expected 1: $(head -c 300 "$WORK/stderr")"
    grep -qE "No space left on device|File too large" "$WORK/stderr" ||
      fail "$name, $free B free: no 'No space left on device': $(head -c 300 "$WORK/stderr")"
    grep -qF "$FULL/" "$WORK/stderr" || fail "$name, $free B free: the message names no file: $(head -c 300 "$WORK/stderr")"
    grep -q "^$name: error: " "$WORK/stderr" || fail "$name, $free B free: no '$name: error:' prefix"
    [ ! -e "$FULL/${outputs%% *}" ] || fail "$name, $free B free: ${outputs%% *} left behind after a failure"
    # What a failed run leaves (earlier snapshots, ParaView files of an analysis) is complete.
    local rest
    rest=$(find "$FULL" -type f ! -name .fill)
    # shellcheck disable=SC2086
    [ -z "$rest" ] || $PY "$SRC/tests/tools/check_output.py" $rest || fail "$name, $free B free: a partial file is left"
  done
  [ "$failed" -gt 0 ] || fail "$name: never ran out of space (the test cannot fail)"
}

writer pack "packing.h5" -- "$BIN/pack" "$SCENE" -o "$FULL/packing.h5"
writer bond "assembly.h5" -- "$BIN/bond" "$SCENE" "$DIR/packing.h5" -o "$FULL/assembly.h5"
writer simulate "impact.h5 impact.pvd" -- "$BIN/simulate" "$SCENE" "$DIR/assembly.h5" --velocity 12 --angle 45 \
  --threads 1 --snapshots 3 -o "$FULL/impact.h5"
writer label-fragments "fragments.h5 fragments.vtu fragments.pvd" -- "$BIN/label-fragments" "$C/impact.h5" -o "$FULL/fragments.h5"
writer fit-ellipsoid "sizes.h5" -- "$BIN/fit-ellipsoid" "$C/impact.h5" "$C/fragments.h5" -o "$FULL/sizes.h5"
writer size-distribution "psd.json" -- "$BIN/size-distribution" "$C/impact.h5" "$C/fragments.h5" "$C/sizes.h5" -o "$FULL/psd.json"
writer fit-master-curve "master-curve.json mc.png mc.svg" -- "$BIN/fit-master-curve" "$WORK"/psd/psd_*.json \
  -o "$FULL/master-curve.json" --plot "$FULL/mc.png" --plot "$FULL/mc.svg"

echo "full_disk ($mode): $runs runs, $refused refused for want of space, $failures failures"
[ "$failures" = 0 ]
