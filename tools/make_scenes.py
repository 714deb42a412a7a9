#!/usr/bin/env python3
"""Generate clamber's bundled scenes: meshes/{course2d,hill2d,wall2d,climbwall2d,
rooms3d,stairs3d,crawl3d}, the locomotion scenes of issue 9 (steps2d, stairs2d, rise2d,
mantle2d, scramble2d, ledgedown2d) and the 3D stairs of issue 10 (spiral3d, risers3d).

Every solid is a closed, outward-wound, triangulated convex prism: a convex polygon in the x-y
plane extruded along z (Prism), or in the x-z plane extruded along y (Column). 2D scenes extrude from z = -1.5 to +1.5, so the slice plane z = 0 cuts
each solid into its polygon. Units are metres, +Y up. Output is deterministic (same bytes every
run), and the script re-reads what it wrote and checks it before reporting success:
  - each solid is closed: every edge is used exactly twice, once in each direction;
  - each solid is convex, non-degenerate and wound outward (positive volume);
  - every explicit grasp point lies on a solid's surface (within 1e-6 m), inside no solid, with
    its normal pointing into free space;
  - start and goal roots lie in free space (and in the plane z = 0 for 2D scenes);
  - a scene's "auto" variant (course2d/scene-auto.json) differs from scene.json only in
    "grasps": "auto".

Usage: python3 tools/make_scenes.py      (Python 3 standard library only)
"""

import json
import math
import os
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MESH_DIR = os.path.join(REPO, "meshes")

SURFACE_TOLERANCE = 1e-6   # a grasp point must lie this close to a surface (metres)
EXTRUSION_HALF_DEPTH = 1.5  # 2D scenes: solids span z in [-1.5, +1.5]
# A jug on a climbing face: deeper than a toe (GraspParams::toeLength, 0.10 m) so automatic
# grasps make its outer top corner hybrid, far shallower than a foot (0.25 m).
JUG_DEPTH = 0.12
JUG_HEIGHT = 0.05
# ... and its back is sunk this far into the wall, so the two solids share no face: where a
# ray crosses two coincident faces, a crossing-parity inside test (CollisionWorld::insideClosed,
# used by `clamber verify`) counts one crossing instead of two.
JUG_EMBED = 0.02
# 3D scenes: the standing humanoid's pelvis above the floor (start and goal roots), and the
# headroom a standing 1.75 m person needs above it (the check in verify_scene). The humanoid's
# legs reach 0.93 m below its pelvis when straight (thigh 0.43 + shin 0.42 + ankle 0.08, docs/
# character.md): at 0.95 its feet could not touch the floor; 0.90 leaves the knees soft.
PELVIS_3D = 0.90
HEADROOM_3D = 0.85
# 3D solids that abut across a face a near-horizontal ray can cross (a stair slab and its
# landing, a mezzanine and a wall) run this far into each other, for JUG_EMBED's reason.
EMBED_3D = 0.02


def downclimb3d():
    """Down a climbing wall (issue 11, item 1): a platform 2.45 m up, 2 m deep, whose face
    x = 1 carries climbwall3d's jugs, the start on the platform and the goal on the ground 2 m
    out from the face: too high to step or drop off, so the way down is climbed, facing the
    wall (docs/climb3d.md, "3D climbing: down")."""
    face_x, top = 1.0, 2.45
    solids = [
        box3d("ground", -3.0, 4.0, -0.5, 0.0, -2.0, 2.0),
        box3d("platform", face_x, 3.0, 0.0, top, -2.0, 2.0),
    ] + climbwall3d_jugs(face_x)
    return {
        "dir": "downclimb3d", "mesh": "downclimb3d.obj", "space": "3d", "character": "humanoid",
        "title": "downclimb3d: a platform 2.45 m up, climbed down its face of jugs",
        "solids": solids, "grasps": "auto",
        "start": {"root": [2.5, top + PELVIS_3D, 0.2], "mode": "walk"},
        "goal": {"root": [face_x - 2.0, PELVIS_3D, 0.0], "tolerance": 0.3},
        "voxel": 0.05,
    }


def traverse3d():
    """A traverse (issue 11, item 1): two platforms (top y = 0) 2 m apart along z with no floor
    between them, beside a wall whose face x = 1 carries a band of jugs across the gap, hand
    holds 1.40-1.60 m up and foot holds 0.35-0.50 m up, every 0.35 m, staggered so no jug stands
    straight above another. The humanoid climbs onto the band from the near platform, crosses
    sideways on its holds and steps off onto the far one (docs/climb3d.md, "3D climbing:
    across")."""
    face_x, gap0, gap1 = 1.0, 0.0, 2.0
    solids = [
        box3d("near_platform", -2.0, face_x + 0.5, -0.5, 0.0, -3.0, gap0),
        box3d("far_platform", -2.0, face_x + 0.5, -0.5, 0.0, gap1, 5.0),
        box3d("wall", face_x, 2.0, -3.0, 2.6, -3.0, 5.0),
    ]
    profiles = ("box", "wedge")
    for i in range(11):
        z = -0.35 + 0.35 * i
        hand_top, foot_top = (1.40, 0.50) if i % 2 == 0 else (1.60, 0.35)
        solids.append(jug("hand_jug_%d" % (i + 1), face_x, hand_top, z - 0.13, z + 0.13,
                          profiles[i % 2], CLIMB3D_JUG_DEPTH))
        solids.append(jug("foot_jug_%d" % (i + 1), face_x, foot_top, z + 0.04, z + 0.31,
                          profiles[(i + 1) % 2], CLIMB3D_JUG_DEPTH))
    return {
        "dir": "traverse3d", "mesh": "traverse3d.obj", "space": "3d", "character": "humanoid",
        "title": "traverse3d: a traverse on a band of jugs beside a wall over a 2 m gap",
        "solids": solids, "grasps": "auto",
        "start": {"root": [0.0, PELVIS_3D, -2.0], "mode": "walk"},
        "goal": {"root": [0.0, PELVIS_3D, 4.0], "tolerance": 0.3},
        "voxel": 0.05,
    }

# --------------------------------------------------------------------------------------------
# Number formatting: fixed decimals so output is byte-identical on every run and platform.

def fmt(value):
    """A float as short decimal text that always reads back as a float ("3.0", "-0.371391")."""
    rounded = round(value, 6)
    if rounded == 0.0:
        rounded = 0.0  # no "-0.0"
    text = ("%.6f" % rounded).rstrip("0")
    if text.endswith("."):
        text += "0"
    return text


def fmt_vec(values):
    return "[" + ", ".join(fmt(v) for v in values) + "]"


def frange(first, last, step):
    """first, first+step, ..., last (inclusive), computed from integer counts to avoid drift."""
    count = int(round((last - first) / step))
    return [round(first + i * step, 9) for i in range(count + 1)]


# --------------------------------------------------------------------------------------------
# Solids

class Prism:
    """A convex polygon (counter-clockwise seen from +z) in the x-y plane, extruded over [z0, z1]."""

    def __init__(self, name, polygon, z0=-EXTRUSION_HALF_DEPTH, z1=EXTRUSION_HALF_DEPTH):
        self.name = name
        self.polygon = [(float(x), float(y)) for x, y in polygon]
        self.z0, self.z1 = float(z0), float(z1)
        if not self.z1 > self.z0:
            raise ValueError("%s: empty extrusion range" % name)
        count = len(self.polygon)
        for i in range(count):
            ax, ay = self.polygon[i]
            bx, by = self.polygon[(i + 1) % count]
            cx, cy = self.polygon[(i + 2) % count]
            if (bx - ax) * (cy - by) - (by - ay) * (cx - bx) <= 0.0:
                raise ValueError("%s: polygon is not strictly convex and counter-clockwise" % name)

    def triangles(self):
        """Vertex list and outward-wound triangles (indices into that list)."""
        count = len(self.polygon)
        vertices = [(x, y, self.z0) for x, y in self.polygon] + \
                   [(x, y, self.z1) for x, y in self.polygon]
        bottom = list(range(count))
        top = [count + i for i in range(count)]
        faces = []
        for i in range(1, count - 1):           # cap at z1 faces +z: counter-clockwise fan
            faces.append((top[0], top[i], top[i + 1]))
        for i in range(1, count - 1):           # cap at z0 faces -z: reversed fan
            faces.append((bottom[0], bottom[i + 1], bottom[i]))
        for i in range(count):                  # sides: a CCW polygon's outside is on the right
            j = (i + 1) % count
            faces.append((bottom[i], bottom[j], top[j]))
            faces.append((bottom[i], top[j], top[i]))
        return vertices, faces


def box2d(name, x0, x1, y0, y1):
    """A rectangle [x0,x1] x [y0,y1] extruded over the 2D scenes' depth."""
    return Prism(name, [(x0, y0), (x1, y0), (x1, y1), (x0, y1)])


def box3d(name, x0, x1, y0, y1, z0, z1):
    return Prism(name, [(x0, y0), (x1, y0), (x1, y1), (x0, y1)], z0, z1)


def obj_text(title, solids, clockwise=False):
    """The solids as OBJ; `clockwise` winds every face the other way round (as a Quake III
    level's faces are: each normal into the solid)."""
    lines = ["# %s" % title,
             "# Generated by tools/make_scenes.py -- do not edit; regenerate with",
             "#   python3 tools/make_scenes.py",
             "# Units: metres, +Y up. Every solid below is a closed, %s convex prism." % (
                 "inward-wound (clockwise seen from outside)" if clockwise else "outward-wound"),
             "# Solids: %d, triangles: %d" % (len(solids),
                                               sum(len(s.triangles()[1]) for s in solids))]
    base = 1  # OBJ indices are 1-based and global
    for solid in solids:
        vertices, faces = solid.triangles()
        lines.append("o %s" % solid.name)
        lines.append("g %s" % solid.name)
        for v in vertices:
            lines.append("v %s %s %s" % (fmt(v[0]), fmt(v[1]), fmt(v[2])))
        for f in faces:
            f = (f[0], f[2], f[1]) if clockwise else f
            lines.append("f %d %d %d" % (f[0] + base, f[1] + base, f[2] + base))
        base += len(vertices)
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------------------------
# Scene files

def grasp(p, kind, n=None):
    entry = {"p": [p[0], p[1], 0.0] if len(p) == 2 else list(p), "type": kind}
    if n is not None:
        length = math.sqrt(sum(c * c for c in n))
        normal = [c / length for c in n]
        entry["n"] = normal + [0.0] if len(normal) == 2 else normal
    return entry


def grasp_json(entry):
    text = '{"p": %s, "type": "%s"' % (fmt_vec(entry["p"]), entry["type"])
    if "n" in entry:
        text += ', "n": %s' % fmt_vec(entry["n"])
    return text + "}"


def scene_text(space, mesh, character, start, goal, grasps, voxel):
    """scene.json per CONTRACT.md, 2-space indent, one grasp per line."""
    lines = ["{",
             '  "format": "clamber.scene/1",',
             '  "space": "%s",' % space,
             '  "environment": {"mesh": "%s", "up": "+y", "scale": 1.0},' % mesh]
    if space == "2d":
        lines.append('  "plane": {"origin": [0.0, 0.0, 0.0], "normal": [0.0, 0.0, 1.0]},')
    lines.append('  "character": "%s",' % character)
    lines.append('  "start": {"root": %s, "mode": "%s"},' % (fmt_vec(start["root"]), start["mode"]))
    lines.append('  "goal": {"root": %s, "tolerance": %s},' % (fmt_vec(goal["root"]),
                                                               fmt(goal["tolerance"])))
    if grasps == "auto":
        lines.append('  "grasps": "auto",')
    else:
        lines.append('  "grasps": [')
        lines.append(",\n".join("    " + grasp_json(g) for g in grasps))
        lines.append("  ],")
    lines.append('  "planner": {"seed": 1, "time_limit_s": 60, "voxel": %s}' % fmt(voxel))
    lines.append("}")
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------------------------
# The scenes

