#!/usr/bin/env python3
"""The field of issue 10's figure: a 20 x 8 x 20 m building at 5 cm voxels, timed.

    python3 bench/field_building.py [--clamber build/tools/clamber] [--runs 3] [--voxel 0.05]
                                    [--keep DIR]

Writes a two-storey building (generated here, Python standard library only: outer walls with a
door and windows, a first floor with a stairwell, a straight stair of 20 risers, interior walls
with doorways on both floors, a roof) as OBJ into a scratch folder, then runs
`clamber field building.obj --voxel S --goal 15,4.95,15 -o field.vdb` --runs times under
/usr/bin/time -v and prints, per run and as medians: the grid's cells, the phases clamber
reports (voxelise, of which sdf; wavefront; the rest: reading the mesh and writing the .vdb),
the wall time, the CPU time and the peak resident memory. The machine's load average is printed
with them (a shared machine runs 2-4x slower when busy). Exit 1 when a run fails.
"""

import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile

SIZE_X, HEIGHT, SIZE_Z = 20.0, 8.0, 20.0
WALL, SLAB, STOREY = 0.2, 0.2, 4.0


def box(x0, x1, y0, y1, z0, z1):
    """Eight corners and twelve outward-wound triangles (0-based indices)."""
    corners = [(x1 if i & 1 else x0, y1 if i & 2 else y0, z1 if i & 4 else z0) for i in range(8)]
    faces = [(0, 2, 1), (1, 2, 3), (4, 5, 6), (5, 7, 6), (0, 1, 4), (1, 5, 4),
             (2, 6, 3), (3, 6, 7), (0, 4, 2), (2, 4, 6), (1, 3, 5), (3, 7, 5)]
    return corners, faces


def wall_with_openings(axis, at, lo, hi, y0, y1, openings):
    """A wall of thickness WALL at `axis` = at (its low face), running lo..hi along the other
    horizontal axis, from y0 to y1, cut by openings [(a0, a1, b0, b1)]: along-wall span a0..a1,
    heights b0..b1. Returns boxes (x0, x1, y0, y1, z0, z1)."""
    pieces = []
    cuts = sorted(openings)
    cursor = lo
    for a0, a1, b0, b1 in cuts:
        if a0 > cursor:
            pieces.append((cursor, a0, y0, y1))
        if b0 > y0:
            pieces.append((a0, a1, y0, b0))
        if b1 < y1:
            pieces.append((a0, a1, b1, y1))
        cursor = a1
    if cursor < hi:
        pieces.append((cursor, hi, y0, y1))
    boxes = []
    for a0, a1, b0, b1 in pieces:
        if axis == "x":
            boxes.append((at, at + WALL, b0, b1, a0, a1))
        else:
            boxes.append((a0, a1, b0, b1, at, at + WALL))
    return boxes


def building():
    boxes = [(0.0, SIZE_X, -SLAB, 0.0, 0.0, SIZE_Z)]  # ground slab
    windows = lambda y: [(3.0, 4.5, y + 0.9, y + 2.1), (8.0, 9.5, y + 0.9, y + 2.1),
                         (13.0, 14.5, y + 0.9, y + 2.1)]
    for floor_y in (0.0, STOREY):
        top = floor_y + STOREY - SLAB
        door = [(9.5, 10.5, floor_y, floor_y + 2.1)] if floor_y == 0.0 else []
        boxes += wall_with_openings("z", 0.0, 0.0, SIZE_X, floor_y, top, door + windows(floor_y)[:1] +
                                    windows(floor_y)[2:])
        boxes += wall_with_openings("z", SIZE_Z - WALL, 0.0, SIZE_X, floor_y, top, windows(floor_y))
        boxes += wall_with_openings("x", 0.0, WALL, SIZE_Z - WALL, floor_y, top, windows(floor_y))
        boxes += wall_with_openings("x", SIZE_X - WALL, WALL, SIZE_Z - WALL, floor_y, top, windows(floor_y))
        # Interior walls: x = 10 and z = 10, each with two doorways.
        boxes += wall_with_openings("x", 10.0, WALL, SIZE_Z - WALL, floor_y, top,
                                    [(4.0, 5.0, floor_y, floor_y + 2.1), (15.0, 16.0, floor_y, floor_y + 2.1)])
        boxes += wall_with_openings("z", 10.0, WALL, 10.0, floor_y, top, [(5.0, 6.0, floor_y, floor_y + 2.1)])
        boxes += wall_with_openings("z", 10.0, 10.0 + WALL, SIZE_X - WALL, floor_y, top,
                                    [(14.0, 15.0, floor_y, floor_y + 2.1)])
        # The slab above this storey (first floor, then the roof); the first floor has a
        # stairwell over x 1..6, z 1..2.5.
        y0, y1 = floor_y + STOREY - SLAB, floor_y + STOREY
        if floor_y == 0.0:
            boxes += [(0.0, SIZE_X, y0, y1, 2.5, SIZE_Z), (6.0, SIZE_X, y0, y1, 0.0, 2.5),
                      (0.0, 1.0, y0, y1, 0.0, 2.5), (1.0, 6.0, y0, y1, 0.0, 1.0)]
        else:
            boxes.append((0.0, SIZE_X, y0, y1, 0.0, SIZE_Z))
    # The stair: 20 risers of 0.2 m, treads 0.25 m, rising towards +x in the stairwell.
    for i in range(20):
        boxes.append((1.0 + 0.25 * i, 6.0, 0.0, 0.2 * (i + 1), 1.0, 2.5))
    return boxes


