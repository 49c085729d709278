#!/usr/bin/python3
"""Writes the bad-input corpus of tests/tools/bad_corpus.sh into tests/data/bad/corpus/.

usage: make_corpus.py BIN     (BIN: a build's bin folder, to make the good files the cases derive from)

The good files (corpus/good/) are a hand-built 12-sphere impact (tests/data/analysis/make_impact.py)
and what the tools make of it, and the tiny scene's packing and assembly. Every case changes one
thing in one good file; manifest.tsv lists each case as
    name <TAB> tool <TAB> arguments <TAB> message
with @GOOD/x@ for a good file, @CASE@ for the case's file, @OUT@ for the output and @SRC/x for a
file of the source tree (paths stay relative to the clone). The message
is the text the tool's error (exit 2) must contain; README.md lists the cases. Re-run after a
change to a file format; review the diff of manifest.tsv.
"""
import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

BIN = os.path.abspath(sys.argv[1])
HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
OUT = os.path.join(HERE, "corpus")
GOOD = os.path.join(OUT, "good")
TINY = os.path.join(SRC, "data", "scenes", "tiny.json")

shutil.rmtree(OUT, ignore_errors=True)
os.makedirs(GOOD)


def run(*args):
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=GOOD)


# Good files. Paths recorded in provenance are relative (the tools run in corpus/good).
run(f"{BIN}/pack", TINY, "-o", "packing.h5")
run(f"{BIN}/bond", TINY, "packing.h5", "-o", "assembly.h5")
subprocess.run(["/usr/bin/python3", os.path.join(SRC, "tests/data/analysis/make_impact.py"), os.path.join(GOOD, "impact.h5")],
               check=True)
run(f"{BIN}/label-fragments", "impact.h5", "-o", "fragments.h5")
run(f"{BIN}/fit-ellipsoid", "impact.h5", "fragments.h5", "-o", "sizes.h5")
run(f"{BIN}/size-distribution", "impact.h5", "fragments.h5", "sizes.h5", "-o", "psd.json")
UCS_TINY = os.path.join(SRC, "data", "scenes", "ucs-tiny.json")
run(f"{BIN}/pack", UCS_TINY, "-o", "ucs_packing.h5")
run(f"{BIN}/bond", UCS_TINY, "ucs_packing.h5", "-o", "ucs_assembly.h5")
run(f"{BIN}/simulate", UCS_TINY, "ucs_assembly.h5", "--threads", "1", "--snapshots", "0", "-o", "test.h5")
os.remove(os.path.join(GOOD, "ucs_packing.h5"))
os.remove(os.path.join(GOOD, "ucs_assembly.h5"))
for f in os.listdir(GOOD):
    if f.endswith((".vtu", ".pvd")):
        os.remove(os.path.join(GOOD, f))
subprocess.run(["/usr/bin/python3", os.path.join(SRC, "tests/data/fit/make_psd.py"), os.path.join(GOOD, "sweep")],
               check=True, stdout=subprocess.DEVNULL)
for f in os.listdir(os.path.join(GOOD, "sweep")):  # the synthetic sweep names the tiny scene
    p = os.path.join(GOOD, "sweep", f)
    j = json.load(open(p))
    j.setdefault("provenance", {})["scene_sha256"] = "0" * 64
    json.dump(j, open(p, "w"), indent=2)

cases = []  # (name, tool, args, message)

# The command line of each tool with one input replaced by @CASE@.
COMMANDS = {
    "scene": ("pack", "@CASE@ -o @OUT@"),
    "packing": ("bond", "@SRC/data/scenes/tiny.json @CASE@ -o @OUT@"),
    "assembly": ("simulate", "@SRC/data/scenes/tiny.json @CASE@ --velocity 10 --angle 90 --end-time 1e-6 --threads 1 -o @OUT@"),
    "impact": ("label-fragments", "@CASE@ -o @OUT@"),
    "impact-fit": ("fit-ellipsoid", "@CASE@ @GOOD/fragments.h5@ -o @OUT@"),
    "fragments": ("fit-ellipsoid", "@GOOD/impact.h5@ @CASE@ -o @OUT@"),
    "fragments-psd": ("size-distribution", "@GOOD/impact.h5@ @CASE@ @GOOD/sizes.h5@ -o @OUT@"),
    "sizes": ("size-distribution", "@GOOD/impact.h5@ @GOOD/fragments.h5@ @CASE@ -o @OUT@"),
    "test": ("measure-strength", "@CASE@ -o @OUT@"),
    "psd": ("fit-master-curve", "@GOOD/sweep/psd_v10_a90.json@ @CASE@ @GOOD/sweep/psd_v40_a90.json@ "
                                "@GOOD/sweep/psd_v60_a90.json@ @GOOD/sweep/psd_v30_a45.json@ -o @OUT@"),
}
GOOD_OF = {"scene": TINY, "packing": "packing.h5", "assembly": "assembly.h5", "impact": "impact.h5",
           "impact-fit": "impact.h5", "fragments": "fragments.h5", "fragments-psd": "fragments.h5",
           "sizes": "sizes.h5", "test": "test.h5", "psd": "sweep/psd_v20_a90.json"}