def ground_and_hill_grasps(first, last, hill_slope):
    """Load points every 0.2 m on the ground (y = 0) and over the course's hill (base x 2.5-5.5,
    top x 3.5-4.5 at 0.4 m), exactly on the surface."""
    grasps = []
    for x in frange(first, last, 0.2):
        if 2.5 < x < 3.5:
            grasps.append(grasp((x, round(hill_slope * (x - 2.5), 9)), "load", (-hill_slope, 1.0)))
        elif 3.5 <= x <= 4.5:
            grasps.append(grasp((x, 0.4), "load", (0.0, 1.0)))
        elif 4.5 < x < 5.5:
            grasps.append(grasp((x, round(hill_slope * (5.5 - x), 9)), "load", (hill_slope, 1.0)))
        else:
            grasps.append(grasp((x, 0.0), "load", (0.0, 1.0)))
    return grasps


def jug(name, face_x, top, z0, z1, profile, depth=JUG_DEPTH):
    """A hold on a wall face x = face_x (the wall on the +x side), spanning z in [z0, z1]: a flat
    top at y = top standing JUG_DEPTH out of the face, over a "box" (a straight front JUG_HEIGHT
    tall) or a "wedge" (a 3 cm front, then an underside sloping back to the face 9 cm below the
    top). Its back is sunk JUG_EMBED into the wall."""
    front, back = face_x - depth, face_x + JUG_EMBED
    if profile == "box":
        polygon = [(front, top - JUG_HEIGHT), (back, top - JUG_HEIGHT), (back, top), (front, top)]
    else:
        # The sloping underside meets the face at top - 0.09 and goes on into the wall.
        slope = (0.09 - 0.03) / depth
        polygon = [(front, top - 0.03), (back, top - 0.09 - slope * JUG_EMBED), (back, top),
                   (front, top)]
    return Prism(name, polygon, z0, z1)


def course2d():
    """The paper's Figure 1 course: walk, hill, crawl tunnel, climbing wall, bars, then a drop
    from the last bar onto a landing where the goal is."""
    hill_slope = 0.4  # rise over run of both hill flanks (0.4 m over 1.0 m)
    bar_xs = frange(14.3, 18.5, 0.6)
    bar_half = 0.03
    bar_centre_y = 4.6
    landing_top = 2.8   # feet of a body hanging from the last bar reach it with knees bent
    landing_x = 18.7
    jug_tops = frange(0.35, 2.8, 0.35)   # jugs on the climbed face x = 12, hand- and toe-sized
    solids = [
        box2d("ground", -1.0, 24.0, -0.5, 0.0),
        Prism("hill", [(2.5, 0.0), (5.5, 0.0), (4.5, 0.4), (3.5, 0.4)]),
        box2d("tunnel_roof", 6.5, 9.5, 1.0, 2.5),
        box2d("climbing_wall", 12.0, 14.1, 0.0, 3.0),  # the top: a whole foot fits at 13.9
    ]
    for i, top in enumerate(jug_tops):
        solids.append(jug("jug_%d" % (i + 1), 12.0, top,
                          -EXTRUSION_HALF_DEPTH, EXTRUSION_HALF_DEPTH, "box"))
    for i, x in enumerate(bar_xs):
        solids.append(box2d("bar_%d" % (i + 1), x - bar_half, x + bar_half,
                            bar_centre_y - bar_half, bar_centre_y + bar_half))
    solids.append(box2d("landing", landing_x, 24.0, 0.0, landing_top))

    grasps = ground_and_hill_grasps(-0.6, 11.8, hill_slope)  # ground, over the hill, through the tunnel
    for top in jug_tops:                    # the jugs' outer top corners
        grasps.append(grasp((12.0 - JUG_DEPTH, top), "hybrid", (-1.0, 1.0)))
    grasps.append(grasp((12.0, 3.0), "hybrid", (-1.0, 1.0)))
    for x in frange(12.3, 13.9, 0.2):       # platform on top of the wall
        grasps.append(grasp((x, 3.0), "load", (0.0, 1.0)))
    for x in bar_xs:                        # under each bar
        grasps.append(grasp((x, bar_centre_y - bar_half), "pendent", (0.0, -1.0)))
    grasps.append(grasp((landing_x, landing_top), "hybrid", (-1.0, 1.0)))  # the landing's edge
    for x in frange(landing_x + 0.2, 23.7, 0.2):  # the landing, where the goal is
        grasps.append(grasp((x, landing_top), "load", (0.0, 1.0)))

    return {
        "dir": "course2d", "mesh": "course.obj", "space": "2d", "character": "planar10",
        "title": "course2d: the paper's Figure 1 course (walk, hill, tunnel, wall, bars, landing)",
        "solids": solids, "grasps": grasps,
        "auto_variant": "scene-auto.json",  # the same scene with "grasps": "auto"
        "start": {"root": [0.5, 0.9, 0.0], "mode": "walk"},
        "goal": {"root": [22.5, 3.7, 0.0], "tolerance": 0.3},
        "voxel": 0.05,
    }


def wall2d():
    """The paper's Figure 10: climb a wall, then the transition to walking on top."""
    solids = [
        box2d("ground", -2.0, 4.0, -0.5, 0.0),
        box2d("climbing_wall", 1.0, 4.0, 0.0, 3.5),
    ]
    grasps = []
    for x in frange(-1.6, 0.8, 0.2):
        grasps.append(grasp((x, 0.0), "load", (0.0, 1.0)))
    for y in frange(0.35, 3.15, 0.35):
        grasps.append(grasp((1.0, y), "hybrid", (-1.0, 0.0)))
    grasps.append(grasp((1.0, 3.5), "hybrid", (-1.0, 1.0)))
    for x in frange(1.2, 3.8, 0.2):
        grasps.append(grasp((x, 3.5), "load", (0.0, 1.0)))
    return {
        "dir": "wall2d", "mesh": "wall.obj", "space": "2d", "character": "planar10",
        "title": "wall2d: the paper's Figure 10 climbing wall (climb, then walk on top)",
        "solids": solids, "grasps": grasps,
        "start": {"root": [0.2, 0.9, 0.0], "mode": "walk"},
        "goal": {"root": [2.8, 4.4, 0.0], "tolerance": 0.3},
        "voxel": 0.05,
    }


def climbwall2d():
    """A climbing wall whose holds are geometry, not a grasp list: jugs bolted to the face x = 1,
    found by automatic grasp extraction on the z = 0 section (docs/grasps.md, the toe rule).
    Heights and distances as wall2d (which has the same holds placed by hand); the route's
    jugs straddle z = 0, the others are off the plane, as on a real wall."""
    face_x, wall_top = 1.0, 3.5
    solids = [
        box2d("ground", -2.0, 4.5, -0.5, 0.0),
        box2d("wall", face_x, 4.0, 0.0, wall_top),
    ]
    # The route: a jug every 0.35 m up to 0.35 m below the top (wall2d's hold heights), each
    # at least 0.15 m wide on both sides of the plane z = 0 (a toe is 0.10 m wide).
    route = [(0.35, -0.20, 0.25, "box"), (0.70, -0.30, 0.15, "wedge"), (1.05, -0.15, 0.30, "box"),
             (1.40, -0.25, 0.20, "wedge"), (1.75, -0.20, 0.15, "box"), (2.10, -0.15, 0.35, "wedge"),
             (2.45, -0.30, 0.15, "box"), (2.80, -0.15, 0.25, "wedge"), (3.15, -0.25, 0.20, "box")]
    for i, (top, z0, z1, profile) in enumerate(route):
        solids.append(jug("route_jug_%d" % (i + 1), face_x, top, z0, z1, profile))
    # Holds of other routes, clear of the plane (not in the 2D world).
    others = [(0.55, 0.60, 0.90, "wedge"), (0.90, -1.00, -0.70, "box"), (1.25, 0.70, 1.05, "box"),
              (1.60, -0.75, -0.45, "wedge"), (2.00, 0.45, 0.75, "wedge"), (2.30, -1.20, -0.90, "box"),
              (2.65, 0.90, 1.25, "box"), (3.00, -0.60, -0.30, "wedge")]
    for i, (top, z0, z1, profile) in enumerate(others):
        solids.append(jug("other_jug_%d" % (i + 1), face_x, top, z0, z1, profile))
    return {
        "dir": "climbwall2d", "mesh": "climbwall.obj", "space": "2d", "character": "planar10",
        "title": "climbwall2d: a climbing wall with jugs as geometry (automatic grasps)",
        "solids": solids, "grasps": "auto",
        "start": {"root": [0.2, 0.9, 0.0], "mode": "walk"},
        "goal": {"root": [2.8, wall_top + 0.9, 0.0], "tolerance": 0.3},
        "voxel": 0.05,
    }


def hill2d():
    """The first stretch of the Figure 1 course alone: walk over a hill (a short scene the
    planner solves today; the CI plans it)."""
    hill_slope = 0.4
    solids = [
        box2d("ground", -1.0, 9.0, -0.5, 0.0),
        Prism("hill", [(2.5, 0.0), (5.5, 0.0), (4.5, 0.4), (3.5, 0.4)]),
    ]
    grasps = ground_and_hill_grasps(-0.6, 8.6, hill_slope)
    return {
        "dir": "hill2d", "mesh": "hill.obj", "space": "2d", "character": "planar10",
        "title": "hill2d: walking over the hill of the Figure 1 course",
        "solids": solids, "grasps": grasps,
        "start": {"root": [0.5, 0.9, 0.0], "mode": "walk"},
        "goal": {"root": [7.5, 0.9, 0.0], "tolerance": 0.3},
        "voxel": 0.05,
    }


def stair_slabs(name, start, base_y, rise, run, steps, direction, across0, across1, embed):
    """A straight flight as stacked slabs: slab i (1..steps) spans heights [base_y + rise (i-1),
    base_y + rise i] and runs from its nosing (start + run (i-1) along `direction`, "+x" or
    "+z") to the top of the flight plus `embed`, across [across0, across1] on the other axis.
    Its steps look the same as solid blocks per step, but no two solids share a vertical face:
    a near-horizontal ray (CollisionWorld::insideClosed) crosses every face it meets once."""
    end = start + run * steps + embed
    solids = []
    for i in range(1, steps + 1):
        nosing = start + run * (i - 1)
        y0, y1 = base_y + rise * (i - 1), base_y + rise * i
        if direction == "+x":
            solids.append(box3d("%s_%02d" % (name, i), nosing, end, y0, y1, across0, across1))
        else:
            solids.append(box3d("%s_%02d" % (name, i), across0, across1, y0, y1, nosing, end))
    return solids


def rooms3d():
    """Two rooms joined by a doorway; stairs up to a mezzanine with a gap across it."""
    wall = 0.2
    length, width = 12.0, 8.0           # building footprint: x in [0, 12], z in [0, 8]
    divider_x0, divider_x1 = 5.0, 5.2   # dividing wall; room 1 is west of it, room 2 east
    room1_ceiling, room2_ceiling = 3.0, 4.0
    slab = 0.2                          # floor, ceiling and mezzanine thickness
    door_z0, door_z1, door_height = 3.55, 4.45, 2.1
    rise, run, steps, stair_width = 0.18, 0.28, 10, 1.0
    stair_end_x = 9.0                   # top step meets the mezzanine here
    mezzanine_y = rise * steps          # 1.8
    gap_x0, gap_x1 = 10.0, 10.5

    solids = [
        box3d("floor", 0.0, length, -slab, 0.0, 0.0, width),
        # room 1 (west): outer walls up to its ceiling at 3.0
        box3d("room1_wall_west", 0.0, wall, 0.0, room1_ceiling, 0.0, width),
        box3d("room1_wall_south", wall, divider_x0, 0.0, room1_ceiling, 0.0, wall),
        box3d("room1_wall_north", wall, divider_x0, 0.0, room1_ceiling, width - wall, width),
        box3d("room1_ceiling", 0.0, divider_x0, room1_ceiling, room1_ceiling + slab, 0.0, width),
        # dividing wall with the doorway (0.9 m wide, 2.1 m high)
        # It runs the building's full width, closing the outer walls where the rooms meet.
        box3d("divider_south", divider_x0, divider_x1, 0.0, room2_ceiling + slab, 0.0, door_z0),
        box3d("divider_north", divider_x0, divider_x1, 0.0, room2_ceiling + slab,
              door_z1, width),
        box3d("divider_lintel", divider_x0, divider_x1, door_height, room2_ceiling + slab,
              door_z0, door_z1),
        # room 2 (east): outer walls up to its ceiling at 4.0
        box3d("room2_wall_east", length - wall, length, 0.0, room2_ceiling, 0.0, width),
        box3d("room2_wall_south", divider_x1, length - wall, 0.0, room2_ceiling, 0.0, wall),
        box3d("room2_wall_north", divider_x1, length - wall, 0.0, room2_ceiling,
              width - wall, width),
        box3d("room2_ceiling", divider_x1 - EMBED_3D, length, room2_ceiling, room2_ceiling + slab,
              0.0, width),
    ]
    # Staircase along the south wall, rising towards +x (stair_slabs: no face a ray crosses twice).
    solids += stair_slabs("stair_step", stair_end_x - run * steps, 0.0, rise, run, steps, "+x",
                          wall, wall + stair_width, EMBED_3D)
    # Mezzanine slab across the whole room width, cut by a 0.5 m gap running along z.
    solids.append(box3d("mezzanine_near", stair_end_x, gap_x0, mezzanine_y - slab, mezzanine_y,
                        wall, width - wall))
    # Its far part runs into the east wall (JUG_EMBED's reason: no shared face across a ray).
    solids.append(box3d("mezzanine_far", gap_x1, length - wall + EMBED_3D, mezzanine_y - slab,
                        mezzanine_y, wall, width - wall))
    return {
        "dir": "rooms3d", "mesh": "rooms.obj", "space": "3d", "character": "humanoid",
        "title": "rooms3d: two rooms, a doorway, stairs to a mezzanine with a gap",
        "solids": solids, "grasps": "auto",
        "start": {"root": [2.0, PELVIS_3D, 4.0], "mode": "walk"},
        "goal": {"root": [11.1, mezzanine_y + PELVIS_3D, 4.0], "tolerance": 0.3},
        "voxel": 0.1,
    }


