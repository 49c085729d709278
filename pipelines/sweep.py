#!/usr/bin/python3
"""sweep.py SCENE.json [--steepest] [--extreme-speeds | --fastest] | --scene-seed: the impact cases of a scene's sweep, as the DAG names them.

Prints one word per case, `v<velocity>_a<angle>` (numbers in %g form, e.g. v40_a60, v12.5_a90),
velocities outer and angles inner in the scene's order: every `impact.velocities` × every
`impact.angles_deg` (docs/scene.md). With --steepest only the cases at the largest angle (the normal
impacts, θ = 90°, when the sweep has them: paper Fig. 5). With --extreme-speeds only the cases at the
smallest and the largest velocity (paper Figs 6–7, with --steepest), with --fastest only those at the
largest velocity (paper Figs 8–11). With --scene-seed the scene's
`assembly.seed` instead (the body whose results sit at the top of the results folder,
docs/workflow.md "Seeds"). Exit 2 with a message naming the file
and key when the sweep cannot be read; the tools validate the values themselves.
"""
import json
import sys

from script_io import fail, read_json


def numbers(impact, path, key):
    values = impact.get(key)
    if not isinstance(values, list) or not values:
        fail(f"{path}: impact.{key}: must be a non-empty list of numbers, got {json.dumps(values)}")
    for v in values:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            fail(f"{path}: impact.{key}: must be a non-empty list of numbers, got {json.dumps(v)}")
    return values


def main(argv):
    if len(argv) < 2 or argv[1].startswith("-"):
        fail("usage: sweep.py SCENE.json [--steepest] [--extreme-speeds | --fastest] | --scene-seed")
    path = argv[1]
    scene = read_json(path, "the scene")
    impact = scene.get("impact") if isinstance(scene, dict) else None
    if not isinstance(impact, dict):
        fail(f"{path}: impact: must be an object, got {json.dumps(impact)}")
    if "--scene-seed" in argv[2:]:
        seed = (scene.get("assembly") or {}).get("seed") if isinstance(scene.get("assembly"), dict) else None
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            fail(f"{path}: assembly.seed: must be an integer >= 0, got {json.dumps(seed)}")
        print(seed)
        return
    velocities = numbers(impact, path, "velocities")
    angles = numbers(impact, path, "angles_deg")
    if "--steepest" in argv[2:]:
        angles = [max(angles)]
    if "--extreme-speeds" in argv[2:]:
        velocities = sorted({min(velocities), max(velocities)})
    elif "--fastest" in argv[2:]:
        velocities = [max(velocities)]
    print(" ".join(f"v{v:g}_a{a:g}" for v in velocities for a in angles))


if __name__ == "__main__":
    main(sys.argv)
