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
             two spawn points (info_player_*) nearest SPAWN_DISTANCE apart, the pelvis 0.95 m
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

HERE = os.path.dirname(os.path.abspath(__file__))
PELVIS = 0.95                 # standing pelvis above the floor [m]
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
    magic, version = struct.unpack_from("<4si", data, 0)
    if magic != b"IBSP" or version not in (46, 47):
        raise RuntimeError("%s: not a Quake III BSP (magic %r, version %d)" % (entry["member"], magic, version))
    lumps = [struct.unpack_from("<ii", data, 8 + 8 * i) for i in range(17)]

    def lump(index):
        offset, length = lumps[index]
        if offset < 0 or length < 0 or offset + length > len(data):
            raise RuntimeError("lump %d out of range" % index)
        return data[offset:offset + length]

    entities = lump(0).decode("latin-1")
    textures = lump(1)
    shaders = [struct.unpack_from("<64sii", textures, 72 * i) for i in range(len(textures) // 72)]
    vertex_data = lump(10)
    vertices = [struct.unpack_from("<3f", vertex_data, 44 * i) for i in range(len(vertex_data) // 44)]
    meshverts_data = lump(11)
    meshverts = struct.unpack_from("<%di" % (len(meshverts_data) // 4), meshverts_data, 0)
    first_face, face_count = struct.unpack_from("<6f2i", lump(7), 0)[6:8]  # the world model
    faces = lump(13)
    SURF_SKY, SURF_NODRAW, CONTENTS_SOLID = 0x4, 0x80, 0x1
    triangles = []
    for f in range(first_face, first_face + face_count):
        texture, _, kind, vertex, _, meshvert, meshvert_count = struct.unpack_from("<7i", faces, 104 * f)
        if kind not in (1, 3):  # 2: Bezier patch, 4: billboard
            continue
        _, flags, contents = shaders[texture]
        if flags & (SURF_SKY | SURF_NODRAW) or not contents & CONTENTS_SOLID:
            continue
        for k in range(0, meshvert_count - 2, 3):
            triangles.append(tuple(vertex + meshverts[meshvert + k + j] for j in range(3)))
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

def png_rows(path):
    """8-bit grey, grey+alpha, RGB or RGBA PNG (non-interlaced) -> rows of first-channel values."""
    with open(path, "rb") as handle:
        data = handle.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise RuntimeError("%s: not a PNG" % path)
    at, idat, header = 8, b"", None
    while at < len(data):
        length, kind = struct.unpack_from(">I4s", data, at)
        body = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    width, height, depth, colour, _, _, interlace = header
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(colour)
    if depth != 8 or channels is None or interlace:
        raise RuntimeError("%s: unsupported PNG (depth %d, colour type %d)" % (path, depth, colour))
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            left = line[i - channels] if i >= channels else 0
            up, corner = previous[i], previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + left) & 255
            elif kind == 2:
                line[i] = (line[i] + up) & 255
            elif kind == 3:
                line[i] = (line[i] + (left + up) // 2) & 255
            elif kind == 4:
                p = left + up - corner
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - corner)
                line[i] = (line[i] + (left if pa <= pb and pa <= pc else up if pb <= pc else corner)) & 255
        rows.append([line[x * channels] for x in range(width)])
        previous = line
    return rows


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
    rows = png_rows(os.path.join(folder, "elev.png"))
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