def stairs3d():
    """A straight flight up to a landing, a quarter turn, a second flight up to an upper floor."""
    rise, run, steps, flight_width = 0.17, 0.28, 8, 1.4
    flight1_x0 = 2.0                                  # first nosing; flight 1 rises towards +x
    landing_x0 = flight1_x0 + run * steps             # 4.24
    landing_x1 = landing_x0 + flight_width            # 5.64
    landing_y = rise * steps                          # 1.36
    flight2_z0 = flight_width                         # flight 2 rises towards +z from the landing
    upper_z0 = flight2_z0 + run * steps               # 3.64
    upper_y = 2 * landing_y                           # 2.72
    solids = [
        box3d("floor", 0.0, 8.0, -0.2, 0.0, 0.0, 6.0),
        box3d("landing", landing_x0, landing_x1, 0.0, landing_y, 0.0, flight_width),
        # The upper floor: a solid block whose top is stood on.
        box3d("upper_floor", 3.2, 8.0, 0.0, upper_y, upper_z0, 6.0),
    ]
    solids += stair_slabs("flight1_step", flight1_x0, 0.0, rise, run, steps, "+x", 0.0,
                          flight_width, EMBED_3D)
    solids += stair_slabs("flight2_step", flight2_z0, landing_y, rise, run, steps, "+z",
                          landing_x0, landing_x1, EMBED_3D)
    return {
        "dir": "stairs3d", "mesh": "stairs.obj", "space": "3d", "character": "humanoid",
        "title": "stairs3d: a straight flight, a landing, a quarter turn, a second flight",
        "solids": solids, "grasps": "auto",
        "start": {"root": [0.8, PELVIS_3D, 0.7], "mode": "walk"},
        "goal": {"root": [4.9, upper_y + PELVIS_3D, 5.0], "tolerance": 0.3},
        "voxel": 0.05,
    }


def crawl3d():
    """A walled corridor with a table across it to crawl under, then a low tunnel."""
    wall, corridor_z0, corridor_z1, wall_height = 0.2, 1.0, 3.0, 2.4
    table_x0, table_x1, table_under, table_top, leg = 2.5, 4.0, 0.78, 0.82, 0.05
    tunnel_x0, tunnel_x1, tunnel_roof = 6.0, 9.0, 0.9
    solids = [
        box3d("floor", 0.0, 12.0, -0.2, 0.0, corridor_z0 - wall, corridor_z1 + wall),
        box3d("wall_south", 0.0, 12.0, 0.0, wall_height, corridor_z0 - wall, corridor_z0),
        box3d("wall_north", 0.0, 12.0, 0.0, wall_height, corridor_z1, corridor_z1 + wall),
        # The table spans the corridor: its top, wall to wall, on four legs.
        box3d("table_top", table_x0, table_x1, table_under, table_top, corridor_z0, corridor_z1),
        # The tunnel: a block filling the corridor above its roof, up to the walls' height.
        box3d("tunnel_block", tunnel_x0, tunnel_x1, tunnel_roof, wall_height, corridor_z0,
              corridor_z1),
    ]
    for label, x0 in (("west", table_x0 + 0.05), ("east", table_x1 - 0.05 - leg)):
        for side, z0 in (("south", corridor_z0 + 0.05), ("north", corridor_z1 - 0.05 - leg)):
            solids.append(box3d("table_leg_%s_%s" % (label, side), x0, x0 + leg, 0.0, table_under,
                                z0, z0 + leg))
    middle = 0.5 * (corridor_z0 + corridor_z1)
    return {
        "dir": "crawl3d", "mesh": "crawl.obj", "space": "3d", "character": "humanoid",
        "title": "crawl3d: a corridor with a table to crawl under and a low tunnel",
        "solids": solids, "grasps": "auto",
        "start": {"root": [0.8, PELVIS_3D, middle], "mode": "walk"},
        "goal": {"root": [11.0, PELVIS_3D, middle], "tolerance": 0.3},
        "voxel": 0.05,
    }


# --------------------------------------------------------------------------------------------
# Verification of the files as written (re-parsed from disk, not from the generator's objects)

def parse_obj(path):
    """Solids by `o` name: (vertices, faces with indices local to the solid)."""
    vertices, solids, order = [], {}, []
    current = None
    with open(path) as handle:
        for line_number, line in enumerate(handle, 1):
            fields = line.split()
            if not fields or fields[0].startswith("#"):
                continue
            if fields[0] == "o":
                current = fields[1]
                if current in solids:
                    raise ValueError("%s:%d: solid %s named twice" % (path, line_number, current))
                solids[current] = []
                order.append(current)
            elif fields[0] == "v":
                vertices.append(tuple(float(c) for c in fields[1:4]))
            elif fields[0] == "f":
                if current is None or len(fields) != 4:
                    raise ValueError("%s:%d: bad face" % (path, line_number))
                solids[current].append(tuple(int(i) - 1 for i in fields[1:4]))
    result = []
    for name in order:
        used = sorted({i for face in solids[name] for i in face})
        local = {g: k for k, g in enumerate(used)}
        result.append((name, [vertices[g] for g in used],
                       [tuple(local[i] for i in face) for face in solids[name]]))
    return result


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def face_planes(vertices, faces):
    planes = []
    for a, b, c in faces:
        normal = cross(sub(vertices[b], vertices[a]), sub(vertices[c], vertices[a]))
        length = math.sqrt(dot(normal, normal))
        unit = (normal[0] / length, normal[1] / length, normal[2] / length)
        planes.append((unit, dot(unit, vertices[a])))
    return planes


def convex_signed_distance(planes, point):
    """Max over face planes: < 0 strictly inside a convex solid, ~0 on it, > 0 outside."""
    return max(dot(n, point) - d for n, d in planes)


def point_triangle_distance(p, a, b, c):
    """Euclidean distance from p to triangle abc (Ericson, Real-Time Collision Detection 5.1.5)."""
    ab, ac, ap = sub(b, a), sub(c, a), sub(p, a)
    d1, d2 = dot(ab, ap), dot(ac, ap)
    if d1 <= 0 and d2 <= 0:
        q = a
    else:
        bp = sub(p, b)
        d3, d4 = dot(ab, bp), dot(ac, bp)
        cp = sub(p, c)
        d5, d6 = dot(ab, cp), dot(ac, cp)
        vc = d1 * d4 - d3 * d2
        vb = d5 * d2 - d1 * d6
        va = d3 * d6 - d5 * d4
        if d3 >= 0 and d4 <= d3:
            q = b
        elif d6 >= 0 and d5 <= d6:
            q = c
        elif vc <= 0 and d1 >= 0 and d3 <= 0:
            t = d1 / (d1 - d3)
            q = (a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2])
        elif vb <= 0 and d2 >= 0 and d6 <= 0:
            t = d2 / (d2 - d6)
            q = (a[0] + t * ac[0], a[1] + t * ac[1], a[2] + t * ac[2])
        elif va <= 0 and (d4 - d3) >= 0 and (d5 - d6) >= 0:
            t = (d4 - d3) / ((d4 - d3) + (d5 - d6))
            q = (b[0] + t * (c[0] - b[0]), b[1] + t * (c[1] - b[1]), b[2] + t * (c[2] - b[2]))
        else:
            denom = 1.0 / (va + vb + vc)
            v, w = vb * denom, vc * denom
            q = (a[0] + ab[0] * v + ac[0] * w, a[1] + ab[1] * v + ac[1] * w,
                 a[2] + ab[2] * v + ac[2] * w)
    d = sub(p, q)
    return math.sqrt(dot(d, d))


def check_solid(name, vertices, faces):
    """Problems with one solid: open or badly wound edges, degenerate faces, concavity, inversion."""
    problems = []
    directed = {}
    for face in faces:
        for k in range(3):
            edge = (face[k], face[(k + 1) % 3])
            directed[edge] = directed.get(edge, 0) + 1
    for (a, b), count in sorted(directed.items()):
        if count != 1 or directed.get((b, a), 0) != 1:
            problems.append("%s: edge %d-%d not used exactly once in each direction" % (name, a, b))
            break
    edge_count = len(directed) // 2
    if len(vertices) - edge_count + len(faces) != 2:
        problems.append("%s: Euler characteristic is not 2" % name)
    for a, b, c in faces:
        normal = cross(sub(vertices[b], vertices[a]), sub(vertices[c], vertices[a]))
        if dot(normal, normal) < 1e-18:
            problems.append("%s: degenerate triangle" % name)
    volume = sum(dot(vertices[a], cross(vertices[b], vertices[c])) for a, b, c in faces) / 6.0
    if volume <= 0:
        problems.append("%s: not wound outward (volume %g)" % (name, volume))
    for n, d in face_planes(vertices, faces):
        if any(dot(n, v) - d > 1e-9 for v in vertices):
            problems.append("%s: not convex" % name)
            break
    return problems, volume


def standing_problems(end, root, inside_any):
    """3D: a person can stand with the pelvis at `root`: a floor PELVIS_3D (+-0.05 m) below it
    and HEADROOM_3D free above it (probed every 5 mm along the vertical through the root)."""
    x, y, z = root
    floor = None
    for k in range(1, 301):
        if inside_any((x, y - 0.005 * k, z), -1e-9):
            floor = y - 0.005 * (k - 1)
            break
    problems = []
    if floor is None or abs((y - floor) - PELVIS_3D) > 0.05:
        problems.append("%s root %s: no floor %.2f m below it" % (end, root, PELVIS_3D))
    if any(inside_any((x, y + 0.005 * k, z), 0.0) for k in range(1, int(HEADROOM_3D / 0.005) + 1)):
        problems.append("%s root %s: less than %.2f m of headroom" % (end, root, HEADROOM_3D))
    return problems


