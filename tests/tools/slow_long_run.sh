#!/bin/bash
# A long run: the tiny body (159 spheres, 546 bonds) hits the plate at 5 m/s, 60 deg, and runs on
# for 10^6 steps. Its energy balance holds (max_energy_error <= numerics.energy_tolerance, the
# scene's 0.05, as in every run) and its memory stays flat: the resident set sampled every second
# grows by less than 4 MiB between the first fifth of the run and its end (the energy and history
# series, which grow by design, are ~100 bytes per sample and ~6,000 samples here, < 1 MiB).
# Prints both figures. Label slow (about a minute at 20,000 steps/s).
set -u
source "$(dirname "$0")/lib.sh"
SCENE=$SRC/data/scenes/tiny.json
STEPS=${LONG_RUN_STEPS:-1000000}

"$BIN/pack" "$SCENE" -o "$WORK/packing.h5" >/dev/null 2>&1 || fail "pack"
"$BIN/bond" "$SCENE" "$WORK/packing.h5" -o "$WORK/assembly.h5" >/dev/null || fail "bond"
"$BIN/simulate" "$SCENE" "$WORK/assembly.h5" --velocity 5 --angle 60 --end-time 1e-6 --threads 1 \
  -o "$WORK/short.h5" >/dev/null 2>&1 || fail "short run"
dt=$($PY -c "import h5py, sys; print(h5py.File(sys.argv[1])['/'].attrs['time_step'])" "$WORK/short.h5")
end=$($PY -c "import sys; print(float(sys.argv[1]) * int(sys.argv[2]))" "$dt" "$STEPS")

"$BIN/simulate" "$SCENE" "$WORK/assembly.h5" --velocity 5 --angle 60 --end-time "$end" --threads 1 \
  -o "$WORK/long.h5" >"$WORK/stdout" 2>"$WORK/stderr" &
pid=$!
: >"$WORK/rss"
while kill -0 "$pid" 2>/dev/null; do
  awk '/^VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null >>"$WORK/rss"
  sleep 1
done
wait "$pid" || fail "long run: $(tail -n 3 "$WORK/stderr")"

$PY - "$WORK/long.h5" "$WORK/rss" "$STEPS" <<'PYEOF' || fail "long run checks"
import sys
import h5py
f = h5py.File(sys.argv[1], "r")
steps, err = int(f.attrs["steps"]), float(f.attrs["max_energy_error"])
rss = [int(x) for x in open(sys.argv[2]).read().split() if x.strip()]
ok = True
if steps < int(sys.argv[3]):
    print(f"FAIL: {steps} steps, fewer than {sys.argv[3]}"); ok = False
if not err <= 0.05:
    print(f"FAIL: max energy error {err:.3g} above the tolerance 0.05"); ok = False
if len(rss) < 5:
    print(f"FAIL: only {len(rss)} memory samples"); ok = False
else:
    early = rss[len(rss) // 5]
    growth = max(rss[len(rss) // 5:]) - early
    print(f"long_run: {steps:,} steps, max energy error {err:.3g} (tolerance 0.05), resident set "
          f"{early / 1024:.1f} MiB at 20 % of the run, peak {max(rss) / 1024:.1f} MiB, growth {growth / 1024:.2f} MiB "
          f"over {len(rss)} samples")
    if growth > 4 * 1024:
        print(f"FAIL: resident set grew by {growth / 1024:.1f} MiB"); ok = False
sys.exit(0 if ok else 1)
PYEOF
[ "$failures" = 0 ]
