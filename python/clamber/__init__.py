"""clamber: grasp-based motion planning for animated characters.

    import clamber
    scene = clamber.load_scene("meshes/wall2d/scene.json")
    result = clamber.plan(scene, seed=1, time_limit=60)
    if result.solved:
        result.save("out/wall2d")          # the files `clamber plan` writes
        print(result.joints.shape)         # (frames, joints, 3), metres, the scene's axes
        print(clamber.verify(scene, result)["passed"])

Errors raise clamber.InputError (ValueError) with the message the CLI prints.
See docs/python.md.
"""
from ._core import (InputError, PlanningFailure, Result, Scene, field, grasps, load_scene, plan,
                    verify)

__all__ = ["InputError", "PlanningFailure", "Result", "Scene", "field", "grasps", "load_scene",
           "plan", "verify"]
