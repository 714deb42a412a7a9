#!/usr/bin/env python3
"""Fetch and convert the 3D corpus: real meshes from Debian packages, each as a clamber 3D scene.

    python3 bench/corpus3d/fetch.py [--cache DIR] [--out DIR]

For each entry of CORPUS: `apt-get download` the package into the cache (outside git; default
~/.cache/clamber/corpus3d), `dpkg-deb -x` it, convert the mesh to OBJ (Python standard library
only) and write DIR/<name>/{mesh.obj, scene.json} (default bench/corpus3d/out, git-ignored).
Nothing here is committed but this script: the meshes stay the packages' own.

Converters:
  q3bsp      a Quake III map (.bsp inside a .pk3 zip): the world model's polygon and mesh faces
             (Bezier patches and sky/nodraw/non-solid surfaces left out); start and goal are the
             two spawn points (info_player_*) nearest SPAWN_DISTANCE apart, the pelvis 0.90 m
             above each spawn's floor; the map cut to the box around them (CROP_MARGIN).
  etr_elev   an Extreme Tux Racer course: its elevation PNG (elev.png) and course.dim, the
             game's height rule (grey level x scale, minus the course's downhill slope), a
             window of it as a terrain of triangles; start and goal across the window.
A download or conversion that fails is reported by name and skipped; the exit code is 1 when
any entry failed, 0 otherwise.
"""

import argparse
import glob
import json
import math
import os
import struct
import subprocess
import sys
import zipfile
import zlib

# The 2D corpus's readers: one Quake III BSP reader and one PNG reader for both corpora.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "corpus"))
import pngread  # noqa: E402
import q3bsp as q3bsp_reader  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
PELVIS = 0.90                 # standing pelvis above the floor [m] (the humanoid's leg reaches 0.93 m)
Q3_UNITS_PER_METRE = 32.0     # a Quake III player is 56 units tall: 1.75 m
Q3_SPAWN_ABOVE_FLOOR = 24.0   # a spawn origin sits 24 units above the floor (player bbox)
SPAWN_DISTANCE = 15.0         # q3bsp: start and goal are the two spawns closest to this far apart [m]
CROP_MARGIN = (8.0, 4.0)      # q3bsp: the map is cut to the start-goal box plus this much
                              # horizontally and vertically [m], so the field stays small

CORPUS = [
    {"name": "oacmpdm1-interior", "kind": "building interior", "package": "openarena-oacmp1",
     "converter": "q3bsp", "pk3": "usr/share/games/openarena/baseoa/z_oacmp-volume1-v3.pk3",
     "member": "maps/oacmpdm1.bsp"},
    {"name": "oacmpctf1-level", "kind": "game level", "package": "openarena-oacmp1",
     "converter": "q3bsp", "pk3": "usr/share/games/openarena/baseoa/z_oacmp-volume1-v3.pk3",
     "member": "maps/oacmpctf1.bsp"},
    {"name": "etr-twists-terrain", "kind": "terrain", "package": "extremetuxracer-data",
     "converter": "etr_elev", "course": "usr/share/games/etr/courses/extras/twists",
     "window": (80, 900, 40, 40)},   # first column, first row, columns, rows (1 px = 1 cell)
]


