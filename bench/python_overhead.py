"""Wall time of one wall2d plan through the Python module against the CLI (docs/python.md).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py [RUNS] [SCENE]

Alternates the two, RUNS times each (default 5), same seed, and prints both medians and their
ratio. The CLI figure is the whole process (start, plan, write); the Python one is
clamber.plan() + Result.save() in a running interpreter, plus (second column) a fresh
`python3 -c "import clamber; ..."` process, which adds interpreter start and import.
"""
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import clamber

root = pathlib.Path(__file__).resolve().parents[1]
runs = int(sys.argv[1]) if len(sys.argv) > 1 else 5
scene_path = sys.argv[2] if len(sys.argv) > 2 else str(root / "meshes" / "wall2d" / "scene.json")
binary = os.environ.get("CLAMBER_BINARY", str(root / "build" / "tools" / "clamber"))
script = ("import clamber, sys; s = clamber.load_scene(sys.argv[1]); "
          "r = clamber.plan(s, seed=1, time_limit=60); r.save(sys.argv[2]); sys.exit(0 if r.solved else 1)")

cli, inside, fresh = [], [], []
with tempfile.TemporaryDirectory() as folder:
    for i in range(runs):
        t = time.perf_counter()
        subprocess.run([binary, "plan", scene_path, "-o", f"{folder}/cli{i}", "--seed", "1", "--time-limit", "60",
                        "--quiet"], check=True)
        cli.append(time.perf_counter() - t)
        t = time.perf_counter()
        scene = clamber.load_scene(scene_path)
        result = clamber.plan(scene, seed=1, time_limit=60)
        result.save(f"{folder}/py{i}")
        inside.append(time.perf_counter() - t)
        assert result.solved
        t = time.perf_counter()
        subprocess.run([sys.executable, "-c", script, scene_path, f"{folder}/fresh{i}"], check=True)
        fresh.append(time.perf_counter() - t)

m_cli, m_in, m_fresh = (statistics.median(v) for v in (cli, inside, fresh))
print(f"{runs} runs each, medians: CLI {m_cli:.3f} s, Python call {m_in:.3f} s (ratio {m_in / m_cli:.3f}), "
      f"fresh python3 process {m_fresh:.3f} s (ratio {m_fresh / m_cli:.3f})")
