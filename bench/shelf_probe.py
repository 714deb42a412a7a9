#!/usr/bin/env python3
"""Probe scenes for the third fresh set's failing buildings (docs/corpus.md, "Session 14
(branch buildings3)"): made 2D scenes that vary one measure of h3-oa-ledge-0.8/-1.2 and
h3-oa-drop-1.6 at a time, planned with a binary over a few seeds.

  shelf-D   a 1.22 m top D m deep with a 4 m wall standing at its back (h3-oa-ledge-1.2:
            D = 0.8), the goal 0.9 m above the top 0.2 m in from its edge; D = 5 has no wall
  drop-*    a 1.63 m drop (h3-oa-drop-1.6): flat top (wide, or 0.58 m against a wall), or a
            top sloping 35 degrees down over 0.58 m to the edge (h3-oa-drop-1.6's, the walker
            starting on the flat beyond it)

Solids come from tools/make_scenes.py (closed convex prisms, 2D scenes in the plane z = 0).
    [CLAMBER=build/tools/clamber] bench/shelf_probe.py OUTDIR [SEEDS] [TIME_LIMIT]
prints one line per scene and seed: exit code, plan_seconds, frames, modes.
"""
import json
import os
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
sys.path.insert(0, os.path.join(root, "tools"))
import make_scenes as ms  # noqa: E402

clamber = os.environ.get("CLAMBER", os.path.join(root, "build", "tools", "clamber"))


def probes():
    out = []
    for depth in (0.8, 1.0, 1.2, 1.4, 1.6, 5.0):
        solids = [ms.box2d("ground", -1.0, 7.0, -0.5, 0.0), ms.box2d("shelf", 2.0, 2.0 + depth, 0.0, 1.22)]
        if depth < 5.0:
            solids.append(ms.box2d("wall", 2.0 + depth, 3.0 + depth, 0.0, 4.0))
        out.append(ms.walk_scene("shelf-%.1f" % depth, "m.obj", "shelf %.1f m deep" % depth, solids, (0.3, 0.0), (2.2, 1.22)))
    h = 1.63
    tops = {
        "drop-flat": ([(-3.0, 0.0), (2.0, 0.0), (2.0, h), (-3.0, h)], (1.4, h), False),
        "drop-flat-narrow-wall": ([(1.42, 0.0), (2.0, 0.0), (2.0, h), (1.42, h)], (1.75, h), True),
        "drop-slope35": ([(-3.0, 0.0), (2.0, 0.0), (2.0, h), (1.42, h + 0.40), (-3.0, h + 0.40)], (1.2, h + 0.40), False),
    }
    for name, (polygon, start, wall) in tops.items():
        solids = [ms.box2d("ground", -4.0, 9.0, -0.5, 0.0), ms.Prism("top", polygon)]
        if wall:
            solids.append(ms.box2d("wall", 0.4, 1.42, 0.0, 5.0))
        out.append(ms.walk_scene(name, "m.obj", name, solids, start, (8.0, 0.0)))
    return out


def main():
    if len(sys.argv) < 2:
        print(__doc__.strip().splitlines()[-2].strip(), file=sys.stderr)
        return 2
    outdir = sys.argv[1]
    seeds = int(sys.argv[2]) if len(sys.argv) > 2 else 2
    limit = sys.argv[3] if len(sys.argv) > 3 else "40"
    for scene in probes():
        folder = os.path.join(outdir, scene["dir"])
        os.makedirs(folder, exist_ok=True)
        with open(os.path.join(folder, "m.obj"), "w") as f:
            f.write(ms.obj_text(scene["title"], scene["solids"], False))
        with open(os.path.join(folder, "scene.json"), "w") as f:
            f.write(ms.scene_text(scene["space"], scene["mesh"], scene["character"], scene["start"], scene["goal"],
                                  scene["grasps"], scene["voxel"]))
        for seed in range(1, seeds + 1):
            run = os.path.join(folder, "seed%d" % seed)
            code = subprocess.run([clamber, "plan", os.path.join(folder, "scene.json"), "-o", run, "--seed", str(seed),
                                   "--time-limit", limit, "--no-viewer", "--quiet"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
            report = {}
            if os.path.exists(os.path.join(run, "report.json")):
                with open(os.path.join(run, "report.json")) as f:
                    report = json.load(f)
            print("%-22s seed %d exit %d %6.2f s %5d frames %s" % (
                scene["dir"], seed, code, report.get("plan_seconds", 0.0), report.get("frames", 0),
                ",".join(report.get("modes_used", []))), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
