#!/bin/bash
# The bad-input corpus (tests/data/bad/manifest.tsv, made by tests/data/bad/make_corpus.py) from
# the outside: every case exits 2 with `<tool>: error: ` and its message on stderr (naming the
# case's file), prints nothing on stdout, and leaves no output or temporary file behind.
set -u
BIN=$(cd "$1" && pwd)
SRC=$(cd "$2" && pwd)
BAD=$SRC/tests/data/bad
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
fails=0 ran=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

while IFS=$'\t' read -r name tool args message; do
  case "$name" in '#'* | '') continue ;; esac
  ran=$((ran + 1))
  rm -rf "$WORK/out"
  mkdir -p "$WORK/out"
  args=${args//@GOOD\//$BAD/corpus/good/}
  args=${args//@CASE\//$BAD/corpus/}
  args=${args//@OUT@/$WORK/out/result}
  args=${args//@SRC\//$SRC/}
  args=${args//@/}
  file=$(echo "$args" | tr ' ' '\n' | grep -F "$BAD/corpus/$name." | head -n 1)
  # shellcheck disable=SC2086  # the arguments are words without spaces
  (cd "$WORK" && timeout 60 "$BIN/$tool" $args >"$WORK/stdout" 2>"$WORK/stderr")
  rc=$?
  [ "$rc" = 2 ] || fail "$name: $tool exit $rc, expected 2: $(head -c 400 "$WORK/stderr")"
  grep -qF -- "$tool: error: " "$WORK/stderr" || fail "$name: no '$tool: error: ' prefix: $(head -c 400 "$WORK/stderr")"
  grep -qF -- "$message" "$WORK/stderr" || fail "$name: stderr lacks '$message': $(head -c 400 "$WORK/stderr")"
  [ -z "$file" ] || grep -qF -- "$file" "$WORK/stderr" || fail "$name: the message does not name $file"
  [ ! -s "$WORK/stdout" ] || fail "$name: wrote on stdout: $(head -c 200 "$WORK/stdout")"
  [ -z "$(ls -A "$WORK/out")" ] || fail "$name: left $(ls -A "$WORK/out")"
done <"$BAD/manifest.tsv"

# Fuzz findings in dembreak's readers (tests/data/bad/fuzz_<harness>_*, message in .expect).
# finding FILE TOOL ARGS...: TOOL exits 2 with FILE.expect's message on stderr and writes nothing.
finding() {
  local f=$1 tool=$2
  shift 2
  timeout 60 "$BIN/$tool" "$@" >"$WORK/stdout" 2>"$WORK/stderr"
  local rc=$?
  [ "$rc" = 2 ] || fail "$(basename "$f"): $tool exit $rc, expected 2: $(head -c 300 "$WORK/stderr")"
  grep -qF -- "$(cat "$f.expect")" "$WORK/stderr" || fail "$(basename "$f"): stderr lacks '$(cat "$f.expect")': $(head -c 300 "$WORK/stderr")"
  [ -z "$(ls -A "$WORK/out")" ] || fail "$(basename "$f"): left $(ls -A "$WORK/out")"
}
for f in "$BAD"/fuzz_*; do
  case "$f" in *.expect) continue ;; esac
  ran=$((ran + 1))
  rm -rf "$WORK/out" && mkdir -p "$WORK/out"
  case $(basename "$f") in
    fuzz_assembly_*)
      finding "$f" simulate "$SRC/data/scenes/tiny.json" "$f" --velocity 10 --angle 90 --end-time 1e-6 --threads 1 \
        -o "$WORK/out/result" ;;
    fuzz_packing_*) finding "$f" bond "$SRC/data/scenes/tiny.json" "$f" -o "$WORK/out/assembly.h5" ;;
    fuzz_scene_*)  # the scene file, then NUL-separated --set overrides (tests/fuzz/fuzz_scene.cpp)
      parts=()
      readarray -d '' parts <"$f"
      printf '%s' "${parts[0]}" >"$WORK/scene.json"
      sets=()
      for p in "${parts[@]:1}"; do sets+=(--set "$p"); done
      finding "$f" pack "$WORK/scene.json" "${sets[@]}" -o "$WORK/out/packing.h5" ;;
    *) fail "$(basename "$f"): no tool for this harness's findings" ;;
  esac
done

[ "$ran" -ge 60 ] || fail "only $ran cases in the corpus"
echo "bad_corpus: $ran cases, $fails failures"
[ "$fails" = 0 ]