def fetch(package, cache):
    """The package's files, extracted under cache/<package>/ (downloaded once)."""
    root = os.path.join(cache, package)
    if os.path.isdir(root):
        return root
    os.makedirs(cache, exist_ok=True)
    before = set(glob.glob(os.path.join(cache, package + "_*.deb")))
    if not before:
        subprocess.run(["apt-get", "download", package], cwd=cache, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    debs = sorted(glob.glob(os.path.join(cache, package + "_*.deb")))
    if not debs:
        raise RuntimeError("apt-get download left no .deb")
    subprocess.run(["dpkg-deb", "-x", debs[-1], root + ".part"], check=True)
    os.rename(root + ".part", root)
    return root


# ---------------------------------------------------------------------------- Quake III BSP

def q3bsp(entry, root):
    with zipfile.ZipFile(os.path.join(root, entry["pk3"])) as pk3:
        data = pk3.read(entry["member"])
    vertices, triangles = q3bsp_reader.read_bsp(data)
    entities_offset, entities_length = struct.unpack_from("<ii", data, 8)
    entities = data[entities_offset:entities_offset + entities_length].decode("latin-1")
    spawns = []
    for block in entities.split("}"):
        fields = dict(part.split('" "', 1) for part in
                      (line.strip().strip('"') for line in block.splitlines()) if '" "' in part)
        if fields.get("classname", "").startswith("info_player_") and "origin" in fields:
            spawns.append(tuple(float(c) for c in fields["origin"].split()))
    if len(spawns) < 2:
        raise RuntimeError("fewer than two spawn points")
    scale = 1.0 / Q3_UNITS_PER_METRE

    def root_of(spawn):  # the pelvis above the spawn's floor: scene coordinates (metres, +z up)
        return [spawn[0] * scale, spawn[1] * scale, (spawn[2] - Q3_SPAWN_ABOVE_FLOOR) * scale + PELVIS]
    roots = [root_of(spawn) for spawn in spawns]
    start, goal = min(((a, b) for a in roots for b in roots if a is not b),
                      key=lambda pair: abs(math.dist(pair[0], pair[1]) - SPAWN_DISTANCE))
    # Keep the triangles with a vertex in the box around start and goal (+z up, metres).
    lower = [min(start[k], goal[k]) - CROP_MARGIN[k == 2] for k in range(3)]
    upper = [max(start[k], goal[k]) + CROP_MARGIN[k == 2] for k in range(3)]

    def inside(v):
        return all(lower[k] <= v[k] * scale <= upper[k] for k in range(3))
    triangles = [t for t in triangles if any(inside(vertices[i]) for i in t)]
    # The mesh stays in Quake units; the scene's scale turns them into metres.
    return vertices, triangles, {"up": "+z", "scale": scale, "start": start, "goal": goal}


# ---------------------------------------------------------------------------- ETR terrain

def etr_elev(entry, root):
    folder = os.path.join(root, entry["course"])
    dim = open(os.path.join(folder, "course.dim"), encoding="latin-1").read()
    values = {}
    for part in dim.replace("*", "").split("["):
        if "]" in part:
            key, value = part.split("]", 1)
            values[key.strip()] = value.strip().split()[0] if value.strip() else ""
    width, length = float(values["width"]), float(values["length"])
    angle, scale = math.radians(float(values["angle"])), float(values["scale"])
    with open(os.path.join(folder, "elev.png"), "rb") as handle:
        _, _, rows = pngread.read_grey(handle.read())
    nx, ny = len(rows[0]), len(rows)
    x0, y0, columns, count = entry["window"]
    dx, dy = width / (nx - 1), length / (ny - 1)

    def height(i, j):  # ETR: grey level times scale, minus the course's slope downhill
        return rows[j][i] / 255.0 * scale - j * dy * math.tan(angle)
    vertices, index = [], {}
    for j in range(y0, y0 + count + 1):
        for i in range(x0, x0 + columns + 1):
            index[(i, j)] = len(vertices)
            vertices.append(((i - x0) * dx, height(i, j), (j - y0) * dy))
    triangles = []
    for j in range(y0, y0 + count):
        for i in range(x0, x0 + columns):
            a, b, c, d = index[(i, j)], index[(i + 1, j)], index[(i + 1, j + 1)], index[(i, j + 1)]
            triangles += [(a, c, b), (a, d, c)]  # wound so the normals point up (+y)
    middle = x0 + columns // 2
    start = list(vertices[index[(middle, y0 + 3)]])
    goal = list(vertices[index[(middle, y0 + count - 3)]])
    start[1] += PELVIS
    goal[1] += PELVIS
    return vertices, triangles, {"up": "+y", "scale": 1.0, "start": start, "goal": goal}


# ----------------------------------------------------------------------------

def write_obj(path, title, vertices, triangles):
    """Only the vertices the triangles use, renumbered; written to a temporary name first."""
    used = sorted({i for t in triangles for i in t})
    number = {old: new for new, old in enumerate(used)}
    vertices = [vertices[i] for i in used]
    triangles = [tuple(number[i] for i in t) for t in triangles]
    with open(path + ".part", "w") as out:
        out.write("# %s\n# converted by bench/corpus3d/fetch.py\n" % title)
        for v in vertices:
            out.write("v %.6g %.6g %.6g\n" % v)
        for t in triangles:
            out.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))
    os.replace(path + ".part", path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cache", default=os.path.join(os.path.expanduser("~"), ".cache", "clamber", "corpus3d"))
    parser.add_argument("--out", default=os.path.join(HERE, "out"))
    args = parser.parse_args()
    failed = []
    for entry in CORPUS:
        try:
            root = fetch(entry["package"], args.cache)
            vertices, triangles, frame = {"q3bsp": q3bsp, "etr_elev": etr_elev}[entry["converter"]](entry, root)
            if not triangles:
                raise RuntimeError("no triangles")
            folder = os.path.join(args.out, entry["name"])
            os.makedirs(folder, exist_ok=True)
            write_obj(os.path.join(folder, "mesh.obj"), "%s from Debian package %s" % (entry["name"], entry["package"]),
                      vertices, triangles)
            scene = {"format": "clamber.scene/1", "space": "3d",
                     "environment": {"mesh": "mesh.obj", "up": frame["up"], "scale": frame["scale"]},
                     "character": "humanoid",
                     "start": {"root": [round(c, 4) for c in frame["start"]], "mode": "walk"},
                     "goal": {"root": [round(c, 4) for c in frame["goal"]], "tolerance": 0.3},
                     "grasps": "auto", "planner": {"seed": 1, "time_limit_s": 120, "voxel": 0.1}}
            with open(os.path.join(folder, "scene.json"), "w") as out:
                json.dump(scene, out, indent=2)
                out.write("\n")
            print("%-20s %-17s %7d triangles  (%s)" % (entry["name"], entry["kind"], len(triangles), entry["package"]))
        except (OSError, RuntimeError, KeyError, ValueError, IndexError, struct.error, zipfile.BadZipFile,
                zlib.error, subprocess.CalledProcessError) as error:
            print("FAILED %s (%s): %s" % (entry["name"], entry["package"], error), file=sys.stderr)
            failed.append(entry["name"])
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
