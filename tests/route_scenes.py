"""Scenes for tests/route_test.cpp built from tools/make_scenes.py's pieces (not bundled):
    python3 tests/route_scenes.py FOLDER
writes FOLDER/barsthenwall/{barsthenwall.obj,scene.json}: bars3d's monkey bars from a
platform over a 2.5 m pit onto ground 0.4 m lower, then climbwall3d's wall of jugs 2.5 m on
from the pit, and the goal on its top: a route of a swing, then a climb."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
import make_scenes as m  # noqa: E402


def bars_then_wall():
    face_x, wall_top = 6.0, 2.45
    pit_x0, pit_x1, pit_floor, platform_top = 1.0, 3.5, -1.8, 0.4
    solids = [
        m.box3d("platform", -1.5, pit_x0, pit_floor - 0.2, platform_top, -1.5, 1.5),
        m.box3d("pit_floor", pit_x0 - m.EMBED_3D, pit_x1 + m.EMBED_3D, pit_floor - 0.2, pit_floor, -1.5, 1.5),
        m.box3d("ground", pit_x1, 9.0, pit_floor - 0.2, 0.0, -2.0, 2.0),
        m.box3d("wall", face_x, 9.0, -m.EMBED_3D, wall_top, -2.0, 2.0),
    ] + m.climbwall3d_jugs(face_x) + m.monkey_bars(0.55, 11, platform_top, 0.0)
    start = {"root": [0.45, platform_top + m.PELVIS_3D, 0.0], "mode": "walk"}
    goal = {"root": [7.5, wall_top + m.PELVIS_3D, 0.3], "tolerance": 0.3}
    return "barsthenwall", solids, start, goal


def main(folder):
    name, solids, start, goal = bars_then_wall()
    out = os.path.join(folder, name)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, name + ".obj"), "w") as f:
        f.write(m.obj_text(name, solids))
    with open(os.path.join(out, "scene.json"), "w") as f:
        f.write(m.scene_text("3d", name + ".obj", "humanoid", start, goal, "auto", 0.05))


if __name__ == "__main__":
    main(sys.argv[1])