def good(position):
    g = GOOD_OF[position]
    return g if os.path.isabs(g) else os.path.join(GOOD, g)


def add(name, position, message, make):
    """make(path) writes the case file."""
    ext = os.path.splitext(good(position))[1]
    path = os.path.join(OUT, name + ext)
    make(path)
    tool, args = COMMANDS[position]
    cases.append((name, tool, args.replace("@CASE@", "@CASE/" + name + ext + "@"), message))


def truncated(position, size):
    def make(path):
        data = open(good(position), "rb").read()
        n = size if size >= 0 else len(data) // 2
        open(path, "wb").write(data[:n])
    return make


def bit_flipped(position, offset, bit=0):
    def make(path):
        data = bytearray(open(good(position), "rb").read())
        data[offset] ^= 1 << bit
        open(path, "wb").write(bytes(data))
    return make


def copy_then(position, *edits):
    """The good file with h5py edits fn(f) applied."""
    def make(path):
        shutil.copy(good(position), path)
        with h5py.File(path, "r+") as f:
            for fn in edits:
                fn(f)
    return make


def set_value(dataset, value, index=0):
    def fn(f):
        d = f[dataset][...]
        d.flat[index] = value
        f[dataset][...] = d
    return fn


def emptied(dataset):
    def fn(f):
        shape = list(f[dataset].shape)
        dtype = f[dataset].dtype
        del f[dataset]
        shape[0] = 0
        f[dataset] = np.zeros(shape, dtype)
    return fn


def attr(name, value):
    def fn(f):
        f.attrs[name] = value
    return fn


def replaced_by(other):
    def make(path):
        shutil.copy(other if os.path.isabs(other) else os.path.join(GOOD, other), path)
    return make


def hdf5_generic(kind, position, wrong, wrong_message):
    """Truncated, bit-flipped, newer format_version, a file of another kind."""
    add(f"{kind}_truncated_0", position, "not an HDF5 file", truncated(position, 0))
    add(f"{kind}_truncated_512", position, "cannot open HDF5 file", truncated(position, 512))
    add(f"{kind}_truncated_half", position, "cannot open HDF5 file", truncated(position, -1))
    add(f"{kind}_flipped_signature", position, "not an HDF5 file", bit_flipped(position, 1))
    add(f"{kind}_format_version_2", position, "format_version 2 is newer than this dembreak reads (1)",
        copy_then(position, attr("format_version", np.int64(2))))
    add(f"{kind}_is_{wrong.split('.')[0]}", position, wrong_message, replaced_by(wrong))


def nan_cases(kind, position, datasets):
    """One case per (dataset, index, value, message)."""
    for ds, idx, val, msg in datasets:
        v = {np.nan: "nan", np.inf: "inf", -np.inf: "minus_inf"}.get(val, str(val))
        add(f"{kind}_{ds.strip('/').replace('/', '_')}_{v}", position, msg, copy_then(position, set_value(ds, val, idx)))


def empty_cases(kind, position, datasets):
    for ds, msg in datasets:
        add(f"{kind}_{ds.strip('/').replace('/', '_')}_empty", position, msg, copy_then(position, emptied(ds)))


def hdf5_reader(kind, wrong, wrong_message, nans, empties, more=(), empty_position=None):
    """The cases of a reader of one HDF5 kind (the input at position `kind`): hdf5_generic, nan_cases,
    the `more` cases (name, message, make), then empty_cases (at `empty_position`, default `kind`)."""
    hdf5_generic(kind, kind, wrong, wrong_message)
    nan_cases(kind, kind, nans)
    for name, message, make in more:
        add(name, kind, message, make)
    empty_cases(kind, empty_position or kind, empties)


NAN, INF = np.nan, np.inf

