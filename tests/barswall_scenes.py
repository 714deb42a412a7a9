"""Scenes for tests/swingclimb3d_test.cpp built from tools/make_scenes.py (not bundled):
    python3 tests/barswall_scenes.py FOLDER RUNG_TO_FACE...
writes FOLDER/barswall3d-NNN/{barswall3d.obj,scene.json} for each distance (NNN in cm):
meshes/barswall3d with its last rung that far in front of the wall's face instead of 0.75 m."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
import make_scenes as m  # noqa: E402


def main(folder, distances):
    for distance in distances:
        scene = m.barswall3d(rung_to_face=float(distance))
        out = os.path.join(folder, "barswall3d-%03d" % round(100 * float(distance)))
        os.makedirs(out, exist_ok=True)
        with open(os.path.join(out, scene["mesh"]), "w") as f:
            f.write(m.obj_text(scene["title"], scene["solids"]))
        with open(os.path.join(out, "scene.json"), "w") as f:
            f.write(m.scene_text(scene["space"], scene["mesh"], scene["character"], scene["start"], scene["goal"],
                                 scene["grasps"], scene["voxel"]))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