def obj_text(boxes):
    lines = ["# bench/field_building.py: a 20 x 8 x 20 m two-storey building (%d boxes)" % len(boxes)]
    base = 1
    for b in boxes:
        corners, faces = box(*b)
        lines += ["v %.4f %.4f %.4f" % c for c in corners]
        lines += ["f %d %d %d" % (f[0] + base, f[1] + base, f[2] + base) for f in faces]
        base += 8
    return "\n".join(lines) + "\n"


PHASES = re.compile(r"\((\d+)\), (\d+) occupied, (\d+) reached from the goal; voxelise ([\d.]+) s "
                    r"\(sdf ([\d.]+) s\), wavefront ([\d.]+) s, total ([\d.]+) s")


def run_once(clamber, mesh, voxel, out):
    command = ["/usr/bin/time", "-v", clamber, "field", mesh, "--voxel", str(voxel),
               "--goal", "15,4.95,15", "-o", out]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        sys.stderr.write(done.stdout + done.stderr)
        return None
    match = PHASES.search(done.stdout)
    rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", done.stderr)
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (?:(\d+):)?(\d+):([\d.]+)", done.stderr)
    user = re.search(r"User time \(seconds\): ([\d.]+)", done.stderr)
    system = re.search(r"System time \(seconds\): ([\d.]+)", done.stderr)
    if not (match and rss and wall and user and system):
        sys.stderr.write("unexpected output:\n" + done.stdout + done.stderr)
        return None
    hours = float(wall.group(1) or 0)
    return {
        "cells": int(match.group(1)), "occupied": int(match.group(2)), "reached": int(match.group(3)),
        "voxelise": float(match.group(4)), "sdf": float(match.group(5)), "wavefront": float(match.group(6)),
        "total": float(match.group(7)),
        "wall": hours * 3600 + float(wall.group(2)) * 60 + float(wall.group(3)),
        "cpu": float(user.group(1)) + float(system.group(1)),
        "rss_mib": int(rss.group(1)) / 1024.0,
        "vdb_mib": os.path.getsize(out) / 2**20,
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--clamber", default=os.path.join(os.path.dirname(__file__), "..", "build", "tools", "clamber"))
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--voxel", type=float, default=0.05)
    parser.add_argument("--keep", help="write building.obj and field.vdb here instead of a scratch folder")
    args = parser.parse_args()
    folder = args.keep or tempfile.mkdtemp(prefix="clamber_field_building_")
    os.makedirs(folder, exist_ok=True)
    mesh, out = os.path.join(folder, "building.obj"), os.path.join(folder, "field.vdb")
    boxes = building()
    with open(mesh, "w") as handle:
        handle.write(obj_text(boxes))
    print("building: %d boxes, %d triangles, %g x %g x %g m, voxel %g m" % (
        len(boxes), 12 * len(boxes), SIZE_X, HEIGHT, SIZE_Z, args.voxel))
    keys = ["voxelise", "sdf", "wavefront", "total", "wall", "cpu", "rss_mib", "vdb_mib"]
    print("run  cells        occupied   reached    " + "  ".join("%9s" % k for k in keys) + "  load")
    runs = []
    for r in range(args.runs):
        load = os.getloadavg()[0]
        result = run_once(args.clamber, mesh, args.voxel, out)
        if result is None:
            return 1
        runs.append(result)
        print("%-4d %-12d %-10d %-10d " % (r + 1, result["cells"], result["occupied"], result["reached"]) +
              "  ".join("%9.2f" % result[k] for k in keys) + "  %.1f" % load)
    print("median%s" % (" " * 35) + "  ".join("%9.2f" % statistics.median(x[k] for x in runs) for k in keys))
    if not args.keep:
        for path in (mesh, out):
            os.remove(path)
        os.rmdir(folder)
    return 0


if __name__ == "__main__":
    sys.exit(main())