def ray_parity_problems(solids, inside_any, lo, hi):
    """3D: what `clamber verify` sees. Its inside test (CollisionWorld::insideClosed) counts the
    crossings of rays from a point, each place along a ray once per facing: two triangles meeting
    at an edge the ray passes through are one crossing, two coincident faces facing opposite
    ways (solids sharing a face) are two. From free points on a grid, the count along +x must be
    even; an odd one means a solid is open or wound inconsistently where the ray meets it.
    (Before insideClosed counted per facing, coincident faces counted once: hence JUG_EMBED and
    EMBED_3D in the older scenes, harmless now.)"""
    triangles = [tuple(vertices[i] for i in face) for _, vertices, faces in solids for face in faces]
    direction = (1.0, 1.3e-4, 2.1e-4)
    problems = []

    def crossings(origin):
        hits = []
        for a, b, c in triangles:  # Moller-Trumbore
            e1, e2 = sub(b, a), sub(c, a)
            pvec = cross(direction, e2)
            det = dot(e1, pvec)
            if abs(det) < 1e-15:
                continue
            tvec = sub(origin, a)
            u = dot(tvec, pvec) / det
            if u < 0.0 or u > 1.0:
                continue
            qvec = cross(tvec, e1)
            v = dot(direction, qvec) / det
            if v < 0.0 or u + v > 1.0:
                continue
            t = dot(e2, qvec) / det
            if t > 0.0:
                hits.append((t, det > 0.0))  # det's sign: which way the face looks along the ray
        hits.sort()
        crossings, k = [], 0
        while k < len(hits):  # one place: hits within 1e-5 m; one crossing per facing there
            place = [h for h in hits[k:] if h[0] - hits[k][0] <= 1e-5]
            crossings += [hits[k][0]] * len(set(facing for _, facing in place))
            k += len(place)
        return crossings

    # One ray per (y, z) line, cast from beyond the bounds; a free point on the line sees the
    # hits ahead of it. Lines every 0.1 m in height (thin slabs), 0.5 m across; points 0.25 m apart.
    for j in range(int((hi[1] - lo[1]) / 0.1)):
        for k in range(int((hi[2] - lo[2]) / 0.5)):
            y, z = lo[1] + 0.0531 + 0.1 * j, lo[2] + 0.1723 + 0.5 * k
            hits = crossings((lo[0] - 1.0, y, z))
            for i in range(int((hi[0] - lo[0]) / 0.25)):
                p = (lo[0] + 0.1137 + 0.25 * i, y, z)
                if not inside_any(p, -0.01) and sum(1 for t in hits if t > p[0] - lo[0] + 1.0) % 2 == 1:
                    problems.append("free point %s: a +x ray crosses an odd number of faces" % fmt_vec(p))
                    if len(problems) >= 3:
                        return problems
    return problems


def verify_scene(scene):
    folder = os.path.join(MESH_DIR, scene["dir"])
    mesh_path = os.path.join(folder, scene["mesh"])
    solids = parse_obj(mesh_path)
    if scene.get("clockwise"):  # checked as the outward-wound solids it was written from
        solids = [(name, vertices, [(a, c, b) for a, b, c in faces]) for name, vertices, faces in solids]
    problems = []
    planes = {}
    triangles = 0
    lo = [math.inf] * 3
    hi = [-math.inf] * 3
    for name, vertices, faces in solids:
        solid_problems, _ = check_solid(name, vertices, faces)
        problems += solid_problems
        planes[name] = face_planes(vertices, faces)
        triangles += len(faces)
        for v in vertices:
            for k in range(3):
                lo[k], hi[k] = min(lo[k], v[k]), max(hi[k], v[k])

    with open(os.path.join(folder, "scene.json")) as handle:
        data = json.load(handle)
    if data["environment"]["mesh"] != scene["mesh"]:
        problems.append("scene.json names the wrong mesh")
    if "auto_variant" in scene:
        with open(os.path.join(folder, scene["auto_variant"])) as handle:
            variant = json.load(handle)
        if variant != dict(data, grasps="auto"):
            problems.append("%s differs from scene.json in more than its grasps" % scene["auto_variant"])
    is_2d = data["space"] == "2d"

    def inside_any(point, margin):
        return [name for name, p in planes.items() if convex_signed_distance(p, point) < -margin]

    kinds = {}
    if isinstance(data["grasps"], list):
        for index, g in enumerate(data["grasps"]):
            p = tuple(g["p"])
            kinds[g["type"]] = kinds.get(g["type"], 0) + 1
            where = "grasp %d %s at %s" % (index, g["type"], p)
            if g["type"] not in ("load", "pendent", "hybrid"):
                problems.append("%s: unknown type" % where)
            if is_2d and abs(p[2]) > 1e-12:
                problems.append("%s: not in the plane z = 0" % where)
            nearest = min(min(point_triangle_distance(p, *(vertices[i] for i in face))
                              for face in faces) for _, vertices, faces in solids)
            if nearest > SURFACE_TOLERANCE:
                problems.append("%s: %.3g m from the surface" % (where, nearest))
            inside = inside_any(p, SURFACE_TOLERANCE)
            if inside:
                problems.append("%s: inside %s" % (where, ", ".join(inside)))
            if "n" in g:
                n = g["n"]
                if abs(math.sqrt(dot(n, n)) - 1.0) > 1e-5:
                    problems.append("%s: normal is not unit length" % where)
                probe = tuple(p[k] + 1e-3 * n[k] for k in range(3))
                if inside_any(probe, 0.0):
                    problems.append("%s: normal points into a solid" % where)

    for end in ("start", "goal"):
        root = tuple(data[end]["root"])
        if is_2d and abs(root[2]) > 1e-12:
            problems.append("%s root not in the plane z = 0" % end)
        inside = inside_any(root, 0.0)
        if inside:
            problems.append("%s root %s is inside %s" % (end, root, ", ".join(inside)))
        if not is_2d and data[end].get("mode", "walk") == "walk":
            problems += standing_problems(end, root, inside_any)

    if not is_2d:
        problems += ray_parity_problems(solids, inside_any, lo, hi)

    return {"solids": len(solids), "triangles": triangles, "bounds": (lo, hi),
            "grasps": kinds, "problems": problems}


def walk_scene(name, mesh, title, solids, start, goal):
    """A 2D walking scene with automatic grasps: pelvis heights 0.9 m above the start and goal
    surfaces."""
    return {
        "dir": name, "mesh": mesh, "space": "2d", "character": "planar10", "title": title,
        "solids": solids, "grasps": "auto",
        "start": {"root": [start[0], start[1] + 0.9, 0.0], "mode": "walk"},
        "goal": {"root": [goal[0], goal[1] + 0.9, 0.0], "tolerance": 0.3},
        "voxel": 0.05,
    }


def steps2d():
    """Single rises walked over: a 0.25 m kerb, then a 0.5 m block, up and down each."""
    return walk_scene("steps2d", "steps.obj", "steps2d: a 0.25 m kerb and a 0.5 m block to step up and down",
                      [box2d("ground", -1.0, 10.0, -0.5, 0.0), box2d("kerb", 1.5, 2.7, 0.0, 0.25),
                       box2d("block", 4.0, 5.6, 0.0, 0.5)],
                      (0.3, 0.0), (8.0, 0.0))


def stairs2d():
    """A game level's stairs: three 0.4 m risers with 0.5 m treads up to a landing, three down."""
    # Built as layers, each 0.4 m course a tread narrower than the one below: side by side,
    # blocks would touch face to face, and a ray through two coincident faces (verify's
    # inside test) counts one crossing instead of two.
    solids = [box2d("ground", -1.0, 10.0, -0.5, 0.0),
              box2d("course_1", 2.0, 6.0, 0.0, 0.4),
              box2d("course_2", 2.5, 5.5, 0.4, 0.8),
              box2d("landing", 3.0, 5.0, 0.8, 1.2)]
    return walk_scene("stairs2d", "stairs.obj", "stairs2d: 0.4 m risers up to a landing and down again",
                      solids, (0.3, 0.0), (8.0, 0.0))


def rise2d():
    """A 0.8 m rise, too high for a step: hands on the top, then a knee or a high step up."""
    return walk_scene("rise2d", "rise.obj", "rise2d: a 0.8 m rise to climb onto with the hands on its top",
                      [box2d("ground", -1.0, 7.0, -0.5, 0.0), box2d("rise", 2.0, 7.0, 0.0, 0.8)],
                      (0.3, 0.0), (4.0, 0.8))


def mantle2d():
    """A 1.4 m top at chest height, a smooth face below it: press up onto the top."""
    return walk_scene("mantle2d", "mantle.obj", "mantle2d: a 1.4 m top to mantle onto from standing",
                      [box2d("ground", -1.0, 7.0, -0.5, 0.0), box2d("block", 2.0, 7.0, 0.0, 1.4)],
                      (0.3, 0.0), (4.2, 1.4))


def scramble2d():
    """A 1.2 m ridge with 45 deg flanks, too steep to walk: scramble up and down on hands and feet."""
    return walk_scene("scramble2d", "scramble.obj", "scramble2d: a ridge with 45 degree flanks",
                      [box2d("ground", -1.0, 10.0, -0.5, 0.0),
                       Prism("ridge", [(2.0, 0.0), (5.6, 0.0), (4.4, 1.2), (3.2, 1.2)])],
                      (0.3, 0.0), (7.5, 0.0))


def slopedown2d():
    """A 2.4 m bank of 42 deg from a plateau down to the ground, too steep to walk and too long
    for one crab's search: scramble down it as a crab, a leg at a time."""
    run = 2.4 / math.tan(math.radians(42.0))
    return walk_scene("slopedown2d", "slopedown.obj", "slopedown2d: down a 2.4 m bank of 42 degrees",
                      [box2d("ground", -1.0, 10.0, -0.5, 0.0),
                       Prism("plateau", [(-1.0, 0.0), (2.0 + run, 0.0), (2.0, 2.4), (-1.0, 2.4)])],
                      (0.3, 2.4), (8.0, 0.0))


def steepdown2d():
    """A 3 m bank of 54 deg from a plateau down to the ground: the crab goes on down to the
    bank's foot, where the holds' potentials rise as the slope meets the ground."""
    run = 3.0 / math.tan(math.radians(54.0))
    return walk_scene("steepdown2d", "steepdown.obj", "steepdown2d: down a 3 m bank of 54 degrees",
                      [box2d("ground", -1.0, 9.0, -0.5, 0.0),
                       Prism("plateau", [(-1.0, 0.0), (2.0 + run, 0.0), (2.0, 3.0), (-1.0, 3.0)])],
                      (0.3, 3.0), (6.5, 0.0))


def ledgedown2d():
    """A 2.4 m ledge with a smooth face: hang from its edge, then drop to the ground below."""
    return walk_scene("ledgedown2d", "ledgedown.obj", "ledgedown2d: lower off a 2.4 m ledge",
                      [box2d("ground", -1.0, 7.0, -0.5, 0.0), box2d("ledge", -1.0, 2.0, 0.0, 2.4)],
                      (0.6, 2.4), (4.0, 0.0))


class Column:
    """A convex polygon in the horizontal x-z plane, counter-clockwise seen from above (+y; with
    x to the right, +z then points up the page: an angle measured from +x towards +z turns
    clockwise), extruded over heights [y0, y1]: a solid whose plan is not a rectangle (a
    wedge-shaped tread, an octagonal newel)."""

    def __init__(self, name, polygon, y0, y1):
        self.name = name
        self.polygon = [(float(x), float(z)) for x, z in polygon]
        self.y0, self.y1 = float(y0), float(y1)
        if not self.y1 > self.y0:
            raise ValueError("%s: empty height range" % name)
        count = len(self.polygon)
        for i in range(count):
            ax, az = self.polygon[i]
            bx, bz = self.polygon[(i + 1) % count]
            cx, cz = self.polygon[(i + 2) % count]
            # Counter-clockwise seen from +y: the turn (b - a) x (c - b) points along +y.
            if (bz - az) * (cx - bx) - (bx - ax) * (cz - bz) <= 0.0:
                raise ValueError("%s: polygon is not strictly convex and counter-clockwise" % name)

    def triangles(self):
        """Vertex list and outward-wound triangles (indices into that list)."""
        count = len(self.polygon)
        vertices = [(x, self.y0, z) for x, z in self.polygon] + [(x, self.y1, z) for x, z in self.polygon]
        bottom = list(range(count))
        top = [count + i for i in range(count)]
        faces = []
        for i in range(1, count - 1):           # top faces +y: counter-clockwise from above
            faces.append((top[0], top[i], top[i + 1]))
        for i in range(1, count - 1):           # bottom faces -y: reversed
            faces.append((bottom[0], bottom[i + 1], bottom[i]))
        for i in range(count):                  # sides
            j = (i + 1) % count
            faces.append((bottom[i], bottom[j], top[j]))
            faces.append((bottom[i], top[j], top[i]))
        return vertices, faces


