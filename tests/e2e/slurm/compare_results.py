#!/usr/bin/python3
"""compare_results.py A B: two results/ trees of the same sweep are identical apart from provenance.

Compared: every file of either tree (a file in only one of them fails), except the cost sidecars
(*.time.json: wall and CPU time), the SLURM logs (slurm/) and report.md, whose cost figures differ
(its tables of results are compared with the cost columns and the Cost section removed).
- HDF5: the same groups and datasets, every dataset bitwise equal (dtype, shape, bytes), and every
  root attribute equal except the provenance ones (PROVENANCE below: who, when, where, with how
  many threads).
- JSON: equal after dropping `provenance` objects, with the tree's own folder replaced by a
  placeholder in every string (file names inside the JSON point into the tree).
- Anything else (figure data, VTU, PNG/SVG apart from their embedded paths): bytes equal after
  the same folder replacement; PNG files are skipped (pngcairo embeds nothing reproducible-proof,
  and the figures' numbers are compared through figures/data/).
Prints one line per difference; exit 1 if there is one.
"""
import json
import os
import re
import sys

import h5py
import numpy as np

PROVENANCE = {"command_line", "created", "git_commit", "version", "scene_file", "bond_scene_file", "packing",
              "impact_file", "fragments_file", "sizes_file", "threads"}
differences = []


def files(root):
    out = set()
    for d, _, names in os.walk(root):
        for n in names:
            rel = os.path.relpath(os.path.join(d, n), root)
            if rel.startswith("slurm" + os.sep) or rel.endswith(".time.json") or rel.endswith(".png"):
                continue
            out.add(rel)
    return out


def h5_items(path):
    items = {}
    with h5py.File(path, "r") as f:
        attrs = {k: f.attrs[k] for k in f.attrs if k not in PROVENANCE}

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                data = obj[()]
                items[name] = (str(obj.dtype), obj.shape, np.asarray(data).tobytes())
            else:
                items[name] = ("group",)
        f.visititems(visit)
    return attrs, items


def same_attr(a, b):
    try:
        return bool(np.array_equal(np.asarray(a), np.asarray(b)))
    except Exception:
        return a == b


def strip(value, root):
    if isinstance(value, dict):
        return {k: strip(v, root) for k, v in value.items() if k != "provenance"}
    if isinstance(value, list):
        return [strip(v, root) for v in value]
    if isinstance(value, str):
        return value.replace(root, "<results>")
    return value


def report_tables(text, root):
    text = text.replace(root, "<results>")
    text = text.split("## Cost")[0]
    out = []
    for line in text.splitlines():
        if line.startswith("| `v"):
            line = "|".join(line.split("|")[:-3])  # drop simulate wall and CPU
        if line.startswith("- git commit") or line.startswith("- tool versions"):
            continue
        out.append(line)
    return out


def main(argv):
    a, b = os.path.abspath(argv[1]), os.path.abspath(argv[2])
    fa, fb = files(a), files(b)
    for rel in sorted(fa ^ fb):
        differences.append(f"{rel}: only in {a if rel in fa else b}")
    for rel in sorted(fa & fb):
        pa, pb = os.path.join(a, rel), os.path.join(b, rel)
        if rel.endswith(".h5"):
            (aa, ia), (ab, ib) = h5_items(pa), h5_items(pb)
            if set(aa) != set(ab):
                differences.append(f"{rel}: root attributes differ: {sorted(set(aa) ^ set(ab))}")
            for k in set(aa) & set(ab):
                va, vb = aa[k], ab[k]
                if isinstance(va, (bytes, str)):
                    va = strip(va.decode() if isinstance(va, bytes) else va, a)
                    vb = strip(vb.decode() if isinstance(vb, bytes) else vb, b)
                if not same_attr(va, vb):
                    differences.append(f"{rel}: attribute {k}: {va!r} != {vb!r}")
            if set(ia) != set(ib):
                differences.append(f"{rel}: datasets differ: {sorted(set(ia) ^ set(ib))}")
            for k in sorted(set(ia) & set(ib)):
                if ia[k] != ib[k]:
                    differences.append(f"{rel}: dataset {k} differs")
        elif rel.endswith(".json"):
            ja, jb = (strip(json.load(open(p, encoding="utf-8")), r) for p, r in ((pa, a), (pb, b)))
            if ja != jb:
                keys = sorted(k for k in set(ja) | set(jb) if ja.get(k) != jb.get(k)) if isinstance(ja, dict) else []
                differences.append(f"{rel}: JSON differs (keys {keys})")
        elif rel == "report.md":
            ra = report_tables(open(pa, encoding="utf-8").read(), a)
            rb = report_tables(open(pb, encoding="utf-8").read(), b)
            if ra != rb:
                diff = [f"{x!r} != {y!r}" for x, y in zip(ra, rb) if x != y][:3]
                differences.append(f"report.md: tables differ: {diff or 'length'}")
        else:
            da = re.sub(re.escape(a.encode()), b"<results>", open(pa, "rb").read())
            db = re.sub(re.escape(b.encode()), b"<results>", open(pb, "rb").read())
            if da != db:
                differences.append(f"{rel}: bytes differ")
    for d in differences:
        print(f"DIFF: {d}")
    print(f"compare_results: {len(fa & fb)} files compared, {len(differences)} differences")
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
