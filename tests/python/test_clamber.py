"""The Python module against the CLI: same motions, same files, same error lines."""
import copy
import json
import threading
import time

import numpy as np
import pytest

import clamber
from conftest import SOURCE_DIR, cli_error_line, run_cli

# Report fields that measure the machine rather than the motion.
TIMINGS = ("plan_seconds",)


def without_timings(report):
    report = copy.deepcopy(report)
    for key in TIMINGS:
        report.pop(key, None)
    report.get("field", {}).pop("build_seconds", None)
    return report


@pytest.fixture(scope="module")
def wall2d_plan():
    scene = clamber.load_scene(SOURCE_DIR / "meshes" / "wall2d" / "scene.json")
    return scene, clamber.plan(scene, seed=1, time_limit=30)


def test_plan_returns_a_verified_motion_as_arrays(wall2d_plan):
    scene, result = wall2d_plan
    assert result.solved and result.verified, result.failure
    frames = result.report["frames"]
    assert frames > 100
    assert result.joints.shape == (frames, len(result.joint_names), 3)
    assert result.joints.dtype == np.float64
    assert result.q.shape[0] == frames
    assert len(result.modes) == frames and set(result.modes) <= {"walk", "crawl", "climb", "swing"}
    assert "climb" in result.modes
    assert len(result.contacts) == frames
    assert all(isinstance(e, str) and isinstance(g, int) for frame in result.contacts for e, g in frame)
    # Joint 0 is the pelvis: the motion starts at the scene's start root, ends within tolerance.
    scene_file = json.loads((SOURCE_DIR / "meshes" / "wall2d" / "scene.json").read_text())
    np.testing.assert_allclose(result.joints[0, 0], scene_file["start"]["root"], atol=0.01)
    assert np.linalg.norm(result.joints[-1, 0] - scene_file["goal"]["root"]) <= scene_file["goal"]["tolerance"]
    assert clamber.verify(scene, result)["passed"]