# scene.json, read by every scene tool (pack here); the scene_* cases beside this folder are more.
add("scene_is_hdf5", "scene", "not valid JSON", replaced_by("packing.h5"))
add("scene_is_psd", "scene", "name: missing", replaced_by("psd.json"))
add("scene_empty", "scene", "not valid JSON", lambda p: open(p, "w").close())
add("scene_flipped_key", "scene", "numerics.ehergy_tolerance: unknown key",
    lambda p: open(p, "w").write(open(TINY).read().replace('"energy_tolerance"', '"ehergy_tolerance"')))
add("scene_inf_string", "scene", "numerics.end_time: must be a number",
    lambda p: open(p, "w").write(open(TINY).read().replace('"end_time": 2e-4', '"end_time": "inf"')))

# packing.h5, read by bond.
hdf5_reader("packing", "sizes.h5", "is a sizes.h5 (written by fit-ellipsoid), not a packing.h5 from pack", [
    ("/particles/position", 4, NAN, "dataset /particles/position: row 1: must be finite, got ("),
    ("/particles/position", 0, INF, "dataset /particles/position: row 0: must be finite, got (inf"),
    ("/particles/radius", 3, NAN, "dataset /particles/radius: entry 3: must be finite and > 0, got nan"),
    ("/particles/radius", 0, -INF, "dataset /particles/radius: entry 0: must be finite and > 0, got -inf"),
    ("/particles/mass", 2, NAN, "/particles/mass: must be finite and > 0, got nan at index 2")],
    [("/particles/position", "/particles/position: holds no particles")])

# An attribute that must be one value, given as an array (H5Aread would write past the value).
add("packing_format_version_array", "packing", "attribute format_version: must be a single value, has 4 elements",
    copy_then("packing", attr("format_version", np.array([1, 1, 1, 1], dtype=np.int64))))

# assembly.h5, read by simulate.
hdf5_reader("assembly", "fragments.h5",
            "is a fragments.h5 (written by label-fragments), not an assembly.h5 from bond (or a packing.h5 from pack)", [
                ("/particles/position", 7, NAN, "dataset /particles/position: row 2: must be finite, got ("),
                ("/particles/radius", 1, INF, "dataset /particles/radius: entry 1: must be finite and > 0, got inf"),
                ("/bonds/radius", 5, NAN, "dataset /bonds/radius: entry 5: must be finite and > 0, got nan"),
                ("/bonds/length", 2, INF, "dataset /bonds/length: entry 2: must be finite and > 0, got inf")],
            [("/particles/position", "/particles/position: holds no particles"),
             ("/bonds/radius", "dataset /bonds/radius: must have")])

# impact.h5, read by label-fragments (and, second position, by fit-ellipsoid).
hdf5_generic("impact", "impact", "fragments.h5",
             "is a fragments.h5 (written by label-fragments), not an impact.h5 from simulate")
add("impact_is_assembly", "impact-fit", "is an assembly.h5 (written by bond), not an impact.h5 from simulate",
    replaced_by("assembly.h5"))
nan_cases("impact", "impact", [
    ("/particles/position", 5, NAN, "dataset /particles/position: row 1: must be finite, got (0.002, 0, nan)"),
    ("/particles/radius", 2, NAN, "dataset /particles/radius: entry 2: must be finite and > 0, got nan"),
    ("/particles/mass", 7, INF, "dataset /particles/mass: entry 7: must be finite and > 0, got inf"),
    ("/bonds/intact", 0, 7, "dataset /bonds/intact: entry 0: must be 0 or 1, got 7")])
nan_cases("impact", "impact-fit", [("/initial/position", 3, NAN, "dataset /initial/position: row 1: must be finite, got (nan, -0.001, 0.001)")])
empty_cases("impact", "impact", [("/particles/position", "dataset /particles/radius: must have 0 entries, has 12"),
                                 ("/bonds/intact", "dataset /bonds/intact: must have 11 rows, has 0")])

# fragments.h5, read by fit-ellipsoid (and size-distribution).
hdf5_reader("fragments", "sizes.h5", "is a sizes.h5 (written by fit-ellipsoid), not a fragments.h5 from label-fragments", [
    ("/fragments/mass", 0, NAN, "dataset /fragments/mass: fragment 0 has mass nan but 4 in"),
    ("/particles/fragment", 0, 99, "dataset /particles/fragment: entry 0: must be a fragment id in [0, 8), got 99")],
    [("/particles/fragment", "dataset /particles/fragment: has 0 entries but")], empty_position="fragments-psd")