def spiral3d():
    """A spiral staircase: 12 wedge treads of 0.18 m rise turning 270 degrees about a newel,
    up to a quarter-circle landing 2.16 m up (issue 10, item 3)."""
    centre_x, centre_z = 4.0, 4.0
    newel, inner, outer = 0.15, 0.12, 1.4   # newel radius; treads from inside it to the outside
    steps, rise, turn = 12, 0.18, 1.5 * math.pi
    top = steps * rise                      # 2.16
    start_angle = 1.5 * math.pi             # the first tread leaves the newel towards -z
    tread = turn / steps                    # 22.5 degrees; 0.31 m deep on the 0.8 m walking line

    def at(radius, angle):
        return (centre_x + radius * math.cos(angle), centre_z + radius * math.sin(angle))

    solids = [box3d("floor", 0.0, 8.0, -0.2, 0.0, 0.0, 8.0)]
    # Plans run towards decreasing angle: counter-clockwise seen from above (Column).
    solids.append(Column("newel", [at(newel, -2.0 * math.pi * k / 8) for k in range(8)], 0.0, top - 0.2))
    # Each tread a slab one rise thick: tread i spans heights [rise (i-1), rise i] over its
    # angle, so consecutive treads meet along one edge only and the stair is open below, as a
    # spiral stair is. Its plan: the inner chord, then the outer arc in two chords.
    for i in range(1, steps + 1):
        a0 = start_angle + tread * (i - 1)
        a1 = a0 + tread
        plan = [at(inner, a1), at(outer, a1), at(outer, 0.5 * (a0 + a1)), at(outer, a0), at(inner, a0)]
        solids.append(Column("tread_%02d" % i, plan, rise * (i - 1), rise * i))
    # The landing: the quarter left by the 270 degree turn (x < 4, z < 4) and the floor beyond it,
    # a slab whose top is the last tread's; its corner sits on the newel.
    solids.append(box3d("landing", 0.5, centre_x, top - 0.2, top, 0.5, centre_z))
    # Angles increase from +x towards +z: at 1.5 pi the first tread points to -z, so the walk
    # up turns counter-clockwise seen from above with x right and z down the page.
    return {
        "dir": "spiral3d", "mesh": "spiral.obj", "space": "3d", "character": "humanoid",
        "title": "spiral3d: a spiral staircase, 12 treads of 0.18 m over 270 degrees, to a landing",
        "solids": solids, "grasps": "auto",
        "start": {"root": [4.6, PELVIS_3D, 1.6], "mode": "walk"},
        "goal": {"root": [1.5, top + PELVIS_3D, 1.5], "tolerance": 0.3},
        "voxel": 0.05,
    }


def risers3d():
    """A game level's stairs in 3D: three 0.4 m risers with 0.5 m treads up to a 1.2 m landing
    and three down again, 2 m wide, between two walls (issue 10, item 3)."""
    rise, run, steps, width = 0.4, 0.5, 3, 2.0
    z0, z1 = 1.0, 1.0 + width
    up_x0 = 2.0                              # first nosing of the flight up
    landing_x0 = up_x0 + run * steps         # 3.5
    landing_x1 = landing_x0 + 1.5            # 5.0
    top = rise * steps                       # 1.2
    solids = [
        box3d("floor", 0.0, 9.0, -0.2, 0.0, 0.0, 4.0),
        box3d("wall_south", 0.0, 9.0, 0.0, 2.8, 0.0, z0),
        box3d("wall_north", 0.0, 9.0, 0.0, 2.8, z1, 4.0),
        box3d("landing", landing_x0, landing_x1, 0.0, top, z0, z1),
    ]
    solids += stair_slabs("up_step", up_x0, 0.0, rise, run, steps, "+x", z0, z1, EMBED_3D)
    # The flight down mirrors stair_slabs: slab i (1 lowest) runs from inside the landing to
    # its nosing, so again no two solids share a vertical face.
    for i in range(1, steps + 1):
        nosing = landing_x1 + run * (steps - i + 1)
        solids.append(box3d("down_step_%02d" % i, landing_x1 - EMBED_3D, nosing, rise * (i - 1), rise * i, z0, z1))
    middle = 0.5 * (z0 + z1)
    return {
        "dir": "risers3d", "mesh": "risers.obj", "space": "3d", "character": "humanoid",
        "title": "risers3d: a game level's 0.4 m risers up to a landing and down again, between walls",
        "solids": solids, "grasps": "auto",
        "start": {"root": [0.8, PELVIS_3D, middle], "mode": "walk"},
        "goal": {"root": [8.0, PELVIS_3D, middle], "tolerance": 0.3},
        "voxel": 0.05,
    }
def scrambleup2d():
    """A 45 deg bank up to a 1 m plateau, too steep to walk: scramble up it on hands and feet."""
    return walk_scene("scrambleup2d", "scrambleup.obj", "scrambleup2d: a 45 degree bank up to a plateau",
                      [box2d("ground", -1.0, 8.0, -0.5, 0.0),
                       Prism("plateau", [(2.0, 0.0), (8.0, 0.0), (8.0, 1.0), (3.0, 1.0)])],
                      (0.3, 0.0), (5.5, 1.0))


# climbwall3d's jugs stand out further than the 2D ones: the humanoid's foot points at the wall,
# and a sole on a jug's outer edge needs its toe (0.17 m on, 0.03 m round) clear of the face.
CLIMB3D_JUG_DEPTH = 0.22


def climbwall3d():
    """A climbing wall in 3D whose holds are geometry (automatic grasps): jugs bolted to the
    face x = 1 every 0.35 m up, rows alternating between a pair to the sides and one in the
    middle, the route drifting 0.3 m to +z on
    its way up (a climber traverses as well as climbs), other routes' jugs off to both sides,
    then the top-out onto the wall's top, a 2.5 m deep ledge 2.45 m up, to walk on."""
    face_x, wall_top = 1.0, 2.45
    solids = [
        box3d("ground", -2.0, 5.0, -0.5, 0.0, -2.0, 2.0),
        box3d("wall", face_x, 3.5, 0.0, wall_top, -2.0, 2.0),
    ] + climbwall3d_jugs(face_x)
    return {
        "dir": "climbwall3d", "mesh": "climbwall3d.obj", "space": "3d", "character": "humanoid",
        "title": "climbwall3d: a climbing wall of modelled jugs and a top-out onto a ledge",
        "solids": solids, "grasps": "auto",
        "start": {"root": [0.2, PELVIS_3D, 0.0], "mode": "walk"},
        "goal": {"root": [2.4, wall_top + PELVIS_3D, 0.3], "tolerance": 0.3},
        "voxel": 0.05,
    }


def climbwall3d_jugs(face_x):
    """climbwall3d's jugs on a face x = face_x standing on ground at y = 0: the route's (rows
    0.35 m apart from 0.35 m up, drifting to +z) and other routes' to its sides."""
    solids = []
    profiles = ("box", "wedge")
    for i, top in enumerate((0.35, 0.70, 1.05, 1.40, 1.75, 2.10)):
        centre = 0.06 * i
        # Rows alternate between a pair of jugs to the sides and one in the middle, so no jug
        # stands straight above another: a knee over a foothold has room. Each is at least
        # 0.3 m wide: whatever the drift, a toe (0.10 m) fits around a point of the 0.2 m
        # lattice of automatic grasps on it.
        if i % 2 == 0:
            solids.append(jug("route_jug_%d_left" % (i + 1), face_x, top, centre - 0.52, centre - 0.22,
                              profiles[i % 2], CLIMB3D_JUG_DEPTH))
            solids.append(jug("route_jug_%d_right" % (i + 1), face_x, top, centre + 0.22, centre + 0.52,
                              profiles[(i + 1) % 2], CLIMB3D_JUG_DEPTH))
        else:
            solids.append(jug("route_jug_%d_middle" % (i + 1), face_x, top, centre - 0.17, centre + 0.17,
                              profiles[i % 2], CLIMB3D_JUG_DEPTH))
    # Holds of other routes, well to the sides of this one.
    others = [(0.55, 0.80, 1.05, "wedge"), (0.90, -1.10, -0.80, "box"), (1.25, 0.95, 1.25, "box"),
              (1.60, -0.95, -0.65, "wedge"), (1.95, 0.85, 1.15, "wedge"), (2.20, -1.30, -1.00, "box")]
    for i, (top, z0, z1, profile) in enumerate(others):
        solids.append(jug("other_jug_%d" % (i + 1), face_x, top, z0, z1, profile, CLIMB3D_JUG_DEPTH))
    return solids


def boulder2d():
    """A rounded boulder 0.45 m high (half an ellipse 1 m across and 0.65 m high, sunk 0.2 m
    into the ground, in 10 facets): its steep flanks give friction holds below step height, and
    it is stepped over, hands free, not scrambled over."""
    arc = [(2.6 + 0.5 * math.cos(math.pi * k / 10), -0.2 + 0.65 * math.sin(math.pi * k / 10)) for k in range(11)]
    return walk_scene("boulder2d", "boulder.obj", "boulder2d: step over a rounded 0.45 m boulder",
                      [box2d("ground", -1.0, 7.0, -0.5, 0.0), Prism("boulder", arc)],
                      (0.3, 0.0), (5.2, 0.0))


def lowerdown2d():
    """A 1.3 m ledge with a smooth face, deeper than a walking step down: sit on its edge, hands
    on the top beside the hips, slide off and lower onto the ground below."""
    return walk_scene("lowerdown2d", "lowerdown.obj", "lowerdown2d: lower off a 1.3 m ledge",
                      [box2d("ground", -1.0, 7.0, -0.5, 0.0), box2d("ledge", -1.0, 2.0, 0.0, 1.3)],
                      (0.6, 1.3), (4.0, 0.0))


def rocktop2d():
    """A rounded rock 1.16 m high (an ellipse 1.7 m across and 1.2 m high in 24 facets, sunk
    4 cm into the ground, its lower half undercut): no edge sharp enough for a hand hold and no
    foothold on its flanks, so the hands go on its rounded top and the walker presses up onto it."""
    outline = [(3.0 + 0.85 * math.cos(2 * math.pi * k / 24), 0.56 + 0.6 * math.sin(2 * math.pi * k / 24)) for k in range(24)]
    return walk_scene("rocktop2d", "rocktop.obj", "rocktop2d: stand on top of a rounded 1.16 m rock",
                      [box2d("ground", -1.0, 7.0, -0.5, 0.0), Prism("rock", outline)],
                      (0.3, 0.0), (3.0, 1.16))


def gap2d():
    """A trench 0.85 m wide and 2 m deep (too deep to step or drop into): a stride across it,
    longer than a walking step on flat ground (stepLength 0.8 m) and beyond a standing leg's
    reach from the near rim."""
    return walk_scene("gap2d", "gap.obj", "gap2d: stride over a 0.85 m gap",
                      [box2d("ground", -1.0, 8.0, -0.5, 0.0), box2d("near", -1.0, 3.0, 0.0, 2.0),
                       box2d("far", 3.85, 8.0, 0.0, 2.0)],
                      (0.6, 2.0), (6.0, 2.0))


# bars3d's monkey bars: rungs across the way (along z), between two side rails, at a height the
# humanoid reaches standing (its straight arm reaches 2.0 m with the pelvis 0.9 m up).
BARS3D_RUNG_Y = 2.005          # rung axis; its underside, where a hand hangs, is 1.98 m up
BARS3D_RUNG_RADIUS = 0.025
BARS3D_RUNG_SPACING = 0.375


def bars3d():
    """Monkey bars in 3D (issue 11, swinging): a platform, a 2.5 m pit no one steps across, monkey
    bars over it (round rungs 0.375 m apart, 1.98 m up, the first over the platform where the
    walker stands, the last over the landing) and a landing 0.4 m lower than the platform, to
    drop onto and walk on."""
    pit_x0, pit_x1, pit_floor, landing_top = 1.0, 3.5, -1.8, -0.4
    first_rung, rungs = 0.55, 11
    solids = [
        box3d("platform", -1.5, pit_x0, pit_floor - 0.2, 0.0, -1.5, 1.5),
        box3d("pit_floor", pit_x0 - EMBED_3D, pit_x1 + EMBED_3D, pit_floor - 0.2, pit_floor, -1.5, 1.5),
        box3d("landing", pit_x1, 7.0, pit_floor - 0.2, landing_top, -1.5, 1.5),
    ] + monkey_bars(first_rung, rungs, 0.0, landing_top)
    return {
        "dir": "bars3d", "mesh": "bars3d.obj", "space": "3d", "character": "humanoid",
        "title": "bars3d: monkey bars over a 2.5 m pit, from a platform to a lower landing",
        "solids": solids, "grasps": "auto",
        "start": {"root": [first_rung - 0.1, PELVIS_3D, 0.0], "mode": "walk"},
        "goal": {"root": [5.6, landing_top + PELVIS_3D, 0.0], "tolerance": 0.3},
        "voxel": 0.05,
    }


