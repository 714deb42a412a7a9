"""Shared fixtures: the source tree, the built `clamber` CLI and a scratch folder.

CTest runs this suite with PYTHONPATH=build/python, CLAMBER_BINARY and CLAMBER_SOURCE_DIR set
(tests/CMakeLists.txt); by hand: PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python
"""
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("CLAMBER_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("CLAMBER_BINARY", str(SOURCE_DIR / "build" / "tools" / "clamber"))


def run_cli(*arguments):
    """Runs the clamber CLI; returns (exit code, stdout, stderr)."""
    done = subprocess.run([BINARY, *map(str, arguments)], capture_output=True, text=True, timeout=300)
    return done.returncode, done.stdout, done.stderr


def cli_error_line(*arguments):
    """The one stderr line of a failing CLI call, without the "clamber: " prefix."""
    code, _, err = run_cli(*arguments)
    assert code == 2, err
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("clamber: ")
    return lines[0][len("clamber: "):]


@pytest.fixture
def wall2d():
    return SOURCE_DIR / "meshes" / "wall2d" / "scene.json"


@pytest.fixture
def cubes(tmp_path):
    """Two unit cubes, [0,1]^3 and [2,3]x[0,1]x[0,1], as tests/field_cli_test.cpp builds them."""
    lines = []
    for x0 in (0.0, 2.0):
        for n in range(8):
            lines.append(f"v {x0 + 1 if n & 1 else x0} {1 if n & 2 else 0} {1 if n & 4 else 0}")
    quads = [(0, 4, 6, 2), (1, 3, 7, 5), (0, 1, 5, 4), (2, 6, 7, 3), (0, 2, 3, 1), (4, 5, 7, 6)]
    for base in (1, 9):
        for q in quads:
            lines.append("f " + " ".join(str(base + i) for i in q))
    path = tmp_path / "cubes.obj"
    path.write_text("\n".join(lines) + "\n")
    return path