def test_save_writes_what_the_cli_writes(wall2d_plan, tmp_path):
    _, result = wall2d_plan
    result.save(tmp_path / "python")
    code, _, err = run_cli("plan", SOURCE_DIR / "meshes" / "wall2d" / "scene.json", "-o", tmp_path / "cli",
                           "--seed", 1, "--time-limit", 30, "--quiet")
    assert code == 0, err
    python_files = sorted(p.name for p in (tmp_path / "python").iterdir())
    assert python_files == sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert {"motion.json", "motion.bvh", "report.json", "preview.svg"} <= set(python_files)
    for name in ("motion.json", "motion.bvh", "preview.svg"):
        assert (tmp_path / "python" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    python_report = json.loads((tmp_path / "python" / "report.json").read_text())
    assert without_timings(python_report) == without_timings(json.loads((tmp_path / "cli" / "report.json").read_text()))
    assert python_report == result.report
    # The saved motion passes the CLI's verify, and clamber.verify reads it back the same way.
    code, out, _ = run_cli("verify", SOURCE_DIR / "meshes" / "wall2d" / "scene.json", tmp_path / "python" / "motion.json",
                           "--json")
    assert code == 0 and json.loads(out)["passed"]
    assert clamber.verify(clamber.load_scene(SOURCE_DIR / "meshes" / "wall2d" / "scene.json"),
                          tmp_path / "python" / "motion.json") == json.loads(out)


def test_verify_finds_a_broken_motion(wall2d_plan, tmp_path):
    scene, result = wall2d_plan
    result.save(tmp_path)
    motion = json.loads((tmp_path / "motion.json").read_text())
    motion["frames"][len(motion["frames"]) // 2]["joints_world"][3][0] += 0.5  # one joint jumps 0.5 m
    (tmp_path / "broken.json").write_text(json.dumps(motion))
    checked = clamber.verify(scene, tmp_path / "broken.json")
    assert not checked["passed"]
    assert "continuity" in checked["failed_checks"]


def test_same_seed_same_motion_and_an_unsolved_run_reports_why(wall2d_plan):
    scene, first = wall2d_plan
    again = clamber.plan(scene, seed=1, time_limit=30)
    np.testing.assert_array_equal(again.joints, first.joints)
    hopeless = clamber.plan(scene, seed=1, time_limit=0.05)
    assert not hopeless.solved
    assert hopeless.failure and hopeless.report["failure_reason"]


def test_planning_releases_the_gil_so_threads_plan_in_parallel(wall2d_plan):
    scene, reference = wall2d_plan
    first_progress, returned, results = {}, {}, {}

    def worker(name):
        def progress(line):
            first_progress.setdefault(name, time.monotonic())
        results[name] = clamber.plan(scene, seed=1, time_limit=30, progress=progress)
        returned[name] = time.monotonic()

    threads = [threading.Thread(target=worker, args=(name,)) for name in ("a", "b")]
    for thread in threads:
        thread.start()
    ticks = 0
    while any(thread.is_alive() for thread in threads):
        ticks += 1  # the main thread keeps running Python while both plan
        time.sleep(0.005)
    for thread in threads:
        thread.join()
    # Both were inside the planner at once: each had reported progress before either returned.
    assert max(first_progress.values()) < min(returned.values())
    assert ticks > 10
    for result in results.values():
        np.testing.assert_array_equal(result.joints, reference.joints)


def test_progress_lines_and_an_exception_raised_in_progress(wall2d_plan):
    scene, _ = wall2d_plan
    lines = []
    clamber.plan(scene, seed=2, time_limit=30, progress=lines.append)
    assert lines and lines[0].startswith("field: ")

    def fail(line):
        raise KeyError("stop")

    with pytest.raises(KeyError):
        clamber.plan(scene, seed=2, time_limit=30, progress=fail)


def test_errors_carry_the_cli_message(tmp_path):
    missing = tmp_path / "missing.json"
    expected = cli_error_line("plan", missing, "-o", tmp_path / "out")
    with pytest.raises(clamber.InputError) as caught:
        clamber.load_scene(missing)
    assert str(caught.value) == expected
    assert isinstance(caught.value, ValueError)

    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "clamber.scene/1", "space": "4d"}')
    with pytest.raises(clamber.InputError) as caught:
        clamber.load_scene(bad)
    assert str(caught.value) == cli_error_line("plan", bad, "-o", tmp_path / "out")

    scene = clamber.load_scene(SOURCE_DIR / "meshes" / "wall2d" / "scene.json")
    with pytest.raises(clamber.InputError, match="time_limit must be a positive number"):
        clamber.plan(scene, time_limit=-1)
    with pytest.raises(clamber.InputError) as caught:
        clamber.verify(scene, tmp_path / "nope.json")
    assert str(caught.value) == cli_error_line("verify", SOURCE_DIR / "meshes" / "wall2d" / "scene.json",
                                               tmp_path / "nope.json")


def test_field_distances_by_hand(cubes):
    # Goal (1.5, 0.5, 0.5) at 0.25 m voxels is cell (6,2,2), between the cubes.
    field = clamber.field(cubes, 0.25, (1.5, 0.5, 0.5))
    distance, occupied, transform = field["distance"], field["occupied"], field["transform"]
    # The grid is the mesh's bounds and 2.5 m (10 cells) around them, as the planner's:
    # cells -10..22 x -10..14 x -10..14.
    assert distance.shape == occupied.shape == (33, 25, 25)
    goal = np.array(field["goal_index"])
    assert tuple(goal) == (16, 12, 12)
    np.testing.assert_allclose(transform @ np.append(goal, 1.0), [1.5, 0.5, 0.5, 1.0])
    assert distance[tuple(goal)] == 0.0
    assert distance[tuple(goal + (-1, 0, 0))] == 0.25
    assert distance[tuple(goal + (0, 0, 1))] == 0.25
    # Cube cells are occupied and unreached; the far corners are 16 + 12 + 12 = 40 steps away.
    assert occupied[10 + 2, 12, 12] and distance[10 + 2, 12, 12] == -1.0
    assert distance[0, 0, 0] == distance[32, 24, 24] == 40 * 0.25
    assert field["reached_cells"] == int((distance >= 0).sum())

    with pytest.raises(clamber.InputError) as caught:
        clamber.field(cubes, 0.0, (1.5, 0.5, 0.5))
    assert str(caught.value) == cli_error_line("field", cubes, "--voxel", 0, "--goal", "1.5,0.5,0.5", "-o",
                                               cubes.with_suffix(".vdb"))
    with pytest.raises(clamber.InputError, match="inside a wall"):
        clamber.field(cubes, 0.25, (0.5, 0.5, 0.5))


def test_grasps_match_the_cli():
    mesh = SOURCE_DIR / "meshes" / "wall2d" / "wall.obj"
    found = clamber.grasps(mesh, up="y", scale=1.0)
    code, out, err = run_cli("grasps", mesh)
    assert code == 0, err
    expected = json.loads(out)["grasps"]
    assert len(expected) > 10 and found["p"].shape == (len(expected), 3)
    np.testing.assert_allclose(found["p"], [g["p"] for g in expected], atol=1e-6)
    np.testing.assert_allclose(found["n"], [g["n"] for g in expected], atol=1e-6)
    assert list(found["type"]) == [g["type"] for g in expected]
    np.testing.assert_array_equal(found["face"], [g["face"] for g in expected])
    with pytest.raises(clamber.InputError, match="--up must be y or z"):
        clamber.grasps(mesh, up="x")