def monkey_bars(first_rung, rungs, start_floor, end_floor, rail_z=0.45, rail_beyond=0.6, rail_back=0.25):
    """bars3d's monkey bars along +x: `rungs` round rungs BARS3D_RUNG_SPACING apart from x =
    first_rung, their axes BARS3D_RUNG_Y above the floor at the start (y = start_floor), between
    two side rails rail_z to either side, from rail_back before the first rung on to rail_beyond
    past the last, on posts standing on the floors at either end (end_floor at the far one)."""
    rail_x0 = first_rung - rail_back
    rail_x1 = first_rung + BARS3D_RUNG_SPACING * (rungs - 1) + rail_beyond  # bars3d: the posts clear of the arms after the drop
    rail_half = 0.025
    post_half = 0.03
    rung_y = start_floor + BARS3D_RUNG_Y
    solids = []
    y0, y1 = rung_y - rail_half, rung_y + rail_half
    for side, z in (("left", -rail_z), ("right", rail_z)):
        solids.append(box3d("rail_%s" % side, rail_x0, rail_x1, y0, y1, z - rail_half, z + rail_half))
        # Posts from the floors up into the rails (embedded, so no two solids share a face).
        for end, x, floor in (("start", rail_x0 + post_half, start_floor), ("end", rail_x1 - post_half, end_floor)):
            solids.append(box3d("post_%s_%s" % (end, side), x - post_half, x + post_half, floor - EMBED_3D,
                                y0 + EMBED_3D, z - post_half, z + post_half))
    # Rungs: 12-sided prisms along z whose ends sit inside the rails.
    for i in range(rungs):
        x = first_rung + BARS3D_RUNG_SPACING * i
        section = [(x + BARS3D_RUNG_RADIUS * math.cos(2 * math.pi * (k + 0.5) / 12),
                    rung_y + BARS3D_RUNG_RADIUS * math.sin(2 * math.pi * (k + 0.5) / 12)) for k in range(12)]
        solids.append(Prism("rung_%02d" % (i + 1), section, -rail_z, rail_z))
    return solids


def course3d():
    """The paper's Figure 1 course given depth (issue 11): along +x in a corridor 3 m wide, a
    0.4 m hill (22 degree flanks), a tunnel 0.9 m high to crawl through, climbwall3d's wall of jugs and its 2.45 m
    top-out onto a ledge, bars3d's monkey bars from the ledge over a 2.5 m pit, and a landing
    0.4 m lower than the ledge where the goal is."""
    half, wall_height, side = 1.5, 2.4, 0.2
    # The hill's flanks rise 0.4 m over 1.0 m (22 degrees, as course2d's: walked up with the
    # trailing heel lifted, docs/walk3d.md "Up a steep slope").
    hill_x0, hill_x1, hill_top, hill_flank = 1.1, 5.1, 0.4, 1.0
    tunnel_x0, tunnel_x1, tunnel_roof = 6.5, 9.5, 0.9
    face_x, wall_top, ledge_x1 = 12.0, 2.45, 14.5
    pit_x1, landing_top = 17.0, 2.05
    solids = [
        box3d("ground", -1.0, 22.0, -0.5, 0.0, -half - side, half + side),
        box3d("wall_south", -1.0, face_x + EMBED_3D, 0.0, wall_height, -half - side, -half),
        box3d("wall_north", -1.0, face_x + EMBED_3D, 0.0, wall_height, half, half + side),
        Prism("hill", [(hill_x0, -EMBED_3D), (hill_x1, -EMBED_3D), (hill_x1 - hill_flank, hill_top),
                       (hill_x0 + hill_flank, hill_top)], -half, half),
        box3d("tunnel_block", tunnel_x0, tunnel_x1, tunnel_roof, wall_height, -half, half),
        box3d("climbing_wall", face_x, ledge_x1, 0.0, wall_top, -half - side, half + side),
        box3d("landing", pit_x1, 22.0, 0.0, landing_top, -half - side, half + side),
    ] + climbwall3d_jugs(face_x) + monkey_bars(ledge_x1 - 0.45, 11, wall_top, landing_top)
    return {
        "dir": "course3d", "mesh": "course3d.obj", "space": "3d", "character": "humanoid",
        "title": "course3d: the Figure 1 course in 3D (hill, tunnel, climbing wall, monkey bars, landing)",
        "solids": solids, "grasps": "auto",
        "start": {"root": [0.5, PELVIS_3D, 0.0], "mode": "walk"},
        "goal": {"root": [20.0, landing_top + PELVIS_3D, 0.0], "tolerance": 0.3},
        "voxel": 0.05,
    }


def slope3d():
    """A 25 degree ramp 1.4 m high off a floor, 2 m wide (issue 10, item 3), the goal on its
    level top 0.8 m past the crest: both feet flat on the ramp need about 46 degrees of ankle
    dorsiflexion where the humanoid has 38, so it is walked up with the trailing heel lifted,
    then over the crest onto level ground (docs/walk3d.md, "Up a steep slope")."""
    slope, top, width = math.radians(25.0), 1.4, 2.0
    foot_x = 2.0                                   # where the ramp leaves the floor
    crest_x = foot_x + top / math.tan(slope)       # 5.0
    end_x = crest_x + 1.6
    goal_x = crest_x + 0.8                         # on the level top, halfway along it
    solids = [
        box3d("floor", 0.0, end_x, -0.2, 0.0, 0.0, width),
        # The ramp: its slope rises from inside the floor (EMBED_3D below it), its far end and
        # top are the landing.
        Prism("ramp", [(foot_x - EMBED_3D / math.tan(slope), -EMBED_3D), (end_x, -EMBED_3D), (end_x, top),
                       (crest_x, top)], 0.0, width),
    ]
    middle = 0.5 * width
    return {
        "dir": "slope3d", "mesh": "slope3d.obj", "space": "3d", "character": "humanoid",
        "title": "slope3d: a 25 degree ramp 1.4 m high, walked up",
        "solids": solids, "grasps": "auto",
        "start": {"root": [0.8, PELVIS_3D, middle], "mode": "walk"},
        "goal": {"root": [goal_x, top + PELVIS_3D, middle], "tolerance": 0.3},
        "voxel": 0.05,
    }


def ledgehang3d():
    """Hanging from a ledge's lip (issue 11, item 2): bars3d's platform, pit and landing, and
    over them, along the way, a slab 0.3 m thick jutting 0.8 m out from a wall at the side, its
    underside 1.98 m above the platform (a standing reach, as bars3d's rungs): no rung, no
    foothold across the pit; the humanoid hangs from the slab's lip, the edge of its underside,
    and traverses it hand beside hand, facing the slab, then drops onto the landing."""
    pit_x0, pit_x1, pit_floor, landing_top = 1.0, 3.5, -1.8, -0.4
    lip_z, wall_z, slab_bottom, slab_top = 0.2, 1.0, 1.98, 2.28
    slab_x0, slab_x1 = -0.35, 4.35
    solids = [
        box3d("platform", -1.5, pit_x0, pit_floor - 0.2, 0.0, -1.5, wall_z + EMBED_3D),
        box3d("pit_floor", pit_x0 - EMBED_3D, pit_x1 + EMBED_3D, pit_floor - 0.2, pit_floor, -1.5, wall_z + EMBED_3D),
        box3d("landing", pit_x1, 7.0, pit_floor - 0.2, landing_top, -1.5, wall_z + EMBED_3D),
        # The wall the slab juts from, standing at the scene's side on all three floors.
        box3d("side_wall", -1.5, 7.0, pit_floor - 0.2, slab_top + 0.4, wall_z, wall_z + 0.3),
        box3d("slab", slab_x0, slab_x1, slab_bottom, slab_top, lip_z, wall_z + EMBED_3D),
    ]
    return {
        "dir": "ledgehang3d", "mesh": "ledgehang3d.obj", "space": "3d", "character": "humanoid",
        "title": "ledgehang3d: a slab's lip over a 2.5 m pit, traversed hanging, to a lower landing",
        "solids": solids, "grasps": "auto",
        "start": {"root": [0.2, PELVIS_3D, 0.0], "mode": "walk"},
        "goal": {"root": [5.6, landing_top + PELVIS_3D, 0.0], "tolerance": 0.3},
        "voxel": 0.05,
    }


def above_plane(vertices, face, other):
    """How far vertex `other` lies above the plane of `face` (outward), corners as written."""
    a, b, c = ([float(fmt(x)) for x in vertices[k]] for k in face)
    normal = cross(sub(b, a), sub(c, a))
    return dot(normal, sub([float(fmt(x)) for x in vertices[other]], a))


class Ellipsoid:
    """An ellipsoid centred at `centre` with semi-axes `radii` (x, y, z), cut flat at heights y0
    and y1 (y0 < centre's y < y1), faceted in `rings` bands of `segments` facets around: a
    rounded boulder, convex and closed, its flanks undercut below the centre's height."""

    def __init__(self, name, centre, radii, y0, y1, rings=10, segments=16):
        self.name, self.centre, self.radii = name, centre, radii
        self.y0, self.y1, self.rings, self.segments = float(y0), float(y1), rings, segments
        if not self.y0 < centre[1] < self.y1 < centre[1] + radii[1]:
            raise ValueError("%s: cut heights must enclose the centre, within the ellipsoid" % name)

    def triangles(self):
        """Vertex list and outward-wound triangles (indices into that list)."""
        cx, cy, cz = self.centre
        rx, ry, rz = self.radii
        n = self.segments
        vertices = []
        for k in range(self.rings + 1):
            y = self.y0 + (self.y1 - self.y0) * k / self.rings
            r = math.sqrt(max(0.0, 1.0 - ((y - cy) / ry) ** 2))
            for i in range(n):
                a = 2.0 * math.pi * i / n
                vertices.append((cx + rx * r * math.cos(a), y, cz - rz * r * math.sin(a)))
        faces = []
        for k in range(self.rings):           # bands: counter-clockwise seen from outside
            for i in range(n):
                j = (i + 1) % n
                a, b, c, d = k * n + i, k * n + j, (k + 1) * n + j, (k + 1) * n + i
                # The quad is planar, but not once its corners are written rounded: split it
                # along the diagonal that keeps the written solid convex.
                split = [(a, b, c), (a, c, d)]
                if above_plane(vertices, (a, b, c), d) > 0.0 or above_plane(vertices, (a, c, d), b) > 0.0:
                    split = [(a, b, d), (b, c, d)]
                faces.extend(split)
        top = self.rings * n
        for i in range(1, n - 1):              # top cap faces +y, bottom cap -y
            faces.append((top, top + i, top + i + 1))
            faces.append((0, i + 1, i))
        return vertices, faces


def boulder3d():
    """A rounded boulder 1.4 m high in 3D (issue 11, item 3): a faceted ellipsoid 2.0 x 1.9 x
    1.8 m, its top cut flat at 1.4 m and sunk 0.1 m into the ground, its flanks undercut below
    0.55 m: no edge sharp enough for a hand hold and no foothold below its top, so it is
    scrambled up on friction holds, hands on its top (docs/climb3d.md, "3D scrambling")."""
    centre_x, top = 3.0, 1.4
    solids = [
        box3d("ground", -1.0, 7.0, -0.2, 0.0, -2.0, 2.0),
        Ellipsoid("boulder", (centre_x, 0.55, 0.0), (1.0, 0.95, 0.9), -0.1, top, rings=10, segments=16),
    ]
    return {
        "dir": "boulder3d", "mesh": "boulder3d.obj", "space": "3d", "character": "humanoid",
        "title": "boulder3d: scramble onto a rounded boulder 1.4 m high",
        "solids": solids, "grasps": "auto",
        "start": {"root": [0.0, PELVIS_3D, 0.0], "mode": "walk"},
        "goal": {"root": [centre_x + 0.1, top + PELVIS_3D, 0.0], "tolerance": 0.3},
        "voxel": 0.05,
    }


