#!/usr/bin/env python3
"""Builds clamber's 3D real-mesh corpus: 3D scenes over meshes shipped in Debian packages.

    bench/corpus3d/make_corpus3d.py [--cache DIR] [--only NAME,...]

The packages, their download (`apt-get download`, `dpkg-deb -x`, nothing installed) and the
mesh converters are the 2D corpus's (bench/corpus/make_corpus.py: Quake III levels through
q3bsp.py in metres, +Z up; Extreme Tux Racer elevation maps), and so is the cache (CACHE is
$CLAMBER_CORPUS_CACHE or ~/.cache/clamber-corpus, outside git). Per scene of SCENES below
this writes CACHE/scenes3d/NAME/{scene.json,mesh.obj} ("space": "3d", "character":
"humanoid", "grasps": "auto") and CACHE/scenes3d/index.tsv (name, kind, triangles, measured).

Start and goal are given as plan positions (x, y) with a height cap; the script puts each on
the highest floor under the cap there with standing headroom (FLOOR_HEADROOM_M), the pelvis
PELVIS_M above it. A level is cut to the box around start and goal plus CROP_MARGIN_M, its
triangles clipped to the box (so a large floor face does not stretch the field's bounds). An
ETR window becomes a terrain patch of triangles. The same packages give byte-identical files.
A package, mesh or scene that fails is reported by name (`make_corpus3d: skipped NAME: ...`)
and skipped; the others are written; the exit status is then 1.
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "corpus"))
import make_corpus as corpus  # noqa: E402  (fetch, converters, CorpusError, write_obj)

PELVIS_M = 0.90            # the standing pelvis above the floor (the humanoid's legs reach 0.93 m)
FLOOR_HEADROOM_M = 1.9     # a floor for an end has this much free height above it
CROP_MARGIN_M = (4.0, 3.0)  # levels: kept around the start-goal box, horizontally and vertically

# kind: what the scene stands for (issue 10: a building interior, a game level with stairs, a
# terrain). source: ("openarena", level) with start/goal (x, y, highest floor to accept), or
# ("etr", course, first column, first row, columns, rows) with start/goal as (column, row)
# offsets into the window. Windows were picked by looking at the levels' floors and the
# courses' slopes (docs/corpus3d.md says how).
SCENES = [
    {"name": "oa3d-interior", "kind": "building interior: rooms and a corridor with turns",
     "source": ("openarena", "aggressor"), "start": (11.81, -1.5, 3.4), "goal": (-3.5, 11.93, 3.4)},
    {"name": "oa3d-stairs", "kind": "game level: a walk up 3 stairs of 0.2 m",
     "source": ("openarena", "czest1dm"), "start": (-31.5, 30.12, -1.5), "goal": (-31.5, 24.12, -0.9)},
    # OpenArena's usual stairs: the 2D corpus's oa-stairs-up and oa-stairs-down windows (aggressor,
    # the section at x = -3.5), here whole.
    {"name": "oa3d-risers-up", "kind": "game level: a flight of 6 risers of 0.41 m up",
     "source": ("openarena", "aggressor"), "start": (-3.5, 18.33, 1.0), "goal": (-3.5, 11.93, 3.4)},
    {"name": "oa3d-risers-down", "kind": "game level: a flight of 6 risers of 0.41 m down",
     "source": ("openarena", "aggressor"), "start": (-3.5, 11.93, 3.4), "goal": (-3.5, 18.33, 1.0)},
    {"name": "etr3d-slope-25-up", "kind": "terrain patch, 25 deg up the fall line",
     "source": ("etr", "twists", 80, 900, 12, 16), "start": (6, 14), "goal": (6, 2)},
    {"name": "etr3d-terrain", "kind": "terrain patch, slopes to 12 deg",
     "source": ("etr", "el_reto", 62, 536, 8, 12), "start": (2, 2), "goal": (6, 10)},
    {"name": "etr3d-slope-25-down", "kind": "terrain patch, 25 deg down the fall line",
     "source": ("etr", "twists", 80, 900, 12, 16), "start": (6, 2), "goal": (6, 14)},
    # issue 11's real rock: the 2D corpus's rock-1.5 (CGAL's blobby, rounded all over) whole,
    # to scramble and mantle onto, the goal standing on its top.
    {"name": "rock3d-top-1.5", "kind": "real rock 1.5 m high, rounded rim: climb onto its top",
     "source": ("cgal", "blobby.off", 1.5), "start": (-3.5, 0.0, 0.5), "goal": (0.4, -0.1, 2.0)},
    # Session 11's fresh set (issues 9/11): scenes no 3D rule was tuned on, to measure how
    # general the 3D planner is. The windows are the 2D corpus's sections (bench/corpus/
    # make_corpus.py, found by find_windows.py) taken whole in 3D, the ends on the floors the
    # 2D scenes stand on, and a second CGAL rock of another shape. Two starts were moved after
    # the first try (docs/corpus3d.md): oa3d-rise-0.65's (32.48 -> 33.23: 6 cm from a 0.3 m
    # block, the standing humanoid collided) and oa3d-ledge-1.4's (28.98 -> 29.98: on a 22 deg
    # slope 0.2 m from the rim's foot, no standing place with both feet down).
    {"name": "oa3d-rise-0.2", "kind": "fresh: a single step-up of 0.2 m", "fresh": True,
     "source": ("openarena", "ps37ctf2"), "start": (-25.5, 15.53, 0.1), "goal": (-25.5, 21.53, 0.3)},
    {"name": "oa3d-rise-0.65", "kind": "fresh: a rise of 0.65 m to climb onto", "fresh": True,
     "source": ("openarena", "oa_shouse"), "start": (-11.5, 33.23, 7.6), "goal": (-11.5, 26.48, 8.2)},
    {"name": "oa3d-ledge-0.8", "kind": "fresh: a ledge of 0.81 m to climb onto", "fresh": True,
     "source": ("openarena", "czest1dm"), "start": (-1.5, 18.12, -2.4), "goal": (-1.5, 12.12, -1.6)},
    {"name": "oa3d-ledge-1.4", "kind": "fresh: a ledge of 1.4-1.5 m over a 22 deg slope, its rim 45 deg to the way", "fresh": True,
     "source": ("openarena", "oa_shouse"), "start": (-15.5, 29.98, 6.8), "goal": (-15.5, 22.98, 8.2)},
    {"name": "oa3d-drop-1.6", "kind": "fresh: a drop of 1.63 m, interior", "fresh": True,
     "source": ("openarena", "czest1dm"), "start": (-27.5, 21.12, 0.05), "goal": (-27.5, 27.12, -1.6)},
    {"name": "oa3d-drop-2.0", "kind": "fresh: a drop of 1.98 m", "fresh": True,
     "source": ("openarena", "oa_shouse"), "start": (-17.5, 20.98, 8.2), "goal": (-17.5, 26.98, 6.3)},
    {"name": "oa3d-low-ceiling", "kind": "fresh: the 2D section's 1.42 m ceiling, a pillar's foot in 3D (walked round)", "fresh": True,
     "source": ("openarena", "czest1dm"), "start": (-9.81, 35.5, -2.4), "goal": (-3.81, 35.5, -2.4)},
    {"name": "oa3d-gap", "kind": "fresh: the 2D section's floor gap, a narrow hole in 3D (walked beside)", "fresh": True,
     "source": ("openarena", "oa_shouse"), "start": (2.5, -47.52, 15.5), "goal": (2.5, -42.0, 15.5)},
    {"name": "rock3d-top-1.2", "kind": "fresh: another rock (CGAL's ellipsoid, 1.2 m): onto its top", "fresh": True,
     "source": ("cgal", "ellipe0.003.off", 1.2), "start": (-3.5, 0.0, 0.5), "goal": (0.0, 0.0, 2.0)},
]


# --- geometry -------------------------------------------------------------------------------

def floor_below(vertices, triangles, x, y, cap):
    """The highest surface height at plan point (x, y), at most `cap`, with FLOOR_HEADROOM_M
    free above it (+Z up; either winding: the levels' faces are one-sided); None if none."""
    heights = []
    for t in triangles:
        (ax, ay, az), (bx, by, bz), (cx, cy, cz) = (vertices[i] for i in t)
        area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
        if abs(area) < 1e-12:
            continue  # vertical in plan
        u = ((bx - x) * (cy - y) - (by - y) * (cx - x)) / area
        v = ((cx - x) * (ay - y) - (cy - y) * (ax - x)) / area
        if min(u, v, 1.0 - u - v) >= 0.0:
            heights.append(u * az + v * bz + (1.0 - u - v) * cz)
    heights.sort()
    for k in range(len(heights) - 1, -1, -1):
        above = heights[k + 1] if k + 1 < len(heights) else math.inf
        if heights[k] <= cap and above - heights[k] >= FLOOR_HEADROOM_M:
            return heights[k]
    return None


def clip_to_box(vertices, triangles, lower, upper):
    """The triangles cut to the axis-aligned box (Sutherland-Hodgman on its six planes, each
    polygon left fanned into triangles): new (vertices, triangles)."""
    out_vertices, out_triangles, index = [], [], {}

    def vertex(p):
        key = tuple(round(c, 5) for c in p)
        if key not in index:
            index[key] = len(out_vertices)
            out_vertices.append(key)
        return index[key]
    for t in triangles:
        polygon = [vertices[i] for i in t]
        if all(lower[k] <= p[k] <= upper[k] for p in polygon for k in range(3)):
            out_triangles.append(tuple(vertex(p) for p in polygon))
            continue
        for axis in range(3):
            for bound, sense in ((lower[axis], 1.0), (upper[axis], -1.0)):
                clipped = []
                for a, b in zip(polygon, polygon[1:] + polygon[:1]):
                    da, db = sense * (a[axis] - bound), sense * (b[axis] - bound)
                    if da >= 0.0:
                        clipped.append(a)
                    if (da >= 0.0) != (db >= 0.0):
                        s = da / (da - db)
                        clipped.append(tuple(a[k] + s * (b[k] - a[k]) for k in range(3)))
                polygon = clipped
                if len(polygon) < 3:
                    break
            if len(polygon) < 3:
                break
        if len(polygon) >= 3:
            ids = [vertex(p) for p in polygon]
            out_triangles += [(ids[0], ids[i], ids[i + 1]) for i in range(1, len(ids) - 1)
                              if len({ids[0], ids[i], ids[i + 1]}) == 3]
    return out_vertices, out_triangles


def max_slope_deg(vertices, triangles):
    """The steepest face that is not a wall (below 60 degrees), in degrees."""
    steepest = 0.0
    for t in triangles:
        a, b, c = (vertices[i] for i in t)
        u = [b[k] - a[k] for k in range(3)]
        w = [c[k] - a[k] for k in range(3)]
        n = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
        length = math.sqrt(sum(x * x for x in n))
        if length > 1e-12:
            slope = math.degrees(math.acos(min(1.0, abs(n[2]) / length)))
            if slope < 60.0:
                steepest = max(steepest, slope)
    return steepest


# --- scenes ---------------------------------------------------------------------------------

def ends_on_floors(spec, vertices, triangles):
    """The start and goal of `spec`, each (x, y, cap), put on the highest floor under its cap."""
    ends = []
    for label in ("start", "goal"):
        x, y, cap = spec[label]
        floor = floor_below(vertices, triangles, x, y, cap)
        if floor is None:
            raise corpus.CorpusError("scene %s: no floor with %.1f m headroom under the %s (%.2f, %.2f) below %.2f m"
                                     % (spec["name"], FLOOR_HEADROOM_M, label, x, y, cap))
        ends.append((x, y, floor))
    return ends


def level_scene(spec, cache, meshes):
    level = spec["source"][1]
    if level not in meshes:
        meshes[level] = corpus.openarena_level(cache, level)
    vertices, triangles = meshes[level]
    ends = ends_on_floors(spec, vertices, triangles)
    margin_h, margin_v = CROP_MARGIN_M
    lower = [min(e[k] for e in ends) - (margin_v if k == 2 else margin_h) for k in range(3)]
    upper = [max(e[k] for e in ends) + (margin_v if k == 2 else margin_h) for k in range(3)]
    upper[2] = max(upper[2], max(e[2] for e in ends) + FLOOR_HEADROOM_M + 1.5)
    vertices, triangles = clip_to_box(vertices, triangles, lower, upper)
    return vertices, triangles, ends


def terrain_scene(spec, cache, meshes):
    _, course, first_column, first_row, columns, rows = spec["source"]
    nx, ny, image, dx, dy, scale, tilt = corpus.etr_course(cache, course)
    if first_column + columns >= nx or first_row + rows >= ny:
        raise corpus.CorpusError("scene %s: window outside the course (%d x %d samples)" % (spec["name"], nx, ny))

    def point(c, r):  # metres, +Z up, the window's first sample at the origin; rows run down the fall line
        height = scale * (image[first_row + r][first_column + c] - 127) / 255.0 - r * dy * tilt
        return (c * dx, -r * dy, height)
    vertices = [point(c, r) for r in range(rows + 1) for c in range(columns + 1)]
    triangles = []
    for r in range(rows):
        for c in range(columns):
            a, b = r * (columns + 1) + c, r * (columns + 1) + c + 1
            d, e = a + columns + 1, b + columns + 1
            triangles += [(a, e, b), (a, d, e)]  # wound so the normals point up (+Z)
    ends = [point(*spec[label]) for label in ("start", "goal")]
    return vertices, triangles, ends


def rock_scene(spec, cache, meshes):
    _, member, height = spec["source"]
    vertices, triangles = corpus.cgal_rock(cache, member, height)
    return vertices, triangles, ends_on_floors(spec, vertices, triangles)


def build_scene(spec, cache, meshes):
    make = {"openarena": level_scene, "etr": terrain_scene, "cgal": rock_scene}[spec["source"][0]]
    vertices, triangles, ends = make(spec, cache, meshes)
    if not triangles:
        raise corpus.CorpusError("scene %s: no triangles left" % spec["name"])
    folder = os.path.join(cache, "scenes3d", spec["name"])
    os.makedirs(folder, exist_ok=True)
    corpus.write_obj(os.path.join(folder, "mesh.obj"), vertices, triangles)
    scene = {
        "format": "clamber.scene/1",
        "space": "3d",
        "environment": {"mesh": "mesh.obj", "up": "+z", "scale": 1.0},
        "character": "humanoid",
        "start": {"root": [round(ends[0][0], 4), round(ends[0][1], 4), round(ends[0][2] + PELVIS_M, 4)], "mode": "walk"},
        "goal": {"root": [round(ends[1][0], 4), round(ends[1][1], 4), round(ends[1][2] + PELVIS_M, 4)], "tolerance": 0.3},
        "grasps": "auto",
        "planner": {"seed": 1, "time_limit_s": 120, "voxel": 0.1},
    }
    with open(os.path.join(folder, "scene.json.tmp"), "w") as f:
        json.dump(scene, f, indent=1)
        f.write("\n")
    os.replace(os.path.join(folder, "scene.json.tmp"), os.path.join(folder, "scene.json"))
    features = {"triangles": len(triangles), "walk_m": round(math.dist(ends[0][:2], ends[1][:2]), 2),
                "climb_m": round(ends[1][2] - ends[0][2], 2), "max_slope_deg": round(max_slope_deg(vertices, triangles), 1)}
    return features


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cache", default=corpus.cache_dir(), help="download and output folder (outside git)")
    parser.add_argument("--only", default="", help="comma-separated scene names")
    args = parser.parse_args()
    only = {n for n in args.only.split(",") if n}
    os.makedirs(os.path.join(args.cache, "scenes3d"), exist_ok=True)
    os.makedirs(os.path.join(args.cache, "unpacked"), exist_ok=True)  # make_corpus.fetch unpacks below it
    meshes, failures, rows = {}, [], []
    for spec in SCENES:
        if only and spec["name"] not in only:
            continue
        try:
            features = build_scene(spec, args.cache, meshes)
        except corpus.CorpusError as e:
            failures.append(spec["name"])
            print("make_corpus3d: skipped %s: %s" % (spec["name"], e), file=sys.stderr)
            continue
        rows.append("%s\t%s\t%d\t%s" % (spec["name"], spec["kind"], features["triangles"], json.dumps(features, sort_keys=True)))
        print("%-16s %s" % (spec["name"], json.dumps(features, sort_keys=True)))
    with open(os.path.join(args.cache, "scenes3d", "index.tsv"), "w") as f:
        f.write("name\tcovers\ttriangles\tmeasured\n" + "".join(r + "\n" for r in rows))
    print("make_corpus3d: %d scenes written to %s, %d skipped%s"
          % (len(rows), os.path.join(args.cache, "scenes3d"), len(failures),
             (": " + ", ".join(failures)) if failures else ""))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
