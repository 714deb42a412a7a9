#!/usr/bin/env python3
"""Which open-section segments change side when a scene's start and goal orient them.

For every 2D scene given (default: the bundled meshes/*/scene*.json with "space": "2d" and
every corpus scene in CACHE/scenes/, CACHE as in bench/corpus/make_corpus.py), cuts the
scene's plane with `clamber slice --free START --free GOAL` and compares each open segment's
outward side ("sides": the free points' reach, else the parity rule) against the parity rule
alone ("sides_2d", main's rule before; geometry/Orientation.h). Prints per scene: open
segments, segments the reach gave a side, and those whose side changed, then each changed
segment (polyline, index, its ends in plane coordinates, the outward normal before -> after).
    [CLAMBER=build/tools/clamber] [CLAMBER_CORPUS_CACHE=...] bench/section_sides.py [SCENE.json ...]
"""
import glob
import json
import math
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
clamber = os.environ.get("CLAMBER", os.path.join(root, "build", "tools", "clamber"))
cache = os.environ.get("CLAMBER_CORPUS_CACHE", os.path.expanduser("~/.cache/clamber-corpus"))


def scenes():
    if len(sys.argv) > 1:
        return sys.argv[1:]
    found = []
    for path in sorted(glob.glob(os.path.join(root, "meshes", "*", "scene*.json")) +
                       glob.glob(os.path.join(cache, "scenes", "*", "scene.json"))):
        try:
            if json.load(open(path)).get("space") == "2d":
                found.append(path)
        except (OSError, ValueError):
            pass
    return found


def main():
    total = {"open": 0, "reach": 0, "changed": 0}
    with tempfile.TemporaryDirectory() as tmp:
        for path in scenes():
            scene = json.load(open(path))
            env = scene["environment"]
            mesh = os.path.join(os.path.dirname(path), env["mesh"])
            name = os.path.relpath(path, root) if path.startswith(root) else os.path.basename(os.path.dirname(path))
            out = os.path.join(tmp, "slice.json")
            args = [clamber, "slice", mesh, "--origin", ",".join(map(str, scene["plane"]["origin"])),
                    "--normal", ",".join(map(str, scene["plane"]["normal"])), "-o", out,
                    "--up", env.get("up", "+y").lstrip("+-"), "--scale", str(env.get("scale", 1.0)),
                    "--free", ",".join(map(str, scene["start"]["root"])),
                    "--free", ",".join(map(str, scene["goal"]["root"]))]
            run = subprocess.run(args, capture_output=True, text=True)
            if run.returncode != 0:
                print("%-40s slice failed: %s" % (name, run.stderr.strip()))
                continue
            faces = int(run.stdout.split(" take the side the free points reach")[0].rsplit(" ", 1)[1]) \
                if "take the side" in run.stdout else 0
            section = json.load(open(out))
            changes = []
            opened = 0
            for l, line in enumerate(section["polylines"]):
                if line["closed"]:
                    continue
                opened += len(line["sides"])
                for i, (new, old) in enumerate(zip(line["sides"], line["sides_2d"])):
                    if new == old:
                        continue
                    (ax, ay), (bx, by) = line["points"][i], line["points"][i + 1]
                    length = math.hypot(bx - ax, by - ay) or 1.0
                    right = ((by - ay) / length, -(bx - ax) / length)
                    changes.append("    polyline %d segment %d (%.3f, %.3f)-(%.3f, %.3f) %.2f m: normal "
                                   "(%.2f, %.2f) -> (%.2f, %.2f)" % (
                                       l, i, ax, ay, bx, by, length, old * right[0], old * right[1],
                                       new * right[0], new * right[1]))
            total["open"] += opened
            total["reach"] += faces
            total["changed"] += len(changes)
            print("%-40s open segments %4d  by reach %4d  changed %3d" % (name, opened, faces, len(changes)))
            for line in changes:
                print(line)
    print("all: open segments %d, by reach %d, changed %d" % (total["open"], total["reach"], total["changed"]))


if __name__ == "__main__":
    main()