def deepdrop2d():
    """A 1.85 m ledge with a smooth face, deeper than a step-off with a fall that 30 fps keeps
    within 0.10 m a frame (about 1.6 m): the step-off ends in a fall of about 0.9 m, planned at
    60 fps."""
    return walk_scene("deepdrop2d", "deepdrop.obj", "deepdrop2d: step off a 1.85 m ledge, fall about 0.9 m",
                      [box2d("ground", -1.0, 7.0, -0.5, 0.0), box2d("ledge", -1.0, 2.0, 0.0, 1.85)],
                      (0.6, 1.85), (4.0, 0.0))


def ledgedown3d():
    """Lowering off a smooth ledge in 3D (issues 9 and 11): ledgedown2d's 2.4 m ledge given
    depth, its face x = 2 without a hold, the start on the top and the goal on the ground
    beyond. Too high to step off, no holds to climb down: the humanoid turns its back to the
    drop, hands on the rim, hangs facing the wall and drops the rest (docs/climb3d.md, "3D
    lowering off a ledge")."""
    face_x, top = 2.0, 2.4
    solids = [
        box3d("ground", -1.0, 7.0, -0.5, 0.0, -2.0, 2.0),
        box3d("ledge", -1.0, face_x, 0.0, top, -2.0, 2.0),
    ]
    return {
        "dir": "ledgedown3d", "mesh": "ledgedown3d.obj", "space": "3d", "character": "humanoid",
        "title": "ledgedown3d: lower off a 2.4 m smooth ledge, hang and drop",
        "solids": solids, "grasps": "auto",
        "start": {"root": [0.6, top + PELVIS_3D, 0.0], "mode": "walk"},
        "goal": {"root": [4.0, PELVIS_3D, 0.0], "tolerance": 0.3},
        "voxel": 0.05,
    }


def ledgecw3d():
    """ledgedown3d's ledge with every face wound clockwise (each normal into the solid), as
    Quake III levels store their faces (the 3D corpus's OpenArena scenes): the only way down
    is still lowering off the rim, which needs the rim's hybrid holds, which need the faces
    oriented by free space as whole solids (geometry/Orientation.h; docs/corpus3d.md)."""
    scene = ledgedown3d()
    scene.update({"dir": "ledgecw3d", "mesh": "ledgecw3d.obj", "clockwise": True,
                  "title": "ledgecw3d: ledgedown3d's 2.4 m ledge wound clockwise: lower off, hang and drop"})
    return scene


def barswall3d(rung_to_face=0.75):
    """Monkey bars straight onto a climbing wall (issue 11, item 2: swing -> climb): bars3d's
    platform and monkey bars (7 rungs) over a pit 1.5 m deep (a drop of 1.4 m from the last
    rung, more than a drop may be) that reaches the foot of a wall of climbwall3d's jugs, its
    face 0.75 m beyond the last rung, and climbwall3d's top-out onto a ledge, where the goal is.
    Nothing to drop onto: from the last rung the feet go onto the wall's jugs, then the hands
    (docs/swing3d.md, "3D: from the bars onto a wall")."""
    pit_x0, pit_floor, wall_top = 1.0, -1.5, 2.45
    first_rung, rungs = 0.55, 7
    # The last rung 0.75 m out from the face: from there the hanging feet reach the first row
    # of jugs with the legs nearly straight, hips bent. (tests/barswall_scenes.py builds it
    # with the rung 0.45 and 0.6 m out, where the climb starts with the body past the rung.)
    face_x = first_rung + BARS3D_RUNG_SPACING * (rungs - 1) + rung_to_face
    # The rails run on 0.1 m into the wall, which holds their far end (no posts in the pit),
    # wide of every jug (1.3 m to either side) so that the arms climb up between them.
    bars = [solid for solid in monkey_bars(first_rung, rungs, 0.0, 0.0, rail_z=1.3, rail_beyond=rung_to_face + 0.1)
            if not solid.name.startswith("post_end")]
    jugs = climbwall3d_jugs(face_x)
    solids = [
        box3d("platform", -1.5, pit_x0, pit_floor - 0.2, 0.0, -1.5, 1.5),
        box3d("pit_floor", pit_x0 - EMBED_3D, face_x + EMBED_3D, pit_floor - 0.2, pit_floor, -1.5, 1.5),
        box3d("wall", face_x, face_x + 2.5, pit_floor - 0.2, wall_top, -1.5, 1.5),
    ] + bars + jugs
    return {
        "dir": "barswall3d", "mesh": "barswall3d.obj", "space": "3d", "character": "humanoid",
        "title": "barswall3d: monkey bars over a pit onto a climbing wall of jugs and its top-out",
        "solids": solids, "grasps": "auto",
        "start": {"root": [first_rung - 0.1, PELVIS_3D, 0.0], "mode": "walk"},
        "goal": {"root": [face_x + 1.4, wall_top + PELVIS_3D, 0.3], "tolerance": 0.3},
        "voxel": 0.05,
    }


class SwappedXZ:
    """A solid mirrored across the plane x = z (x and z exchanged), shifted by (dx, 0, dz):
    bars3d's bars along +x laid along +z. A mirror turns the winding: faces reversed."""

    def __init__(self, solid, dx, dz):
        self.name, self.solid, self.dx, self.dz = solid.name, solid, dx, dz

    def triangles(self):
        vertices, faces = self.solid.triangles()
        return ([(z + self.dx, y, x + self.dz) for x, y, z in vertices],
                [(a, c, b) for a, b, c in faces])


def wallbars3d():
    """Climb -> swing with no walk between (issue 11, item 2): climbwall3d's face of jugs at x = 1
    (but its top one) on a wall too high to top out (3.2 m, no edge in reach), and bars3d's
    monkey bars along +z, the middle of their rungs 0.45 m out from the face (the rungs run into
    it), the first rung's underside 2.10 m up (out of a standing reach, 0.35 m above the top
    row of jugs), over a 2.5 m pit beside the wall to a landing 0.3 m lower (the drop, 0.44 m, within what 30 fps shows at g: FreeFall.h). The only way: up
    the wall, onto the first rung, hand over hand, the drop."""
    face_x, wall_top, pit_z0, pit_z1, pit_floor, landing_top = 1.0, 3.2, 1.0, 3.5, -1.8, -0.3
    first_rung, rungs, bars_x, bars_floor = 0.45, 11, 0.55, 0.12
    # Not the route's top jug (it would be under the first rung) nor the other routes' jugs
    # under the bars (a hanging arm would meet them).
    jugs = [j for j in climbwall3d_jugs(face_x) if j.name != "route_jug_6_middle" and j.z0 < 0.7]
    solids = [
        box3d("ground", -1.5, face_x + EMBED_3D, pit_floor - 0.2, 0.0, -1.5, pit_z0),
        box3d("pit_floor", -1.5, face_x + EMBED_3D, pit_floor - 0.2, pit_floor, pit_z0 - EMBED_3D, pit_z1 + EMBED_3D),
        box3d("landing", -1.5, face_x + EMBED_3D, pit_floor - 0.2, landing_top, pit_z1, 6.0),
        box3d("wall", face_x, face_x + 0.3, pit_floor - 0.2, wall_top, -1.5, 6.0),
    ] + jugs
    # The bars, built along +x and laid along +z, the rails from behind the climb's start (their
    # posts there clear of the climber), the near rail along the face.
    solids += [SwappedXZ(b, bars_x, 0.0) for b in monkey_bars(first_rung, rungs, bars_floor, landing_top, rail_back=1.75)]
    return {
        "dir": "wallbars3d", "mesh": "wallbars3d.obj", "space": "3d", "character": "humanoid",
        "title": "wallbars3d: up a wall of jugs straight onto monkey bars over a pit, to a lower landing",
        "solids": solids, "grasps": "auto",
        "start": {"root": [0.2, PELVIS_3D, 0.0], "mode": "walk"},
        "goal": {"root": [bars_x, landing_top + PELVIS_3D, 5.0], "tolerance": 0.3},
        "voxel": 0.05,
    }
def roundrock2d():
    """A rounded rock 1.45 m high to climb over (an ellipse 2.6 m across and 1.6 m high in 32
    facets, sunk 0.15 m into the ground; issue 9, the corpus's rock-1.5): its widest point is at
    0.65 m with the lower half undercut, so there is no step onto it and no edge sharp enough for
    a hand hold; its upper flanks rise at a slope one stands on (under 35 deg above 1.18 m) to the
    top, so no two holds lie level with the hands on the flank. Up: hands on the flank, a press-up,
    the feet onto the flank that rises on beyond the hands. Down: the far lip bulges 0.3 m out
    below the last foothold, so the step-off's fall line lies beyond the bulge."""
    outline = [(4.0 + 1.3 * math.cos(2 * math.pi * k / 32), 0.65 + 0.8 * math.sin(2 * math.pi * k / 32)) for k in range(32)]
    return walk_scene("roundrock2d", "roundrock.obj", "roundrock2d: climb over a rounded 1.45 m rock",
                      [box2d("ground", -1.0, 9.0, -0.5, 0.0), Prism("rock", outline)],
                      (0.3, 0.0), (7.8, 0.0))
def undercut2d():
    """A faceted boulder 0.85 m high whose far side is undercut (issue 9, the fresh set's blob):
    a 30 deg ramp up its near side to a top that falls away at 13 and 33 deg to its far rim, then
    a 72 deg face out to its widest point 0.4 m up, from which it curves back under to the ground
    0.6 m in. The drop from the far rim (about 0.7 m) is less than a leg, but the bulge below it
    is in the way of a walking step down and its faces are too steep for hands and feet (no
    friction hold): the step-off past the lip is the only way down."""
    far = [(3.0, -0.05), (3.45, 0.12), (3.62, 0.40), (3.55, 0.62), (3.30, 0.78), (3.0, 0.85), (2.8, 0.85)]
    base = (2.8 - (0.85 + 0.02) / math.tan(math.radians(30)), -0.02)
    return walk_scene("undercut2d", "undercut.obj", "undercut2d: over a boulder whose far side is undercut",
                      [box2d("ground", -1.0, 7.0, -0.5, 0.0), Prism("boulder", far + [base])],
                      (0.3, 0.0), (5.6, 0.0))


def vault2d():
    """A thin wall 0.65 m high and 5 cm thick on flat ground (issue 9, the second fresh set's
    machined joint): its top is too narrow to stand on (no foothold), too high to step over with
    a foot on each side (a planar leg's knee folds one way only), and the ground goes on beyond
    it: hands on the top and over it, feet never on it."""
    return walk_scene("vault2d", "vault.obj", "vault2d: over a thin wall 0.65 m high",
                      [box2d("ground", -1.0, 6.0, -0.5, 0.0), box2d("wall", 2.0, 2.05, -0.02, 0.65)],
                      (0.3, 0.0), (4.0, 0.0))
def knob2d():
    """A rock 0.62 m high with no foothold on it but its crest (issue 9, the second fresh set's
    bunny, elephant and star): flanks at 65-70 deg, steeper than the friction cone (no friction
    hold), up to a top rounded over 7 cm each side, too short for a foot's length on the lattice
    (no load point) and turning by 90 deg across a hand's width (a pendent rim facing straight
    up: a crest). The holds on the ground either side are 1 m apart, more than a step. The
    only way over: a foot on the crest (a high step), the other leg swung over to the ground
    beyond, and down."""
    right = [(0.0, 0.62), (0.035, 0.605), (0.07, 0.57), (0.14, 0.42), (0.22, 0.22), (0.28, 0.05), (0.30, -0.05)]
    outline = [(2.6 + x, z) for x, z in reversed(right)] + [(2.6 - x, z) for x, z in right[1:]]  # counter-clockwise
    return walk_scene("knob2d", "knob.obj", "knob2d: over a 0.62 m rock by its crest",
                      [box2d("ground", -1.0, 6.0, -0.5, 0.0), Prism("knob", outline)],
                      (0.3, 0.0), (5.0, 0.0))


def thinrock2d():
    """A narrow rock 0.76 m high and 0.46 m wide on flat ground (issue 9, the fourth fresh set's
    homer and cactus): near-vertical sides up to a top rounded over 7 cm each side (a crest, no
    load point) 0.76 m up: higher than a step, within what a leg reaches with the hip flexed.
    The person's way: a foot up onto the crest, the other leg swung over to the ground beyond,
    and down."""
    right = [(0.0, 0.76), (0.035, 0.745), (0.07, 0.71), (0.17, 0.6), (0.21, 0.45), (0.23, -0.05)]
    outline = [(2.6 + x, z) for x, z in reversed(right)] + [(2.6 - x, z) for x, z in right[1:]]  # counter-clockwise
    return walk_scene("thinrock2d", "thinrock.obj", "thinrock2d: over a narrow 0.76 m rock by its crest",
                      [box2d("ground", -1.0, 6.0, -0.5, 0.0), Prism("thinrock", outline)],
                      (0.3, 0.0), (5.0, 0.0))

