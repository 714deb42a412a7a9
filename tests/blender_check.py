# Opens a clamber output in headless Blender and prints one line "CLAMBER_JSON: {...}".
#   blender -b --factory-startup --python tests/blender_check.py -- glb FILE.glb FPS FRAME...
#     glTF importer: armature bone count and names, the action's frame range, and each
#     bone's head in world space at the frames asked for, converted back to glTF's +Y up.
#   blender -b --factory-startup --python tests/blender_check.py -- bvh FILE.bvh FRAME...
#     BVH importer: armature bone count and names, the action's frame range, and each
#     bone's head in world space at the frames asked for, converted back to the BVH's +Y up.
#   blender -b --factory-startup --python tests/blender_check.py -- vdb FIELD.vdb
#     volume import: the object's type and the names and kinds of its grids.
import builtins
import json
import os
import sys

import bpy
import numpy

# Debian's Blender 3.4 glTF importer still uses numpy's alias np.bool, which the packaged
# numpy (1.24) removed ("module 'numpy' has no attribute 'bool'"): restore the alias.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

args = sys.argv[sys.argv.index("--") + 1:]
kind, path = args[0], args[1]
for thing in list(bpy.data.objects):
    bpy.data.objects.remove(thing)
out = {}


def sample_armature(scene, frames):
    """The imported armature's bone and frame counts, and its bone heads at the given frames
    (counted from the action's first), in +Y-up coordinates as glTF and BVH use."""
    armature = next(o for o in bpy.data.objects if o.type == "ARMATURE")
    first, last = armature.animation_data.action.frame_range
    out.update(bones=len(armature.data.bones), names=[b.name for b in armature.data.bones],
               frame_start=first, frame_end=last, fps=scene.render.fps, positions={})
    for frame in frames:
        scene.frame_set(int(first) + frame)
        heads = {}
        for bone in armature.pose.bones:
            p = armature.matrix_world @ bone.head
            heads[bone.name] = [p.x, p.z, -p.y]  # Blender +Z up -> +Y up
        out["positions"][str(frame)] = heads


if kind == "glb":
    fps = int(args[2])
    frames = [int(f) for f in args[3:]]
    scene = bpy.context.scene
    scene.render.fps = fps  # the importer turns key times into frames at the scene's rate
    bpy.ops.import_scene.gltf(filepath=path)
    sample_armature(scene, frames)
elif kind == "bvh":
    # Blender 3.4's BVH importer opens with mode 'rU', which Python 3.11 refuses.
    plain_open = builtins.open
    builtins.open = lambda file, mode="r", *a, **k: plain_open(file, mode.replace("U", ""), *a, **k)
    frames = [int(f) for f in args[2:]]
    scene = bpy.context.scene
    bpy.ops.import_anim.bvh(filepath=path, global_scale=1.0, frame_start=1, use_fps_scale=False,
                            update_scene_fps=True, update_scene_duration=True)
    builtins.open = plain_open
    sample_armature(scene, frames)
elif kind == "vdb":
    bpy.ops.object.volume_import(filepath=path, directory=os.path.dirname(path),
                                 files=[{"name": os.path.basename(path)}])
    volume = next(o for o in bpy.data.objects if o.type == "VOLUME")
    volume.data.grids.load()
    out.update(type=volume.type, grids={g.name: g.data_type for g in volume.data.grids},
               loaded=volume.data.grids.is_loaded)
print("CLAMBER_JSON: " + json.dumps(out))
sys.stdout.flush()
