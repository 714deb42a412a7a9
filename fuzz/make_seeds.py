#!/usr/bin/env python3
"""Seed corpora for the fuzz targets, made from the bundled files (docs/reliability.md).

usage: fuzz/make_seeds.py OUTDIR
Writes OUTDIR/<target>/<seed files>: the small bundled OBJ meshes as they are and converted to
OFF, PLY (ASCII and binary) and STL (ASCII and binary); the bundled scene files; their grasp
lists; fuzz/seeds/*.json motions; a few command-line numbers. Deterministic.
"""
import json
import pathlib
import struct
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
MESHES = [ROOT / "tests/data/mesh/box_quads.obj", ROOT / "meshes/wall2d/wall.obj", ROOT / "meshes/hill2d/hill.obj",
          ROOT / "meshes/climbwall2d/climbwall.obj"]


def read_obj(path):
    vertices, faces = [], []
    for line in path.read_text().splitlines():
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "v":
            vertices.append(tuple(float(x) for x in parts[1:4]))
        elif parts[0] == "f":
            faces.append([int(p.split("/")[0]) - 1 for p in parts[1:]])
    return vertices, faces


def triangles(faces):
    return [(f[0], f[i], f[i + 1]) for f in faces for i in range(1, len(f) - 1)]


def off(v, f):
    return "OFF\n%d %d 0\n" % (len(v), len(f)) + "".join("%g %g %g\n" % p for p in v) + \
        "".join("%d %s\n" % (len(x), " ".join(map(str, x))) for x in f)


def ply_header(fmt, v, f):
    return ("ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
            "element face %d\nproperty list uchar int vertex_indices\nend_header\n" % (fmt, len(v), len(f)))


def ply_ascii(v, f):
    return ply_header("ascii", v, f) + "".join("%g %g %g\n" % p for p in v) + \
        "".join("%d %s\n" % (len(x), " ".join(map(str, x))) for x in f)


def ply_binary(v, f):
    body = b"".join(struct.pack("<3f", *p) for p in v)
    body += b"".join(struct.pack("<B%di" % len(x), len(x), *x) for x in f)
    return ply_header("binary_little_endian", v, f).encode() + body


def stl_ascii(v, t):
    out = "solid seed\n"
    for a, b, c in t:
        out += " facet normal 0 0 0\n  outer loop\n" + "".join("   vertex %g %g %g\n" % v[i] for i in (a, b, c))
        out += "  endloop\n endfacet\n"
    return out + "endsolid seed\n"


def stl_binary(v, t):
    data = b"seed".ljust(80, b" ") + struct.pack("<I", len(t))
    for tri in t:
        data += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *v[i]) for i in tri) + b"\0\0"
    return data


def main():
    out = pathlib.Path(sys.argv[1])
    def put(target, name, content):
        folder = out / target
        folder.mkdir(parents=True, exist_ok=True)
        (folder / name).write_bytes(content if isinstance(content, bytes) else content.encode())

    for mesh in MESHES:
        v, f = read_obj(mesh)
        t = triangles(f)
        name = mesh.stem
        put("fuzz_obj", name + ".obj", mesh.read_bytes())
        put("fuzz_off", name + ".off", off(v, f))
        put("fuzz_ply_ascii", name + ".ply", ply_ascii(v, f))
        put("fuzz_ply_binary", name + ".ply", ply_binary(v, f))
        put("fuzz_stl_ascii", name + ".stl", stl_ascii(v, t))
        put("fuzz_stl_binary", name + ".stl", stl_binary(v, t))
    for data in (ROOT / "tests/data/mesh").iterdir():
        put("fuzz_" + data.suffix[1:], data.name, data.read_bytes())
    for scene in sorted(ROOT.glob("meshes/*/scene*.json")):
        label = scene.parent.name + "-" + scene.name
        put("fuzz_scene", label, scene.read_bytes())
        grasps = json.loads(scene.read_text()).get("grasps")
        put("fuzz_grasp_list", label, json.dumps(grasps))
    for motion in sorted((ROOT / "fuzz/seeds").glob("motion*.json")):
        put("fuzz_motion", motion.name, motion.read_bytes())
    numbers = {"seed": ["\x00" + s for s in ("1", "0", "18446744073709551615")],
               "time": ["\x01" + s for s in ("60", "0.5", "1e6")],
               "vector": ["\x02" + s for s in ("0,0.5,0", "1e3,-2,3.25")],
               "scale": ["\x03" + s for s in ("1 y", "0.01 z", "2 +Z")]}
    for kind, texts in numbers.items():
        for i, text in enumerate(texts):
            put("fuzz_cli_numbers", "%s-%d" % (kind, i), text)


if __name__ == "__main__":
    main()
