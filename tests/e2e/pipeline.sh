#!/bin/bash
# The whole DAG (Makefile.workflow) on data/scenes/e2e.json with the tools of BIN_DIR, into a
# temporary results folder: every artefact exists and agrees with its inputs
# (check_artefacts.py); a second make does nothing; touching the scene reruns everything (and
# reproduces every number); deleting one case's impact.h5 reruns only that case and what depends
# on it; a killed simulate and a failing fit-ellipsoid leave no target behind and the next make
# resumes. Usage: bash tests/e2e/pipeline.sh BIN_DIR SOURCE_DIR
set -u
export LC_ALL=C
source "$(dirname "$0")/../tools/lib.sh"
R=$WORK/results
cp "$SRC/data/scenes/e2e.json" "$WORK/e2e.json"

dag() {
  make --no-print-directory -C "$SRC" -f Makefile.workflow SCENE=e2e SCENE_FILE="$WORK/e2e.json" BIN="$BIN" \
    RESULTS="$R" "$@"
}
# Every file under the results with its modification time (ns), sorted: "path mtime" lines.
snapshot() { (cd "$R" && find . -type f -printf '%p %T@\n' | sort) >"$1"; }
# Files whose mtime changed or that appeared between two snapshots, one path a line.
changed() { join -a 2 "$1" "$2" | awk 'NF == 2 || $2 != $3 { print $1 }'; }
CASES=$($PY "$SRC/pipelines/sweep.py" "$WORK/e2e.json")
ncases=$(echo $CASES | wc -w)
psd_values() { for c in $CASES; do $PY -c 'import json,sys; p=json.load(open(sys.argv[1])); print(sys.argv[2], repr(p["damage_ratio"]), repr(p["breakage_ratio"]), p["fragments"]["count"])' "$R/$c/psd.json" "$c"; done; }