def roofrock2d():
    """A block 1.4 m wide with a peaked roof to climb over (issue 9, the fresh set's
    icosahedron): vertical sides 1.1 m high (no hold on them, too high to step up), a roof
    rising at 21 deg from each eave to a ridge 0.27 m higher, the eaves too sharp for a foot
    (hybrid rims: hand holds). Only the holds near each eave lie level with the near one, so
    the feet need the roof's holds over the ridge to stand up behind the hands. Up: hands on
    the roof, a press-up, the feet onto the roof; over the ridge; a step-off from the far eave."""
    x0, x1, foot, eave, ridge = 2.0, 3.4, 0.25, 1.1, 1.1 + 0.7 * math.tan(math.radians(21))
    middle = 0.5 * (x0 + x1)
    outline = [(middle, -0.02), (x1, foot), (x1, eave), (middle, ridge), (x0, eave), (x0, foot)]  # counter-clockwise
    return walk_scene("roofrock2d", "roofrock.obj", "roofrock2d: over a 1.1 m block with a peaked roof",
                      [box2d("ground", -1.0, 7.0, -0.5, 0.0), Prism("roofrock", outline)],
                      (0.3, 0.0), (5.6, 0.0))


def capital2d():
    """A goal beside a pillar whose capital overhangs a notch (issue 9, OpenArena's
    h2-oa-drop-1.8 in small): the floor stops 0.2 m short of a 0.4 m shaft, 0.15 m above the
    ground it stands on, and the shaft's 0.41 m capital overhangs that notch 1.42 m up. The
    goal stands 0.24 m from the capital's face. Under the capital there is no 1.85 m of room,
    but nor is there room for a crawler: a person walks up to the goal."""
    return walk_scene("capital2d", "capital.obj", "capital2d: walk to a goal beside a pillar whose capital overhangs a notch",
                      [box2d("ground", -1.0, 8.0, -0.5, -0.15), box2d("floor", -1.0, 5.8, -0.15, 0.0),
                       box2d("shaft", 6.0, 6.4, -0.15, 1.42), box2d("capital", 5.8, 6.6, 1.42, 1.83)],
                      (0.3, 0.0), (5.56, 0.0))


def slab2d():
    """A thin slab at knee-to-hip height to get onto (issue 9, OpenArena's h2-oa-ledge-0.8 in
    small): 5 cm thick, its top 0.8 m up, running 4 m from a free end to a wall, the floor going
    on under it (0.75 m of room: a crawler fits) and a roof 3.2 m up. The goal stands on the
    slab's top 0.8 m from its free end. The slab's end is one edge on: no rim hold for the hands,
    only load points on its top; crawling under it leads to the wall."""
    return walk_scene("slab2d", "slab.obj", "slab2d: onto a thin slab 0.8 m up, the floor going on under it",
                      [box2d("ground", -1.0, 7.3, -0.5, 0.0), box2d("slab", 3.0, 7.0, 0.75, 0.8),
                       box2d("wall", 7.0, 7.3, 0.0, 3.2), box2d("roof", -1.0, 7.3, 3.2, 3.4)],
                      (0.3, 0.0), (3.8, 0.8))


def barsboulder3d():
    """A scramble as a later leg of a route (issue 11, item 3): bars3d's monkey bars over its
    pit onto the landing 0.4 m lower, a walk of about 2 m across it, then boulder3d's rock (its
    top 1.4 m above the landing) scrambled up, and a walk on its top to the goal
    (docs/climb3d.md, "3D scrambling onto a boulder")."""
    pit_x0, pit_x1, pit_floor, landing_top = 1.0, 3.5, -1.8, -0.4
    rock_x, rock_top = 8.0, landing_top + 1.4  # boulder3d's rock: its centre and its top
    solids = [
        box3d("platform", -1.5, pit_x0, pit_floor - 0.2, 0.0, -1.5, 1.5),
        box3d("pit_floor", pit_x0 - EMBED_3D, pit_x1 + EMBED_3D, pit_floor - 0.2, pit_floor, -1.5, 1.5),
        box3d("landing", pit_x1, 10.0, pit_floor - 0.2, landing_top, -2.0, 2.0),
        Ellipsoid("boulder", (rock_x, landing_top + 0.55, 0.0), (1.0, 0.95, 0.9), landing_top - 0.1, rock_top,
                  rings=10, segments=16),
    ] + monkey_bars(0.55, 11, 0.0, landing_top)
    return {
        "dir": "barsboulder3d", "mesh": "barsboulder3d.obj", "space": "3d", "character": "humanoid",
        "title": "barsboulder3d: monkey bars over a pit, a walk, a scramble onto a rounded boulder",
        "solids": solids, "grasps": "auto",
        "start": {"root": [0.45, PELVIS_3D, 0.0], "mode": "walk"},
        "goal": {"root": [rock_x + 0.1, rock_top + PELVIS_3D, 0.0], "tolerance": 0.3},
        "voxel": 0.05,
    }


def rise3d():
    """A 0.65 m rise across the way in 3D (session 11, task rise3d): a smooth block 1.4 m deep
    and as wide as the ground, its face x = 2, the goal on its top. Above the walker's high step
    (0.42 m) and below chest height (0.8 m): hands on the top, a knee or a high foot onto it,
    stand (docs/climb3d.md, "Rises of 0.45-1.0 m")."""
    face_x, top = 2.0, 0.65
    solids = [
        box3d("ground", -1.0, 5.0, -0.2, 0.0, -2.0, 2.0),
        box3d("block", face_x, face_x + 1.4, 0.0, top, -2.0, 2.0),
    ]
    return {
        "dir": "rise3d", "mesh": "rise3d.obj", "space": "3d", "character": "humanoid",
        "title": "rise3d: hands on a 0.65 m smooth block across the way, a knee or a foot up, stand",
        "solids": solids, "grasps": "auto",
        "start": {"root": [0.0, PELVIS_3D, 0.0], "mode": "walk"},
        "goal": {"root": [face_x + 0.8, top + PELVIS_3D, 0.0], "tolerance": 0.3},
        "voxel": 0.05,
    }


# --------------------------------------------------------------------------------------------

def stepoff3d():
    """Stepping off a rim in 3D (issues 9 and 11): a smooth ledge 0.8 m high, too high for the
    walker's high step (0.42 m) and too low to hang from (1.67 m), the start on the top and the
    goal on the ground beyond. The humanoid walks to the edge, steps out over it and falls the
    0.8 m at g (the motion at 60 fps), landing on bent knees (docs/locomotion.md, "Rims in 3D:
    a rule over heights")."""
    face_x, top = 2.0, 0.8
    solids = [
        box3d("ground", -1.0, 7.0, -0.5, 0.0, -2.0, 2.0),
        box3d("ledge", -1.0, face_x, 0.0, top, -2.0, 2.0),
    ]
    return {
        "dir": "stepoff3d", "mesh": "stepoff3d.obj", "space": "3d", "character": "humanoid",
        "title": "stepoff3d: step off a 0.8 m smooth ledge and land on bent knees",
        "solids": solids, "grasps": "auto",
        "start": {"root": [0.4, top + PELVIS_3D, 0.0], "mode": "walk"},
        "goal": {"root": [4.0, PELVIS_3D, 0.0], "tolerance": 0.3},
        "voxel": 0.05,
    }


def lowerdown3d():
    """Lowering down a rim in 3D (issues 9 and 11): a smooth ledge 1.3 m high, too high to step
    off (1.0 m) and too low to hang from (1.67 m), the start on the top and the goal on the
    ground beyond. The humanoid turns its back to the drop, puts its hands on the rim, lowers its
    feet down the face onto the ground and lets go standing (docs/locomotion.md, "Rims in 3D: a
    rule over heights")."""
    face_x, top = 2.0, 1.3
    solids = [
        box3d("ground", -1.0, 7.0, -0.5, 0.0, -2.0, 2.0),
        box3d("ledge", -1.0, face_x, 0.0, top, -2.0, 2.0),
    ]
    return {
        "dir": "lowerdown3d", "mesh": "lowerdown3d.obj", "space": "3d", "character": "humanoid",
        "title": "lowerdown3d: lower down a 1.3 m smooth ledge, hands on the rim, feet to the ground",
        "solids": solids, "grasps": "auto",
        "start": {"root": [0.6, top + PELVIS_3D, 0.0], "mode": "walk"},
        "goal": {"root": [4.0, PELVIS_3D, 0.0], "tolerance": 0.3},
        "voxel": 0.05,
    }


def shelf2d():
    """A shelf 1.0 m up and 0.8 m deep before a wall 3.5 m high (issue 9, the third and fourth
    fresh sets' OpenArena ledges): too high to step onto, too shallow for the top-out that rolls
    the body over the hands (it needs about 1.5 m of top), the goal on the shelf. Built as a
    block with the wall standing on its back part (a horizontal face between them, as
    stairs2d's courses), so no horizontal ray crosses two coincident faces."""
    return walk_scene("shelf2d", "shelf.obj", "shelf2d: onto a 1.0 m shelf 0.8 m deep before a wall",
                      [box2d("ground", -1.0, 6.0, -0.5, 0.0), box2d("block", 2.0, 3.8, 0.0, 1.0),
                       box2d("wall", 2.8, 3.8, 1.0, 3.5)],
                      (0.3, 0.0), (2.3, 1.0))


def write_if_changed(path, text):
    """Write only when the bytes differ, so regenerating leaves unchanged files untouched."""
    if os.path.exists(path):
        with open(path, newline="") as handle:
            if handle.read() == text:
                return False
    with open(path, "w", newline="\n") as handle:
        handle.write(text)
    return True


def main():
    failed = False
    for scene in (course2d(), hill2d(), wall2d(), climbwall2d(), rooms3d(), stairs3d(),
                  crawl3d(), steps2d(), stairs2d(), rise2d(), mantle2d(), scramble2d(), slopedown2d(), steepdown2d(),
                  ledgedown2d(), spiral3d(), risers3d(), scrambleup2d(), climbwall3d(), boulder2d(),
                  lowerdown2d(), rocktop2d(), gap2d(), bars3d(), course3d(), slope3d(),
                  ledgehang3d(), boulder3d(), downclimb3d(), traverse3d(), deepdrop2d(), ledgedown3d(),
                  barswall3d(), wallbars3d(), stepoff3d(), lowerdown3d(), roundrock2d(),
                  barsboulder3d(), ledgecw3d(), rise3d(), undercut2d(), vault2d(), knob2d(), thinrock2d(), roofrock2d(),
                  capital2d(), slab2d(), shelf2d()):
        folder = os.path.join(MESH_DIR, scene["dir"])
        os.makedirs(folder, exist_ok=True)
        changed = write_if_changed(os.path.join(folder, scene["mesh"]),
                                   obj_text(scene["title"], scene["solids"], scene.get("clockwise", False)))
        changed |= write_if_changed(os.path.join(folder, "scene.json"),
                                    scene_text(scene["space"], scene["mesh"], scene["character"],
                                               scene["start"], scene["goal"], scene["grasps"],
                                               scene["voxel"]))
        if "auto_variant" in scene:
            changed |= write_if_changed(os.path.join(folder, scene["auto_variant"]),
                                        scene_text(scene["space"], scene["mesh"], scene["character"],
                                                   scene["start"], scene["goal"], "auto",
                                                   scene["voxel"]))
        result = verify_scene(scene)
        lo, hi = result["bounds"]
        grasps = ", ".join("%d %s" % (count, kind) for kind, count in sorted(result["grasps"].items()))
        print("%-11s %s: %d solids, %d triangles, bounds %s .. %s, grasps: %s%s" % (
            scene["dir"], scene["mesh"], result["solids"], result["triangles"],
            fmt_vec(lo), fmt_vec(hi), grasps or "auto", "" if changed else " (unchanged)"))
        for problem in result["problems"]:
            print("  PROBLEM: %s" % problem)
        failed |= bool(result["problems"])
    print("all checks passed" if not failed else "CHECKS FAILED")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