# sizes.h5, read by size-distribution.
hdf5_reader("sizes", "fragments.h5", "is a fragments.h5 (written by label-fragments), not a sizes.h5 from fit-ellipsoid", [
    ("/sizes/D2", 1, NAN, "dataset /sizes/D2: entry 1: must be finite and > 0, got nan"),
    ("/sizes/D1", 1, INF, "dataset /sizes/D1: entry 1: must be finite and > 0, got inf"),
    ("/sizes/mass", 4, NAN, "dataset /sizes/mass: fragment 4 has mass nan but 1 in"),
    ("/sizes/semi_axes", 0, NAN, "dataset /sizes/semi_axes: row 0: must be finite, got (nan,")],
    [("/sizes/D2", "dataset /sizes/D2: has 0 entries but")],
    more=[("sizes_l0_nan", "attribute l0: must be > 0, got nan", copy_then("sizes", attr("l0", np.nan)))])

# test.h5 (a platen test of the ucs-tiny scene), read by measure-strength.
LOADING_BAD = [("force_top", 5, NAN), ("force_bottom", 0, INF), ("time", 3, NAN), ("displacement", 7, NAN)]
hdf5_reader("test", "impact.h5", "dataset /loading/time: missing (written by simulate for a loading scene)",
            [(f"/loading/{name}", i, value, f"/loading/{name}: must be finite, got {value} at index {i}")
             for name, i, value in LOADING_BAD],
            [("/loading/time", "/loading/time: needs at least 2 samples, has 0"),
             ("/loading/force_top", "/loading/force_top: must have 1157 entries (as /loading/time), has 0")])
add("test_platen_speed_array", "test", "attribute platen_speed: must be a single value, has 50 elements",
    copy_then("test", attr("platen_speed", np.full(50, 0.025))))
add("test_stop_reason_array", "test", "attribute stop_reason: must be a single value, has 2 elements",
    copy_then("test", attr("stop_reason", np.array([b"force_drop", b"x" * 100]))))

# psd.json, read by fit-master-curve (the second of five files).
def psd_edit(fn):
    def make(path):
        j = json.load(open(good("psd")))
        fn(j)
        open(path, "w").write(json.dumps(j, indent=2))
    return make


def psd_text(fn):
    def make(path):
        open(path, "w").write(fn(open(good("psd")).read()))
    return make


add("psd_truncated", "psd", "not valid JSON", psd_text(lambda t: t[:len(t) // 2]))
add("psd_empty", "psd", "not valid JSON", psd_text(lambda t: ""))
add("psd_nan_literal", "psd", "not valid JSON", psd_text(lambda t: t.replace('"velocity": 20.0', '"velocity": NaN', 1)))
add("psd_velocity_null", "psd", "velocity: must be a number, got null", psd_edit(lambda j: j.update(velocity=None)))
add("psd_breakage_ratio_inf", "psd", "not valid JSON: [json.exception.out_of_range.406] number overflow",
    psd_text(lambda t: t.replace('"breakage_ratio": ', '"breakage_ratio": 1e999, "x": ', 1)))
add("psd_angle_string", "psd", "angle_deg: must be a number, got a string \"90\"", psd_edit(lambda j: j.update(angle_deg="90")))
add("psd_other_scene", "psd", "provenance.scene_sha256: comes from another scene",
    psd_edit(lambda j: j["provenance"].update(scene_sha256="f" * 64)))
add("psd_is_master_curve", "psd", "provenance.tool: is \"fit-master-curve\", not \"size-distribution\"",
    psd_edit(lambda j: j["provenance"].update(tool="fit-master-curve")))
add("psd_is_hdf5", "psd", "not valid JSON", replaced_by("sizes.h5"))

with open(os.path.join(HERE, "manifest.tsv"), "w") as f:
    f.write("# name\ttool\targuments\tmessage (generated by make_corpus.py)\n")
    for c in cases:
        f.write("\t".join(c) + "\n")
# The corpus's table in README.md (between the markers).
readme = os.path.join(HERE, "README.md")
text = open(readme).read()
begin, end = "<!-- corpus: generated by make_corpus.py -->", "<!-- end of corpus -->"
rows = ["| case | tool | message |", "|---|---|---|"]
for name, tool, _, message in cases:
    rows.append(f"| {name} | {tool} | `{message}` |".replace("|`", "| `"))
block = begin + "\n" + "\n".join(rows) + "\n" + end
if begin in text:
    text = text[:text.index(begin)] + block + text[text.index(end) + len(end):]
else:
    text = text.rstrip("\n") + "\n\n" + block + "\n"
open(readme, "w").write(text)

counts = {}
for c in cases:
    counts[c[1]] = counts.get(c[1], 0) + 1
print(len(cases), "cases:", ", ".join(f"{t} {n}" for t, n in sorted(counts.items())))
