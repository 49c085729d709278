#!/usr/bin/env bash
# Seconds to pack the paper-size scenes on one core (aim: `paper` ≤ 60 s). Not a test.
# Usage: bench/pack/run.sh [BIN_DIR] [SEEDS...]   (default: build/bin, seed 1)
# Prints one line per scene and seed: wall and CPU seconds, and pack's own summary.
set -eu
SRC=$(cd "$(dirname "$0")/../.." && pwd)
BIN=${1:-$SRC/build/bin}
shift || true
SEEDS=${*:-1}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
pin=""
command -v taskset >/dev/null && pin="taskset -c 0"  # one core: pack is single-threaded anyway
for scene in paper-80mm paper; do
  for seed in $SEEDS; do
    /usr/bin/time -f "%e %U" -o "$OUT/time" $pin "$BIN/pack" "$SRC/data/scenes/$scene.json" --seed "$seed" \
      -o "$OUT/$scene.h5" >"$OUT/summary" 2>/dev/null
    read -r wall cpu <"$OUT/time"
    printf '%-11s seed %-3s wall %6.1f s  cpu %6.1f s  | %s\n' "$scene" "$seed" "$wall" "$cpu" "$(cat "$OUT/summary")"
  done
done
