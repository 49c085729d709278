#!/usr/bin/python3
"""check_output.py FILE...: each file is complete and valid, exit 1 (naming it) when one is not.

For the fault tests (tests/tools/kill.sh, full_disk.sh): an .h5 opens with h5py and every dataset
and attribute reads in full; a .json parses; a .vtu or .pvd is a whole XML document; a .png
carries its final IEND chunk; an .svg ends with </svg>.
"""
import json
import sys
import xml.etree.ElementTree as ET


def check(path):
    if path.endswith(".h5"):
        import h5py
        import numpy as np
        with h5py.File(path, "r") as f:
            for k in f.attrs:
                f.attrs[k]
            def visit(name, obj):
                if isinstance(obj, h5py.Dataset):
                    np.asarray(obj[...])
                for k in obj.attrs:
                    obj.attrs[k]
            f.visititems(visit)
            if "format_version" not in f.attrs:
                raise ValueError("no format_version attribute")
    elif path.endswith(".json"):
        json.load(open(path))
    elif path.endswith((".vtu", ".pvd")):
        ET.parse(path)
    elif path.endswith(".png"):
        data = open(path, "rb").read()
        if not (data.startswith(b"\x89PNG") and data.endswith(b"IEND\xaeB`\x82")):
            raise ValueError("not a complete PNG")
    elif path.endswith(".svg"):
        if not open(path).read().rstrip().endswith("</svg>"):
            raise ValueError("not a complete SVG")
    else:
        raise ValueError("unknown kind of file")


bad = 0
for p in sys.argv[1:]:
    try:
        check(p)
    except Exception as e:  # noqa: BLE001 - any failure to read is the finding
        print(f"check_output.py: {p}: incomplete or invalid: {e}", file=sys.stderr)
        bad += 1
sys.exit(1 if bad else 0)