# 1. The full run, two cases at a time.
start=$(date +%s)
dag -j2 >"$WORK/run1.log" 2>&1 || { fail "first run failed:"; tail -30 "$WORK/run1.log"; exit 1; }
echo "e2e: first run $(($(date +%s) - start)) s, $ncases cases"
threads=$(($(nproc) / 2)); [ "$threads" -ge 1 ] || threads=1
grep -q -- "--threads $threads " "$WORK/run1.log" || fail "make -j2 on $(nproc) cores did not pass --threads $threads"
$PY "$SRC/tests/e2e/check_artefacts.py" "$WORK/e2e.json" "$R" $CASES || fail "artefacts inconsistent"
ls "$R"/*/*.time.json >/dev/null 2>&1 || fail "no cost sidecars (*.time.json)"
psd_values >"$WORK/values1"

# 2. A second make does nothing.
snapshot "$WORK/s1"
dag -q || fail "make -q: the DAG is not up to date after a full run"
dag -j2 >"$WORK/run2.log" 2>&1 || fail "second run failed"
grep -q "Nothing to be done" "$WORK/run2.log" || fail "second run did something: $(head -3 "$WORK/run2.log")"
snapshot "$WORK/s2"
[ -z "$(changed "$WORK/s1" "$WORK/s2")" ] || fail "second run changed: $(changed "$WORK/s1" "$WORK/s2" | head)"

# 3. Deleting one case's impact.h5 reruns that case and what depends on it, nothing else.
victim=v6_a45
rm "$R/$victim/impact.h5"
dag -j2 >"$WORK/run3.log" 2>&1 || fail "rerun after deleting $victim/impact.h5 failed"
snapshot "$WORK/s3"
changed "$WORK/s2" "$WORK/s3" >"$WORK/changed3"
for f in ./$victim/impact.h5 ./$victim/fragments.h5 ./$victim/sizes.h5 ./$victim/psd.json ./master-curve.json \
  ./statistics.json ./figures/fig13_damage_ratio.png ./figures/fig17_size_distribution.png ./figures/fig18_breakage_ratio.png \
  ./figures/fig19_damage_vs_breakage.png ./figures/fig20_master_curve.png ./report.md; do
  grep -qxF "$f" "$WORK/changed3" || fail "deleting $victim/impact.h5 did not remake $f"
done
outside=$(grep -v -e "^\./$victim/" -e '^\./master-curve\.' -e '^\./statistics\.json$' -e '^\./report\.md$' -e '^\./figures/' "$WORK/changed3";
  grep -e '^\./figures/fig0[568]_' "$WORK/changed3")
[ -z "$outside" ] || fail "deleting $victim/impact.h5 also remade: $outside"
[ "$(grep -c 'bin/simulate ' "$WORK/run3.log")" = 1 ] || fail "deleting one impact.h5 ran simulate $(grep -c 'bin/simulate ' "$WORK/run3.log") times"

# 4. A killed simulate and a failing fit-ellipsoid leave no target; make resumes. The launcher
# kills simulate (given --end-time 1, it cannot finish first) and adds a bogus option to
# fit-ellipsoid (exit 2); every other tool runs as usual.
cat >"$WORK/launch.sh" <<'EOF'
#!/bin/bash
case $(basename "$1") in
  simulate) timeout -s KILL 0.5 "$@" --end-time 1; exit $? ;;
  fit-ellipsoid) exec "$@" --no-such-option ;;
  *) exec "$@" ;;
esac
EOF
chmod +x "$WORK/launch.sh"
killed=v12_a90
refit=v3_a45
rm "$R/$killed/impact.h5" "$R/$refit/sizes.h5"
snapshot "$WORK/s4"
dag -k -j2 LAUNCH="$WORK/launch.sh" >"$WORK/run4.log" 2>&1 && fail "make succeeded with a killed simulate and a failing fit-ellipsoid"
[ ! -e "$R/$killed/impact.h5" ] || fail "a killed simulate left $killed/impact.h5"
[ ! -e "$R/$refit/sizes.h5" ] || fail "a failed fit-ellipsoid left $refit/sizes.h5"
grep -q "fit-ellipsoid: error: " "$WORK/run4.log" || fail "fit-ellipsoid's error message not shown"
leftovers=$(find "$R" -name '*.tmp.*')
[ -z "$leftovers" ] || fail "temporary files left behind: $leftovers"
snapshot "$WORK/s5"
# Only the killed simulate's checkpoint may appear (not a target: make reruns the case, and a
# checkpoint of another run - this one had another end time - is set aside with a warning).
changes=$(changed "$WORK/s4" "$WORK/s5" | grep -v "/$killed/impact.checkpoint.h5$")
[ -z "$changes" ] || fail "the failed run changed: $(echo "$changes" | head)"
dag -q && fail "make -q says up to date with two targets missing"
dag -j2 >"$WORK/run5.log" 2>&1 || { fail "resume failed:"; tail -20 "$WORK/run5.log"; }
snapshot "$WORK/s6"
changed "$WORK/s5" "$WORK/s6" >"$WORK/changed6"
for f in ./$killed/impact.h5 ./$killed/psd.json ./$refit/sizes.h5 ./$refit/psd.json ./master-curve.json ./report.md; do
  grep -qxF "$f" "$WORK/changed6" || fail "resume did not remake $f"
done
grep -qxF "./$refit/impact.h5" "$WORK/changed6" && fail "resume reran simulate of $refit (only its sizes.h5 was missing)"
outside=$(grep -v -e "^\./$killed/" -e "^\./$refit/" -e '^\./master-curve\.' -e '^\./statistics\.json$' -e '^\./report\.md$' -e '^\./figures/' \
  "$WORK/changed6")
[ -z "$outside" ] || fail "resume also remade: $outside"
dag -q || fail "make -q: not up to date after the resume"

# 5. Touching the scene reruns everything, and the rerun reproduces every number (the tools are
# deterministic, docs/architecture.md "Conventions").
sleep 0.01
touch "$WORK/e2e.json"
dag -j2 >"$WORK/run6.log" 2>&1 || fail "rerun after touching the scene failed"
snapshot "$WORK/s7"
stale=$(join "$WORK/s6" "$WORK/s7" | awk '$2 == $3 && $1 !~ /\.(vtu|pvd|time\.json|dat|vars\.gp)$/ && $1 != "./seeds.txt" { print $1 }')
[ -z "$stale" ] || fail "touching the scene did not remake: $stale"
# Each run is counted twice: the "+ command" lines of make's log, and the cost sidecars
# (<output>.time.json, written by pipelines/timed.py after each successful run) that changed. With
# -j2 the log once held one line fewer than the sidecars (an ASan run of .ci/run, session 10; not
# reproduced since): so a short log count is accepted when the sidecars show every run, and a
# count above the expected one (a step run twice) always fails.
for tool in pack bond simulate label-fragments fit-ellipsoid size-distribution fit-master-curve; do
  n=$(grep -o "bin/$tool " "$WORK/run6.log" | wc -l)
  want=$ncases
  case $tool in pack | bond | fit-master-curve) want=1 ;; esac
  case $tool in
    pack) stem=packing ;; bond) stem=assembly ;; simulate) stem=impact ;; label-fragments) stem=fragments ;;
    fit-ellipsoid) stem=sizes ;; size-distribution) stem=psd ;; fit-master-curve) stem=master-curve ;;
  esac
  made=$(join "$WORK/s6" "$WORK/s7" | awk -v s="/$stem.time.json" '$2 != $3 && substr($1, length($1) - length(s) + 1) == s' | wc -l)
  [ "$made" = "$want" ] || fail "touching the scene remade $made $stem.time.json sidecars, expected $want"
  if [ "$n" -gt "$want" ] || { [ "$n" -lt "$want" ] && [ "$made" != "$want" ]; }; then
    fail "touching the scene ran $tool $n times (log), expected $want"
  elif [ "$n" -lt "$want" ]; then
    echo "e2e: note: the log shows $tool $n times, its sidecars $made (a log line lost to -j2 output)"
  fi
done
psd_values >"$WORK/values2"
diff "$WORK/values1" "$WORK/values2" >/dev/null || fail "the rerun changed results: $(diff "$WORK/values1" "$WORK/values2")"
$PY "$SRC/tests/e2e/check_artefacts.py" "$WORK/e2e.json" "$R" $CASES >/dev/null || fail "artefacts inconsistent after rerun"

echo "e2e: $failures failures, $(($(date +%s) - start)) s"
[ "$failures" = 0 ]
