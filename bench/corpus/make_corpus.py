#!/usr/bin/env python3
"""Builds clamber's real-mesh corpus: 2D scenes cut from meshes shipped in Debian packages.

    bench/corpus/make_corpus.py [--cache DIR] [--only NAME,...]

Fetches the packages with `apt-get download` (nothing is installed; each .deb is unpacked with
`dpkg-deb -x` into the cache), converts the meshes (Quake 3 levels through q3bsp.py, Extreme
Tux Racer elevation maps into terrain strips, CGAL's sample meshes scaled into rocks on a
ground plane) and writes one folder per scene, CACHE/scenes/NAME/{scene.json,mesh.obj}, plus
CACHE/scenes/index.tsv (name, what it covers, measured features). The same packages give the
same files: no randomness, sorted output, fixed number formatting.

The table SCENES below is the corpus: per scene the source mesh, the slice plane, and start and
goal as positions along the plane; the script puts them on the ground (the pelvis PELVIS_M above
the floor found under them, profile.py). A package or mesh that fails to download or convert is
reported by name and its scenes skipped; the exit status is then 1, but every other scene is
written. CACHE defaults to $CLAMBER_CORPUS_CACHE or ~/.cache/clamber-corpus (outside git).
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import zipfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pngread  # noqa: E402
import profile as prof  # noqa: E402
import q3bsp  # noqa: E402

QUAKE_UNIT_M = 0.0254   # one Quake unit is an inch: a 56-unit player is 1.42 m, stairs rise 16 units (0.41 m)
LANDING_M = 2.0         # flat ground before and after a terrain window [m]
PELVIS_M = 0.9          # start and goal roots stand this far above the floor under them
OPENARENA_PK3 = "unpacked/openarena-088-data/usr/share/games/openarena/baseoa/pak6-patch088.pk3"
ETR_COURSES = "unpacked/extremetuxracer-data/usr/share/games/etr/courses"
CGAL_DATA = "unpacked/libcgal-demo/usr/share/doc/libcgal-dev/data.tar.gz"


class CorpusError(Exception):
    pass


def cache_dir():
    return os.environ.get("CLAMBER_CORPUS_CACHE") or os.path.join(os.path.expanduser("~"), ".cache", "clamber-corpus")


# --- packages -------------------------------------------------------------------------------

def fetch(package, cache):
    """Downloads and unpacks one Debian package into CACHE/unpacked/PACKAGE (once)."""
    target = os.path.join(cache, "unpacked", package)
    if os.path.isdir(target):
        return target
    debs = os.path.join(cache, "debs")
    os.makedirs(debs, exist_ok=True)
    existing = [f for f in os.listdir(debs) if f.startswith(package + "_") and f.endswith(".deb")]
    if not existing:
        r = subprocess.run(["apt-get", "download", package], cwd=debs, capture_output=True, text=True)
        existing = [f for f in os.listdir(debs) if f.startswith(package + "_") and f.endswith(".deb")]
        if r.returncode != 0 or not existing:
            reason = (r.stderr.strip().splitlines() or ["no .deb written"])[-1]
            raise CorpusError("package %s: apt-get download failed: %s" % (package, reason))
    partial = target + ".partial"
    shutil.rmtree(partial, ignore_errors=True)
    os.makedirs(os.path.dirname(partial), exist_ok=True)  # dpkg-deb -x makes only the last level
    r = subprocess.run(["dpkg-deb", "-x", os.path.join(debs, sorted(existing)[-1]), partial],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise CorpusError("package %s: dpkg-deb -x failed: %s" % (package, r.stderr.strip()))
    os.rename(partial, target)
    return target


# --- mesh sources: each returns (vertices, triangles) in metres, +Z up -----------------------

def openarena_level(cache, level):
    fetch("openarena-088-data", cache)
    try:
        with zipfile.ZipFile(os.path.join(cache, OPENARENA_PK3)) as pk3:
            data = pk3.read("maps/%s.bsp" % level)
    except (OSError, KeyError, zipfile.BadZipFile) as e:
        raise CorpusError("openarena level %s: %s" % (level, e))
    try:
        vertices, triangles = q3bsp.read_bsp(data)
    except (q3bsp.BspError, Exception) as e:  # a malformed level is reported, never a crash
        raise CorpusError("openarena level %s: %s" % (level, e))
    return [tuple(c * QUAKE_UNIT_M for c in v) for v in vertices], triangles


def etr_course(cache, course):
    """An Extreme Tux Racer course's elevation map: (nx, ny, image rows of grey values, dx, dy,
    scale, tilt). ETR's rule: height = scale * (value - 127) / 255, with the whole course tilted
    down by tilt = tan(angle) along its length (image rows, dy apart); columns are dx apart."""
    root = fetch("extremetuxracer-data", cache)
    folder = None
    for group in ("default", "extras"):
        candidate = os.path.join(cache, ETR_COURSES, group, course)
        if os.path.isdir(candidate):
            folder = candidate
    if folder is None or root is None:
        raise CorpusError("extremetuxracer course %s: not found" % course)
    dim = open(os.path.join(folder, "course.dim"), encoding="latin-1").read()

    def field(name):
        i = dim.find("[%s]" % name)
        if i < 0:
            raise CorpusError("extremetuxracer course %s: course.dim has no [%s]" % (course, name))
        text = dim[i + len(name) + 2:].split("[")[0].split("#")[0].split()[0]
        return float(text)
    width, length, angle, scale = field("width"), field("length"), field("angle"), field("scale")
    try:
        nx, ny, image = pngread.read_grey(open(os.path.join(folder, "elev.png"), "rb").read())
    except (OSError, pngread.PngError) as e:
        raise CorpusError("extremetuxracer course %s: elev.png: %s" % (course, e))
    return nx, ny, image, width / (nx - 1), length / (ny - 1), scale, math.tan(math.radians(angle))


def etr_elevation(cache, course, column_m, rows):
    """A strip of an Extreme Tux Racer course (etr_course), 5 samples wide around `column_m`
    (metres across the course), over elevation-map rows rows[0]..rows[1] (Y grows down the fall
    line), between two flat landings."""
    nx, ny, image, dx, dy, scale, tilt = etr_course(cache, course)
    column = int(round(column_m / dx))
    columns = range(max(0, column - 2), min(nx, column + 3))
    first, last = max(0, rows[0]), min(ny - 1, rows[1])
    if last - first < 2 or len(columns) < 2:
        raise CorpusError("extremetuxracer course %s: window outside the map" % course)
    # Flat landings of LANDING_M at both ends, at the end rows' heights: somewhere to stand
    # before and after a slope too steep to stand on.
    stations = [(0.0, first)] + [(LANDING_M + (r - first) * dy, r) for r in range(first, last + 1)]
    stations.append((stations[-1][0] + LANDING_M, last))
    vertices, index = [], {}
    for k, (y, r) in enumerate(stations):
        for c in columns:
            index[(k, c)] = len(vertices)
            vertices.append((c * dx - column * dx, y, scale * (image[r][c] - 127) / 255.0 - (r - first) * dy * tilt))
    triangles = []
    for k in range(len(stations) - 1):
        for c in list(columns)[:-1]:
            a, b, d, e = index[(k, c)], index[(k, c + 1)], index[(k + 1, c)], index[(k + 1, c + 1)]
            triangles += [(a, b, e), (a, e, d)]
    return vertices, triangles


def _read_off(text, name):
    """An OFF file's vertices and faces (fanned into triangles). Line by line: a vertex line
    may carry a colour or a normal after its position (COFF, NOFF: dino.off has RGBA), a face
    line a colour after its indices; only the first three numbers, and the first k + 1, count."""
    lines = [l.split("#")[0].split() for l in text.splitlines()]
    lines = [l for l in lines if l]
    if not lines or not lines[0][0].endswith("OFF"):
        raise CorpusError("%s: not an OFF file" % name)
    header = lines[0][1:] or lines[1]  # counts on the keyword's line or the next one
    body = lines[1:] if lines[0][1:] else lines[2:]
    nv, nf = int(header[0]), int(header[1])
    vertices = [tuple(float(w) for w in line[:3]) for line in body[:nv]]
    triangles = []
    for line in body[nv:nv + nf]:
        k = int(line[0])
        face = [int(w) for w in line[1:1 + k]]
        triangles += [(face[0], face[i], face[i + 1]) for i in range(1, k - 1)]
    if len(vertices) != nv or len(triangles) == 0:
        raise CorpusError("%s: truncated OFF file" % name)
    return vertices, triangles


def cgal_rock(cache, member, height, ground_half_length=7.0):
    """One of CGAL's sample meshes as a rock: its +Y turned to +Z, scaled to `height` metres,
    standing 0.02 m sunk into a flat ground strip (x in +-ground_half_length, y in +-3)."""
    root = fetch("libcgal-demo", cache)
    import tarfile
    try:
        with tarfile.open(os.path.join(cache, CGAL_DATA)) as tar:
            text = tar.extractfile("data/meshes/%s" % member).read().decode("latin-1")
        vertices, triangles = _read_off(text, member)
    except (OSError, KeyError, ValueError, IndexError, tarfile.TarError) as e:
        raise CorpusError("cgal mesh %s: %s" % (member, e))
    if root is None or not vertices:
        raise CorpusError("cgal mesh %s: empty" % member)
    vertices = [(x, -z, y) for x, y, z in vertices]  # CGAL's samples are +Y up
    lo = [min(v[k] for v in vertices) for k in range(3)]
    hi = [max(v[k] for v in vertices) for k in range(3)]
    s = height / (hi[2] - lo[2])
    cx, cy = (lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2
    vertices = [((x - cx) * s, (y - cy) * s, (z - lo[2]) * s - 0.02) for x, y, z in vertices]
    g = len(vertices)
    L = ground_half_length
    vertices += [(-L, -3.0, 0.0), (L, -3.0, 0.0), (L, 3.0, 0.0), (-L, 3.0, 0.0)]
    triangles = triangles + [(g, g + 1, g + 2), (g, g + 2, g + 3)]
    return vertices, triangles


SOURCES = {"openarena": openarena_level, "etr": etr_elevation, "cgal": cgal_rock}

# --- the corpus -----------------------------------------------------------------------------
# plane: the slice is x = offset ("x") or y = offset ("y") in the mesh's metres (+Z up); a is
# then the remaining horizontal coordinate (y or x). start/goal: [a, highest floor height to
# accept] (None: the highest floor there). Keep them 0.5 m or more from a wall: a start 0.09 m
# from one has no foothold under it (a foot does not fit), a goal 0.09 m from one is refused,
# and a start 0.007 m from a ledge's face has its footholds but no room to stand on them
# (h2-oa-ledge-1.1 as first chosen at a = -5.29: planar10 stood at -5.6, 0.32 m from the face,
# not at -5.45; moved to -5.79). Not checked here: a wall in a profile is any vertical piece,
# and a check by distance alone refused oa-rise-0.65, oa-drop-1.6 and h2-oa-drop-1.8, which
# stand (their nearby "walls" are behind the start, or a capital's 1 cm lip above the goal).
SCENES = [
    # OpenArena levels (windows found by find_windows.py): stairs, rises, ledges, drops, low
    # ceilings, a gap; all inside buildings.
    {"name": "oa-stairs-up", "covers": "stairs up, 6 risers of 0.41 m, interior",
     "source": ("openarena", "aggressor"), "plane": ("x", -3.5), "start": (17.93, 0.9), "goal": (11.93, 3.3)},
    {"name": "oa-stairs-down", "covers": "stairs down, 6 risers of 0.41 m, interior",
     "source": ("openarena", "aggressor"), "plane": ("x", -3.5), "start": (11.93, 3.3), "goal": (17.93, 0.9)},
    {"name": "oa-stairs-low", "covers": "stairs up, 3 risers of 0.2 m, interior",
     "source": ("openarena", "czest1dm"), "plane": ("x", -31.5), "start": (30.12, -1.6), "goal": (24.12, -1.0)},
    {"name": "oa-rise-0.2", "covers": "single rise 0.2 m",
     "source": ("openarena", "ps37ctf2"), "plane": ("x", -25.5), "start": (15.53, 0.05), "goal": (21.53, 0.25)},
    {"name": "oa-rise-0.4", "covers": "single rise 0.41 m, interior",
     "source": ("openarena", "aggressor"), "plane": ("y", 4.5), "start": (-13.19, 3.3), "goal": (-7.19, 3.7)},
    {"name": "oa-rise-0.65", "covers": "single rise 0.65 m",
     "source": ("openarena", "oa_shouse"), "plane": ("x", -11.5), "start": (32.48, 7.5), "goal": (26.48, 8.2)},
    {"name": "oa-ledge-0.8", "covers": "ledge 0.81 m to climb onto",
     "source": ("openarena", "czest1dm"), "plane": ("x", -1.5), "start": (18.12, -2.4), "goal": (12.12, -1.6)},
    {"name": "oa-ledge-1.3", "covers": "ledge 1.33 m to climb onto (chest height)",
     "source": ("openarena", "oa_shouse"), "plane": ("x", -15.5), "start": (28.98, 6.8), "goal": (22.98, 8.2)},
    {"name": "oa-drop-1.6", "covers": "drop 1.63 m, interior",
     "source": ("openarena", "czest1dm"), "plane": ("x", -27.5), "start": (21.12, 0.05), "goal": (27.12, -1.6)},
    {"name": "oa-drop-1.85", "covers": "drop 1.85 m",
     "source": ("openarena", "oa_shouse"), "plane": ("x", -17.5), "start": (20.98, 8.2), "goal": (26.98, 6.3)},
    {"name": "oa-low-ceiling", "covers": "low ceiling, 1.42 m headroom, interior",
     "source": ("openarena", "czest1dm"), "plane": ("y", 35.5), "start": (-9.81, -2.4), "goal": (-3.81, -2.4)},
    {"name": "oa-gap", "covers": "gap of 0.5 m in the floor a stride crosses",
     "source": ("openarena", "oa_shouse"), "plane": ("x", 2.5), "start": (-47.52, 15.5), "goal": (-42.0, 15.5)},
    # Extreme Tux Racer terrain strips between flat landings: slopes 5-60 degrees.
    {"name": "etr-slope-5", "covers": "terrain, gentle slope (5 deg)",
     "source": ("etr", "keep_country_tidy", 25.0, (2323, 2330)), "plane": ("x", 0.0), "start": (10.0, None), "goal": (1.0, None)},
    {"name": "etr-slope-15", "covers": "terrain slope 15 deg, up",
     "source": ("etr", "explore_mountains", 30.0, (158, 162)), "plane": ("x", 0.0), "start": (11.0, None), "goal": (1.0, None)},
    {"name": "etr-slope-25-up", "covers": "terrain slope 25 deg, up",
     "source": ("etr", "bunny_hill", 27.0, (219, 223)), "plane": ("x", 0.0), "start": (11.0, None), "goal": (1.0, None)},
    {"name": "etr-slope-25-down", "covers": "terrain slope 25 deg, down",
     "source": ("etr", "bunny_hill", 27.0, (219, 223)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (11.0, None)},
    {"name": "etr-slope-35", "covers": "terrain slope 35 deg, up (scramble)",
     "source": ("etr", "chinese_wall", 30.0, (200, 203)), "plane": ("x", 0.0), "start": (7.5, None), "goal": (1.0, None)},
    {"name": "etr-slope-45", "covers": "terrain slope 45 deg, up (scramble)",
     "source": ("etr", "penguins_cant_fly", 18.0, (314, 317)), "plane": ("x", 0.0), "start": (7.2, None), "goal": (1.0, None)},
    {"name": "etr-slope-60", "covers": "terrain slope 60 deg, up (rock face)",
     "source": ("etr", "inception", 75.0, (0, 4)), "plane": ("x", 0.0), "start": (7.0, None), "goal": (1.0, None)},
    # CGAL sample meshes as rocks on flat ground.
    {"name": "rock-0.5", "covers": "boulder 0.5 m high, rounded, to step over",
     "source": ("cgal", "blobby.off", 0.5), "plane": ("y", 0.0), "start": (-3.0, 0.1), "goal": (3.0, 0.1)},
    {"name": "rock-1.5", "covers": "boulder 1.5 m high, rounded top, to climb over",
     "source": ("cgal", "blobby.off", 1.5), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "rock-top-1.2", "covers": "rounded rock 1.2 m high: stand on its top",
     "source": ("cgal", "ellipe0.003.off", 1.2), "plane": ("y", 0.0), "start": (-3.5, 0.1), "goal": (0.0, None)},
    # The fresh set (session 11, 2026-12-17): scenes no rule was tuned on, planned first with
    # the planner as it stood (docs/corpus.md, "The fresh set"). OpenArena windows from
    # find_windows.py on levels not used above; other ETR courses and columns (a 4-row window
    # whose row-to-row slopes agree within 8 degrees); other CGAL meshes as rocks.
    {"name": "fr-oa-stairs-0.3", "covers": "stairs up, 6 risers of 0.30 m, interior",
     "source": ("openarena", "oasago1"), "plane": ("x", -31.5), "start": (16.65, 3.1), "goal": (10.65, 4.95)},
    {"name": "fr-oa-stairs-0.2", "covers": "stairs up, 5 risers of 0.20 m, interior",
     "source": ("openarena", "sleekgrinder"), "plane": ("x", 3.5), "start": (-11.81, -2.55), "goal": (-5.81, -1.55)},
    {"name": "fr-oa-stairs-0.4", "covers": "stairs up, 4 risers of 0.41 m and a 27 deg ramp",
     "source": ("openarena", "oa_minia"), "plane": ("x", -23.5), "start": (0.83, 1.7), "goal": (6.83, 3.1)},
    {"name": "fr-oa-rise-0.4", "covers": "single rise 0.41 m, outdoors",
     "source": ("openarena", "sleekgrinder"), "plane": ("x", -6.5), "start": (-10.81, 8.8), "goal": (-4.81, 9.2)},
    {"name": "fr-oa-ledge-0.8", "covers": "ledge 0.82 m to climb onto, interior",
     "source": ("openarena", "sleekgrinder"), "plane": ("x", 19.5), "start": (-5.81, -3.4), "goal": (-11.81, -2.55)},
    {"name": "fr-oa-drop-1.0", "covers": "drop 1.02 m, interior",
     "source": ("openarena", "sleekgrinder"), "plane": ("x", 7.5), "start": (-5.81, -0.5), "goal": (0.19, -1.55)},
    {"name": "fr-etr-13-down", "covers": "terrain slope 13 deg, down (el_reto)",
     "source": ("etr", "el_reto", 25.3, (533, 537)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (7.0, None)},
    {"name": "fr-etr-23-down", "covers": "terrain slope 23 deg, down (milos_castle)",
     "source": ("etr", "milos_castle", 13.8, (13, 17)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (8.3, None)},
    {"name": "fr-etr-24-up", "covers": "terrain slope 24 deg, up (wild_mountains)",
     "source": ("etr", "wild_mountains", 25.3, (374, 378)), "plane": ("x", 0.0), "start": (11.0, None), "goal": (1.0, None)},
    {"name": "fr-etr-39-down", "covers": "terrain slope 39 deg, down (path_of_daggers)",
     "source": ("etr", "path_of_daggers", 27.7, (69, 73)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (8.3, None)},
    {"name": "fr-etr-47-down", "covers": "terrain slope 47 deg, down (downhill_fear)",
     "source": ("etr", "downhill_fear", 15.3, (110, 114)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (7.0, None)},
    {"name": "fr-etr-52-up", "covers": "terrain slope 52 deg, up (el_reto)",
     "source": ("etr", "el_reto", 25.3, (969, 973)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (7.0, None)},
    {"name": "fr-etr-56-up", "covers": "terrain slope 56 deg, up (hippo_run)",
     "source": ("etr", "hippo_run", 7.3, (569, 573)), "plane": ("x", 0.0), "start": (7.0, None), "goal": (1.0, None)},
    {"name": "fr-rock-pyramid-0.7", "covers": "pyramid 0.7 m high to step over",
     "source": ("cgal", "pyramid.off", 0.7), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "fr-rock-cheese-0.6", "covers": "block 0.6 m high with holes (cheese) to get over",
     "source": ("cgal", "cheese.off", 0.6), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "fr-rock-blob-0.9", "covers": "rounded boulder 0.9 m high to get over (blob-closed)",
     "source": ("cgal", "blob-closed.off", 0.9), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "fr-rock-octa-1.0", "covers": "octahedron 1.0 m high on its tip, undercut, to get over",
     "source": ("cgal", "octahedron.off", 1.0), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "fr-rock-fandisk-1.0", "covers": "machined part 1.0 m high, flat-topped, to get over",
     "source": ("cgal", "fandisk.off", 1.0), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "fr-rock-ico-1.4", "covers": "faceted boulder 1.4 m high (icosahedron) to climb over",
     "source": ("cgal", "icosahedron.off", 1.4), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "fr-rock-mushroom-1.6", "covers": "mushroom 1.6 m high, overhanging cap, to get over",
     "source": ("cgal", "mushroom.off", 1.6), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    # The second fresh set (session 12, 2026-12-17): chosen and planned with main's binary
    # before any of that session's rules were merged, kept out of the helpers' sight, so that
    # it measures rules tuned on other scenes (docs/corpus.md, "The second fresh set"). OpenArena
    # levels not used above (oa_koth1, oa_thor, pul1duel-oa; find_windows.py), ETR courses and
    # columns not used above (the same 4-row rule), CGAL meshes not used above.
    {"name": "h2-oa-ledge-1.4", "covers": "ledge 1.42 m to climb onto (chest height)",
     "source": ("openarena", "oa_koth1"), "plane": ("x", -8.5), "start": (-31.61, 0.05), "goal": (-25.61, 1.5)},
    {"name": "h2-oa-drop-1.4", "covers": "drop 1.42 m",
     "source": ("openarena", "oa_koth1"), "plane": ("x", -8.5), "start": (-25.61, 1.5), "goal": (-31.61, 0.05)},
    {"name": "h2-oa-rise-0.6", "covers": "single rise 0.61 m",
     "source": ("openarena", "oa_koth1"), "plane": ("x", -8.5), "start": (-7.61, -2.8), "goal": (-1.61, -2.2)},
    {"name": "h2-oa-drop-1.8", "covers": "drop 1.83 m",
     "source": ("openarena", "oa_thor"), "plane": ("x", -6.5), "start": (3.19, 15.1), "goal": (-2.81, 13.3)},
    {"name": "h2-oa-stairs-0.2", "covers": "stairs up, 8 risers of 0.2 m",
     "source": ("openarena", "pul1duel-oa"), "plane": ("x", -22.5), "start": (-0.29, 7.4), "goal": (-6.29, 9.0)},
    {"name": "h2-oa-drop-1.6", "covers": "drop 1.63 m",
     "source": ("openarena", "pul1duel-oa"), "plane": ("x", -18.5), "start": (-3.29, 10.6), "goal": (-9.29, 9.0)},
    {"name": "h2-oa-ledge-1.1", "covers": "ledge 1.14 m to climb onto",
     "source": ("openarena", "pul1duel-oa"), "plane": ("x", -16.5), "start": (-5.79, 9.5), "goal": (0.71, 10.6)},
    {"name": "h2-oa-ledge-0.8", "covers": "ledge 0.81 m to climb onto, under a roof",
     "source": ("openarena", "pul1duel-oa"), "plane": ("x", -16.5), "start": (-3.29, 6.55), "goal": (2.71, 7.4)},
    {"name": "h2-etr-18-down", "covers": "terrain slope 18 deg, down (frozen_river)",
     "source": ("etr", "frozen_river", 25.0, (681, 685)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (7.0, None)},
    {"name": "h2-etr-28-up", "covers": "terrain slope 28 deg, up (comepeces)",
     "source": ("etr", "comepeces", 25.0, (169, 173)), "plane": ("x", 0.0), "start": (7.0, None), "goal": (1.0, None)},
    {"name": "h2-etr-31-down", "covers": "terrain slope 31 deg, down (secret_valleys)",
     "source": ("etr", "secret_valleys", 25.0, (91, 95)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (11.0, None)},
    {"name": "h2-etr-35-up", "covers": "terrain slope 35 deg, up (touch_the_moon)",
     "source": ("etr", "touch_the_moon", 15.0, (326, 330)), "plane": ("x", 0.0), "start": (9.7, None), "goal": (1.0, None)},
    {"name": "h2-etr-41-down", "covers": "terrain slope 41 deg, down (frozen_river)",
     "source": ("etr", "frozen_river", 25.0, (290, 294)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (7.0, None)},
    {"name": "h2-etr-42-up", "covers": "terrain slope 42 deg, up (this_means_something)",
     "source": ("etr", "this_means_something", 13.5, (193, 197)), "plane": ("x", 0.0), "start": (8.3, None), "goal": (1.0, None)},
    {"name": "h2-etr-44-down", "covers": "terrain slope 44 deg, down (comepeces)",
     "source": ("etr", "comepeces", 25.0, (478, 482)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (7.0, None)},
    {"name": "h2-etr-49-up", "covers": "terrain slope 49 deg, up (touch_the_moon)",
     "source": ("etr", "touch_the_moon", 15.0, (193, 197)), "plane": ("x", 0.0), "start": (9.7, None), "goal": (1.0, None)},
    {"name": "h2-rock-bunny-0.8", "covers": "bunny 0.8 m high to get over",
     "source": ("cgal", "bunny00.off", 0.8), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h2-rock-sphere-1.0", "covers": "sphere 1.0 m (geosphere), undercut, to get over",
     "source": ("cgal", "geosphere.off", 1.0), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h2-rock-star-0.9", "covers": "star 0.9 m high, pointed, to get over",
     "source": ("cgal", "star.off", 0.9), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h2-rock-joint-0.7", "covers": "machined joint 0.7 m high to get over",
     "source": ("cgal", "joint.off", 0.7), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h2-rock-elephant-1.2", "covers": "elephant 1.2 m high to get over",
     "source": ("cgal", "elephant.off", 1.2), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h2-rock-cow-0.9", "covers": "cow 0.9 m high to get over",
     "source": ("cgal", "cow.off", 0.9), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h2-rock-coupling-0.5", "covers": "coupling 0.5 m high to step over",
     "source": ("cgal", "couplingdown.off", 0.5), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    # The third fresh set (session 13, 2026-12-17): chosen and planned with main's binary
    # before any of that session's rules were merged and kept out of the helpers' briefs
    # (docs/corpus.md, "The third fresh set"). OpenArena levels not used above (am_lavaarena,
    # mlca1, oa_bases3, ps9ctf, oa_ctf2, slimefac: find_windows.py's first hit of a kind), ETR
    # courses not used above (the same 4-row rule), CGAL meshes not used above.
    {"name": "h3-oa-drop-1.6", "covers": "drop 1.63 m",
     "source": ("openarena", "am_lavaarena"), "plane": ("x", -50.5), "start": (-34.27, 2.75), "goal": (-28.27, 1.12)},
    {"name": "h3-oa-ledge-0.8", "covers": "ledge 0.81 m to climb onto",
     "source": ("openarena", "am_lavaarena"), "plane": ("x", -10.5), "start": (25.73, 1.12), "goal": (31.73, 1.93)},
    {"name": "h3-oa-stairs-0.2", "covers": "stairs up, 3 risers of 0.2 m",
     "source": ("openarena", "mlca1"), "plane": ("x", -9.5), "start": (26.36, 6.6), "goal": (32.36, 7.21)},
    {"name": "h3-oa-ledge-1.2", "covers": "ledge 1.22 m to climb onto",
     "source": ("openarena", "mlca1"), "plane": ("x", 32.5), "start": (-26.64, 0.1), "goal": (-32.64, 1.32)},
    {"name": "h3-oa-rise-0.35", "covers": "single rise 0.35 m",
     "source": ("openarena", "mlca1"), "plane": ("x", 14.5), "start": (15.36, 12.75), "goal": (21.36, 13.1)},
    {"name": "h3-oa-ledge-0.9", "covers": "ledge 0.93 m to climb onto",
     "source": ("openarena", "oa_bases3"), "plane": ("x", 8.5), "start": (-18.70, -0.71), "goal": (-12.70, 0.21)},
    {"name": "h3-oa-drop-1.4", "covers": "drop 1.37 m",
     "source": ("openarena", "oa_bases3"), "plane": ("y", -31.5), "start": (-11.79, 5.94), "goal": (-17.79, 4.57)},
    {"name": "h3-oa-stairs-0.4", "covers": "stairs up, 4 risers of 0.41 m",
     "source": ("openarena", "ps9ctf"), "plane": ("x", -100.5), "start": (-10.01, 0.1), "goal": (-4.01, 1.73)},
    {"name": "h3-oa-low-ceiling", "covers": "low ceiling, crawl",
     "source": ("openarena", "oa_ctf2"), "plane": ("x", 15.5), "start": (39.50, 16.76), "goal": (45.50, 16.76)},
    {"name": "h3-oa-ledge-1.4", "covers": "ledge 1.42 m to climb onto (chest height)",
     "source": ("openarena", "slimefac"), "plane": ("x", -15.5), "start": (-18.68, 8.84), "goal": (-12.68, 10.26)},
    {"name": "h3-etr-13-down", "covers": "terrain slope 13 deg, down (bumpy_ride)",
     "source": ("etr", "bumpy_ride", 30.0, (182, 186)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (11.0, None)},
    {"name": "h3-etr-29-up", "covers": "terrain slope 29 deg, up (chragis_gagiwaetter)",
     "source": ("etr", "chragis_gagiwaetter", 25.0, (5, 9)), "plane": ("x", 0.0), "start": (8.0, None), "goal": (1.0, None)},
    {"name": "h3-etr-32-down", "covers": "terrain slope 32 deg, down (frozen_lakes)",
     "source": ("etr", "frozen_lakes", 25.0, (42, 46)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (11.0, None)},
    {"name": "h3-etr-41-up", "covers": "terrain slope 41 deg, up (twisty_slope)",
     "source": ("etr", "twisty_slope", 22.5, (71, 75)), "plane": ("x", 0.0), "start": (11.0, None), "goal": (1.0, None)},
    {"name": "h3-etr-40-down", "covers": "terrain slope 40 deg, down (holygrail)",
     "source": ("etr", "holygrail", 25.0, (84, 88)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (9.0, None)},
    {"name": "h3-etr-46-up", "covers": "terrain slope 46 deg, up (bronze_set)",
     "source": ("etr", "bronze_set", 25.0, (293, 297)), "plane": ("x", 0.0), "start": (7.0, None), "goal": (1.0, None)},
    {"name": "h3-etr-49-up", "covers": "terrain slope 49 deg, up (chragis_gagiwaetter)",
     "source": ("etr", "chragis_gagiwaetter", 25.0, (74, 78)), "plane": ("x", 0.0), "start": (8.0, None), "goal": (1.0, None)},
    {"name": "h3-etr-54-down", "covers": "terrain slope 54 deg, down (laberinto)",
     "source": ("etr", "laberinto", 40.0, (326, 330)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (7.0, None)},
    {"name": "h3-rock-dino-0.6", "covers": "dinosaur 0.6 m high to get over",
     "source": ("cgal", "dino.off", 0.6), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h3-rock-pig-0.7", "covers": "pig 0.7 m high to get over",
     "source": ("cgal", "pig.off", 0.7), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h3-rock-bear-0.9", "covers": "bear 0.9 m high to get over",
     "source": ("cgal", "bear.off", 0.9), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h3-rock-peaks-1.0", "covers": "three peaks 1.0 m high to get over",
     "source": ("cgal", "three_peaks.off", 1.0), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h3-rock-armadillo-1.1", "covers": "armadillo 1.1 m high to get over",
     "source": ("cgal", "armadillo.off", 1.1), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h3-rock-spool-0.5", "covers": "spool 0.5 m high to step over",
     "source": ("cgal", "spool.off", 0.5), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h3-rock-triceratops-1.3", "covers": "triceratops 1.3 m high to get over",
     "source": ("cgal", "triceratops.off", 1.3), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    # The fourth fresh set (session 14, 2026-12-17): chosen and planned with main's binary
    # before any of that session's rules were merged and kept out of the helpers' briefs
    # (docs/corpus.md, "The fourth fresh set"). OpenArena levels not used above (oasago2,
    # am_underworks2, oa_koth2, am_galmevish2, am_thornish: find_windows.py's first hit of a kind,
    # at most three per level), ETR courses not used above (the same 4-row scan, two per band,
    # at most two per course), CGAL meshes not used above whose section is one piece on the ground.
    {"name": "h4-oa-ledge-1.4", "covers": "ledge 1.42 m to climb onto (chest height)",
     "source": ("openarena", "oasago2"), "plane": ("x", -52.5), "start": (-41.32, 8.23), "goal": (-35.32, 9.65)},
    {"name": "h4-oa-gap-0.8", "covers": "gap 0.8 m to cross with a stride",
     "source": ("openarena", "oasago2"), "plane": ("x", -52.5), "start": (-25.32, 9.65), "goal": (-19.32, 9.65)},
    {"name": "h4-oa-rise-0.4", "covers": "single rise 0.41 m",
     "source": ("openarena", "am_underworks2"), "plane": ("x", -38.5), "start": (-20.01, -12.9), "goal": (-14.01, -12.5)},
    {"name": "h4-oa-stairs-0.4", "covers": "stairs up, 4 risers of 0.41 m",
     "source": ("openarena", "am_underworks2"), "plane": ("x", -36.5), "start": (-27.01, -12.9), "goal": (-21.01, -11.28)},
    {"name": "h4-oa-drop-1.2", "covers": "drop 1.22 m",
     "source": ("openarena", "am_underworks2"), "plane": ("x", -22.5), "start": (20.99, -4.78), "goal": (26.99, -6.0)},
    {"name": "h4-oa-rise-0.25", "covers": "single rise 0.25 m",
     "source": ("openarena", "oa_koth2"), "plane": ("x", -29.5), "start": (35.74, 21.8), "goal": (41.74, 22.05)},
    {"name": "h4-oa-ledge-1.1", "covers": "ledge 1.1 m to climb onto",
     "source": ("openarena", "oa_koth2"), "plane": ("x", -27.5), "start": (35.74, 20.94), "goal": (41.74, 22.05)},
    {"name": "h4-oa-ledge-0.8", "covers": "ledge 0.81 m to climb onto",
     "source": ("openarena", "am_galmevish2"), "plane": ("x", -21.5), "start": (-13.51, 8.23), "goal": (-7.51, 9.04)},
    {"name": "h4-oa-drop-1.6", "covers": "drop 1.63 m",
     "source": ("openarena", "am_galmevish2"), "plane": ("x", -17.5), "start": (-12.51, 1.73), "goal": (-6.51, 0.1)},
    {"name": "h4-oa-rise-0.42", "covers": "single rise 0.42 m",
     "source": ("openarena", "am_galmevish2"), "plane": ("x", -1.5), "start": (-29.51, 0.1), "goal": (-35.51, 0.52)},
    {"name": "h4-oa-low-ceiling", "covers": "low ceiling, crawl",
     "source": ("openarena", "am_thornish"), "plane": ("x", -8.5), "start": (-37.02, -11.28), "goal": (-31.02, -11.28)},
    {"name": "h4-oa-ledge-1.0", "covers": "ledge 0.99 m to climb onto",
     "source": ("openarena", "am_thornish"), "plane": ("x", 1.5), "start": (-20.02, -15.75), "goal": (-14.15, -14.76)},
    {"name": "h4-oa-drop-1.7", "covers": "drop 1.73 m",
     "source": ("openarena", "am_thornish"), "plane": ("x", 15.5), "start": (-40.02, -12.9), "goal": (-34.02, -15.75)},
    {"name": "h4-etr-16-down", "covers": "terrain slope 16 deg, down (challenge_one)",
     "source": ("etr", "challenge_one", 25.0, (157, 161)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (8.9, None)},
    {"name": "h4-etr-18-up", "covers": "terrain slope 18 deg, up (in_search_of_vodka)",
     "source": ("etr", "in_search_of_vodka", 15.0, (1063, 1067)), "plane": ("x", 0.0), "start": (8.5, None), "goal": (1.0, None)},
    {"name": "h4-etr-29-up", "covers": "terrain slope 29 deg, up (challenge_one)",
     "source": ("etr", "challenge_one", 25.0, (3, 7)), "plane": ("x", 0.0), "start": (8.9, None), "goal": (1.0, None)},
    {"name": "h4-etr-34-down", "covers": "terrain slope 34 deg, down (in_search_of_vodka)",
     "source": ("etr", "in_search_of_vodka", 15.0, (222, 226)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (8.5, None)},
    {"name": "h4-etr-46-down", "covers": "terrain slope 46 deg, down (rock_n_roll)",
     "source": ("etr", "rock_n_roll", 25.0, (211, 215)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (7.0, None)},
    {"name": "h4-etr-40-up", "covers": "terrain slope 40 deg, up (snow_run_1)",
     "source": ("etr", "snow_run_1", 50.0, (750, 754)), "plane": ("x", 0.0), "start": (7.0, None), "goal": (1.0, None)},
    {"name": "h4-etr-53-up", "covers": "terrain slope 53 deg, up (rock_n_roll)",
     "source": ("etr", "rock_n_roll", 25.0, (587, 591)), "plane": ("x", 0.0), "start": (7.0, None), "goal": (1.0, None)},
    {"name": "h4-etr-50-down", "covers": "terrain slope 50 deg, down (snow_run_1)",
     "source": ("etr", "snow_run_1", 100.0, (632, 636)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (7.0, None)},
    {"name": "h4-rock-beam-0.9", "covers": "beam 0.9 m high to get over",
     "source": ("cgal", "beam.off", 0.9), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h4-rock-cactus-0.8", "covers": "cactus 0.8 m high to get over",
     "source": ("cgal", "cactus.off", 0.8), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h4-rock-dragknob-0.5", "covers": "knob 0.5 m high to step over",
     "source": ("cgal", "dragknob.off", 0.5), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h4-rock-head-1.3", "covers": "head 1.3 m high to get over",
     "source": ("cgal", "head.off", 1.3), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h4-rock-helmet-0.6", "covers": "helmet 0.6 m high to get over",
     "source": ("cgal", "helmet.off", 0.6), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h4-rock-homer-0.8", "covers": "figure 0.8 m high to get over",
     "source": ("cgal", "homer.off", 0.8), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h4-rock-mannequin-0.9", "covers": "mannequin 0.9 m high to get over",
     "source": ("cgal", "mannequin-devil.off", 0.9), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    # The fifth fresh set (session 15, 2026-12-18): chosen and planned with main's binary before
    # any of that session's rules were merged and kept out of the helpers' briefs (docs/corpus.md,
    # "The fifth fresh set"). OpenArena levels not used above (cbctf1, oa_spirit3, czest3ctf,
    # pxlfan, am_spacecont: find_windows.py's first hit of a kind, at most three per level, the
    # next hit of the kind when a start or goal is within 0.45 m of a wall), ETR courses not used
    # above (the same 4-row scan, two per band, at most two per course), CGAL meshes after
    # mannequin-devil whose section is one piece on the ground.
    {"name": "h5-oa-drop-1.6", "covers": "drop 1.63 m",
     "source": ("openarena", "cbctf1"), "plane": ("x", -27.5), "start": (-20.77, 3.35), "goal": (-14.77, 1.73)},
    {"name": "h5-oa-rise-0.43", "covers": "single rise 0.43 m",
     "source": ("openarena", "cbctf1"), "plane": ("x", 80.5), "start": (-14.77, -11.28), "goal": (-8.77, -10.85)},
    {"name": "h5-oa-ledge-1.0", "covers": "ledge 0.98 m to climb onto",
     "source": ("openarena", "cbctf1"), "plane": ("x", 140.5), "start": (-4.77, -14.53), "goal": (1.23, -13.55)},
    {"name": "h5-oa-stairs-0.2", "covers": "stairs up, 5 risers of 0.2 m",
     "source": ("openarena", "oa_spirit3"), "plane": ("x", -16.5), "start": (26.62, 16.36), "goal": (20.62, 17.38)},
    {"name": "h5-oa-rise-0.2", "covers": "single rise 0.2 m",
     "source": ("openarena", "oa_spirit3"), "plane": ("x", -18.5), "start": (51.62, 17.59), "goal": (57.62, 17.8)},
    {"name": "h5-oa-ledge-0.8", "covers": "ledge 0.81 m to climb onto",
     "source": ("openarena", "czest3ctf"), "plane": ("x", -38.5), "start": (33.11, 16.36), "goal": (39.11, 17.17)},
    {"name": "h5-oa-drop-1.0", "covers": "drop 1.02 m",
     "source": ("openarena", "czest3ctf"), "plane": ("x", -36.5), "start": (33.11, 0.1), "goal": (39.11, -0.92)},
    {"name": "h5-oa-stairs-0.2b", "covers": "stairs up, 10 risers of 0.2 m",
     "source": ("openarena", "czest3ctf"), "plane": ("x", -22.5), "start": (39.11, 0.1), "goal": (33.11, 2.13)},
    {"name": "h5-oa-ledge-0.8b", "covers": "ledge 0.81 m to climb onto",
     "source": ("openarena", "pxlfan"), "plane": ("x", -4.5), "start": (-31.61, 16.36), "goal": (-25.61, 17.17)},
    {"name": "h5-oa-drop-1.0b", "covers": "drop 1.02 m",
     "source": ("openarena", "pxlfan"), "plane": ("x", -0.5), "start": (-31.61, 9.24), "goal": (-25.61, 8.23)},
    {"name": "h5-oa-rise-0.41", "covers": "single rise 0.41 m",
     "source": ("openarena", "am_spacecont"), "plane": ("x", -6.5), "start": (-15.49, 10.06), "goal": (-9.49, 10.47)},
    {"name": "h5-etr-17-up", "covers": "terrain slope 17 deg, up (quiet_river)",
     "source": ("etr", "quiet_river", 25.0, (522, 526)), "plane": ("x", 0.0), "start": (10.9, None), "goal": (1.0, None)},
    {"name": "h5-etr-16-down", "covers": "terrain slope 16 deg, down (tux_at_home)",
     "source": ("etr", "tux_at_home", 25.0, (757, 761)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (10.9, None)},
    {"name": "h5-etr-28-down", "covers": "terrain slope 28 deg, down (quiet_river)",
     "source": ("etr", "quiet_river", 12.5, (42, 46)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (10.9, None)},
    {"name": "h5-etr-34-up", "covers": "terrain slope 34 deg, up (tux_at_home)",
     "source": ("etr", "tux_at_home", 50.0, (1, 5)), "plane": ("x", 0.0), "start": (10.9, None), "goal": (1.0, None)},
    {"name": "h5-etr-41-up", "covers": "terrain slope 41 deg, up (the_long_ride)",
     "source": ("etr", "the_long_ride", 20.0, (1086, 1090)), "plane": ("x", 0.0), "start": (7.0, None), "goal": (1.0, None)},
    {"name": "h5-etr-42-down", "covers": "terrain slope 42 deg, down (wild_ride)",
     "source": ("etr", "wild_ride", 50.0, (13, 17)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (7.0, None)},
    {"name": "h5-etr-55-down", "covers": "terrain slope 55 deg, down (the_long_ride)",
     "source": ("etr", "the_long_ride", 20.0, (241, 245)), "plane": ("x", 0.0), "start": (1.0, None), "goal": (7.0, None)},
    {"name": "h5-rock-cone-0.5", "covers": "cone 0.5 m high to step over",
     "source": ("cgal", "mask_cone.off", 0.5), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h5-rock-shark-0.7", "covers": "machine part 0.7 m high to get over",
     "source": ("cgal", "mech-holes-shark.off", 0.7), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h5-rock-nefertiti-0.9", "covers": "bust 0.9 m high to get over",
     "source": ("cgal", "nefertiti.off", 0.9), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h5-rock-opencube-1.1", "covers": "open box 1.1 m high to get over",
     "source": ("cgal", "open_cube.off", 1.1), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h5-rock-patch-1.3", "covers": "surface patch 1.3 m high to get over",
     "source": ("cgal", "patch-01.off", 1.3), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h5-rock-prim-0.6", "covers": "prism 0.6 m high to get over",
     "source": ("cgal", "prim.off", 0.6), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
    {"name": "h5-rock-quint-0.8", "covers": "block 0.8 m high to get over",
     "source": ("cgal", "quint_tris.off", 0.8), "plane": ("y", 0.0), "start": (-4.0, 0.1), "goal": (4.0, 0.1)},
]


def write_obj(path, vertices, triangles):
    with open(path + ".tmp", "w") as f:
        f.write("# clamber corpus mesh, metres, +Z up (bench/corpus/make_corpus.py)\n")
        for v in vertices:
            f.write("v %.5f %.5f %.5f\n" % v)
        for t in triangles:
            f.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))
    os.replace(path + ".tmp", path)


def world_point(plane, a, height):
    axis, offset = plane
    return [offset, a, height] if axis == "x" else [a, offset, height]


def build_scene(spec, cache, meshes):
    key = (spec["source"][0],) + tuple(json.dumps(x) for x in spec["source"][1:])
    if key not in meshes:
        meshes[key] = SOURCES[spec["source"][0]](cache, *spec["source"][1:])
    vertices, triangles = meshes[key]
    axis, offset = spec["plane"]
    axis_index = 0 if axis == "x" else 1
    # a plane too far from the mesh would slice nothing: keep only triangles near it
    near = [t for t in triangles
            if min(vertices[i][axis_index] for i in t) <= offset + 3.0
            and max(vertices[i][axis_index] for i in t) >= offset - 3.0]
    profile = prof.Profile(prof.slice_triangles(vertices, near, axis_index, offset))
    ends = []
    for label in ("start", "goal"):
        a, below = spec[label]
        floor = profile.ground_below(a, math.inf if below is None else below, prof.STANDING_HEADROOM)
        if floor is None:
            raise CorpusError("scene %s: no floor with standing headroom under the %s (a = %.2f)"
                              % (spec["name"], label, a))
        ends.append((a, floor[0]))
    path = profile.walk(ends[0][0], ends[1][0], ends[0][1] + 0.05)
    features = prof.describe(path) if path else {}
    if path:
        features["walls"] = len(profile.walls_crossed(path))  # in the way even of a crawl
    # keep the mesh small: the triangles within 3 m of the plane and 4 m of the walk
    a_lo, a_hi = min(ends[0][0], ends[1][0]) - 4.0, max(ends[0][0], ends[1][0]) + 4.0
    other = 1 - axis_index
    kept = [t for t in near if min(vertices[i][other] for i in t) <= a_hi and max(vertices[i][other] for i in t) >= a_lo]
    used = sorted({i for t in kept for i in t})
    renumber = {old: new for new, old in enumerate(used)}
    folder = os.path.join(cache, "scenes", spec["name"])
    os.makedirs(folder, exist_ok=True)
    write_obj(os.path.join(folder, "mesh.obj"), [vertices[i] for i in used],
              [tuple(renumber[i] for i in t) for t in kept])
    normal = [1.0, 0.0, 0.0] if axis == "x" else [0.0, 1.0, 0.0]
    scene = {
        "format": "clamber.scene/1",
        "space": "2d",
        "environment": {"mesh": "mesh.obj", "up": "+z", "scale": 1.0},
        "plane": {"origin": world_point(spec["plane"], 0.0, 0.0), "normal": normal},
        "character": "planar10",
        "start": {"root": [round(x, 4) for x in world_point(spec["plane"], ends[0][0], ends[0][1] + PELVIS_M)],
                  "mode": "walk"},
        "goal": {"root": [round(x, 4) for x in world_point(spec["plane"], ends[1][0], ends[1][1] + PELVIS_M)],
                 "tolerance": 0.3},
        "grasps": "auto",
        "planner": {"seed": 1, "time_limit_s": 60, "voxel": 0.05},
    }
    with open(os.path.join(folder, "scene.json.tmp"), "w") as f:
        json.dump(scene, f, indent=1, sort_keys=False)
        f.write("\n")
    os.replace(os.path.join(folder, "scene.json.tmp"), os.path.join(folder, "scene.json"))
    return features, len(kept)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cache", default=cache_dir(), help="download and output folder (outside git)")
    parser.add_argument("--only", default="", help="comma-separated scene names")
    args = parser.parse_args()
    only = {n for n in args.only.split(",") if n}
    os.makedirs(os.path.join(args.cache, "scenes"), exist_ok=True)
    meshes, failures, rows = {}, [], []
    for spec in SCENES:
        if only and spec["name"] not in only:
            continue
        try:
            features, count = build_scene(spec, args.cache, meshes)
        except CorpusError as e:
            failures.append(spec["name"])
            print("make_corpus: skipped %s: %s" % (spec["name"], e), file=sys.stderr)
            continue
        rows.append("%s\t%s\t%d\t%s" % (spec["name"], spec["covers"], count, json.dumps(features, sort_keys=True)))
        print("%-22s %6d triangles  %s" % (spec["name"], count, json.dumps(features, sort_keys=True)))
    with open(os.path.join(args.cache, "scenes", "index.tsv"), "w") as f:
        f.write("name\tcovers\ttriangles\tmeasured\n" + "".join(r + "\n" for r in rows))
    print("make_corpus: %d scenes written to %s, %d skipped%s"
          % (len(rows), os.path.join(args.cache, "scenes"), len(failures),
             (": " + ", ".join(failures)) if failures else ""))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
