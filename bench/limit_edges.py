#!/usr/bin/env python3
"""Peak memory and time of clamber on the edge of each input limit (geometry/Limits.h).

For every limit this writes a small input just over it (and, where the input stays small, one at
it), runs the clamber command that reads it under /usr/bin/time -v, and prints one row: the
case, exit status, wall time, peak resident memory and the first line clamber printed. A limit
is only worth its name if going over it costs little: the refusal must come before the
allocation, so every "over" row should show a few tens of MiB at most.

    bench/limit_edges.py [CLAMBER]      (default build/tools/clamber)

Files go to a temporary folder (sparse files stand for the big ones) and are removed at the end.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CLAMBER = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "tools", "clamber")
SCENE = os.path.join(ROOT, "meshes", "wall2d", "scene.json")

MESH_VERTICES = 1 << 24
MESH_TRIANGLES = 1 << 25
FACE_CORNERS = 1024
PLY_ROWS = MESH_TRIANGLES
MESH_FILE_BYTES = 1 << 30
JSON_FILE_BYTES = 64 << 20
JSON_DEPTH = 64
MOTION_FRAMES = 1000000
SKELETON_JOINTS = 32


def write(path, text):
    with open(path, "w") as f:
        f.write(text)
    return path


def sparse(path, size):
    with open(path, "wb") as f:
        f.truncate(size)
    return path


def off_header(vertices, faces, body=""):
    return f"OFF\n{vertices} {faces} 0\n{body}"


def obj_polygon(corners):
    lines = [f"v {i % 7} {i // 7} 0" for i in range(corners)]
    lines.append("f " + " ".join(str(i + 1) for i in range(corners)))
    return "\n".join(lines) + "\n"


def ply_rows(rows):
    return ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            f"property float z\nelement junk {rows}\nproperty uchar a\nend_header\n"
            "0 0 0\n1 0 0\n0 1 0\n")


def dense_json(path, size):
    """A JSON array of zeros filling `size` bytes: the most values per byte nlohmann can get."""
    count = (size - 2) // 2
    with open(path, "w") as f:
        f.write("[" + "0," * (count - 1) + "0]")
    return path


def nested(depth):
    return "[" * depth + "]" * depth


def motion(template, frames=None, extra_joints=0):
    """A motion.json from a real one (wall2d's), its frames replaced by `frames` empty ones
    or its skeleton grown by `extra_joints`: the limit's check is the first to fail."""
    m = json.loads(open(template).read())
    if frames is not None:
        m["frames"] = [{}] * frames
    for i in range(extra_joints):
        m["skeleton"]["joints"].append({"name": f"extra{i}", "parent": 0})
    return json.dumps(m)


def cases(tmp):
    p = lambda name: os.path.join(tmp, name)
    planned = p("wall2d-plan")
    subprocess.run([CLAMBER, "plan", SCENE, "-o", planned, "--seed", "1", "--quiet"], check=True,
                   timeout=300)
    template = os.path.join(planned, "motion.json")
    joints = len(json.loads(open(template).read())["skeleton"]["joints"])
    yield "file bytes: 1 GiB + 1 (sparse OBJ)", ["info", sparse(p("big.obj"), MESH_FILE_BYTES + 1)]
    yield "vertices: header 2^24 (at), no body", ["info", write(p("v_at.off"), off_header(MESH_VERTICES, 1))]
    yield "vertices: header 2^24 + 1", ["info", write(p("v_over.off"), off_header(MESH_VERTICES + 1, 1))]
    yield "triangles: header 2^25 (at), no body", ["info", write(p("t_at.off"), off_header(3, MESH_TRIANGLES, "0 0 0\n1 0 0\n0 1 0\n"))]
    yield "triangles: header 2^25 + 1", ["info", write(p("t_over.off"), off_header(3, MESH_TRIANGLES + 1, "0 0 0\n1 0 0\n0 1 0\n"))]
    yield "face corners: 1024 (at)", ["info", write(p("c_at.obj"), obj_polygon(FACE_CORNERS))]
    yield "face corners: 1025", ["info", write(p("c_over.obj"), obj_polygon(FACE_CORNERS + 1))]
    yield "PLY rows: element of 2^25 (at), no body", ["info", write(p("r_at.ply"), ply_rows(PLY_ROWS))]
    yield "PLY rows: element of 2^25 + 1", ["info", write(p("r_over.ply"), ply_rows(PLY_ROWS + 1))]
    yield "JSON bytes: 64 MiB + 1 (sparse motion)", ["verify", SCENE, sparse(p("big.json"), JSON_FILE_BYTES + 1)]
    yield "JSON bytes: 64 MiB of numbers (at: the densest DOM)", ["verify", SCENE, dense_json(p("dense.json"), JSON_FILE_BYTES)]
    yield "JSON depth: 64 (at)", ["verify", SCENE, write(p("d_at.json"), nested(JSON_DEPTH))]
    yield "JSON depth: 65", ["verify", SCENE, write(p("d_over.json"), nested(JSON_DEPTH + 1))]
    yield "motion frames: 10^6 + 1 (empty frames)", ["verify", SCENE, write(p("f_over.json"), motion(template, frames=MOTION_FRAMES + 1))]
    yield "skeleton joints: 33", ["verify", SCENE, write(p("j_over.json"), motion(template, extra_joints=SKELETON_JOINTS + 1 - joints))]
    box = os.path.join(ROOT, "meshes", "wall2d", "wall.obj")
    yield "grid bytes: 1 mm voxels over wall2d (cap 4 GiB)", [
        "field", box, "--voxel", "0.001", "--goal", "1,1,0", "-o", p("f.vdb"), "--quiet"]


def run(args):
    done = subprocess.run(["/usr/bin/time", "-v", CLAMBER] + args, capture_output=True, text=True,
                          timeout=600)
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", done.stderr).group(1))
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", done.stderr).group(1)
    said = [line for line in (done.stdout + done.stderr).splitlines()
            if line.strip() and not line.startswith("\t") and "Command exited" not in line]
    return done.returncode, wall, rss / 1024.0, said[0] if said else ""


def main():
    if not os.path.exists(os.path.join(ROOT, "meshes", "wall2d", "wall.obj")):
        sys.exit("limit_edges.py: meshes/wall2d/wall.obj missing (tools/make_scenes.py writes it)")
    print(f"{'case':48} {'exit':>4} {'wall':>8} {'peak MiB':>9}  first line")
    with tempfile.TemporaryDirectory() as tmp:
        for name, args in cases(tmp):
            code, wall, mib, line = run(args)
            print(f"{name:48} {code:>4} {wall:>8} {mib:>9.1f}  {line[:110]}")


if __name__ == "__main__":
    main()
