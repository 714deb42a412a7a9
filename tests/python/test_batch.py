"""`clamber batch` end to end: parallel runs, the summary, bad jobs lines, resuming, shards."""
import json
import os
import pathlib
import signal
import subprocess
import time

from conftest import BINARY, SOURCE_DIR, run_cli


def write_jobs(folder, lines):
    path = folder / "jobs.jsonl"
    path.write_text("\n".join(lines) + "\n")
    return path


def read_summary(path):
    return [json.loads(line) for line in path.read_text().splitlines()]


def test_batch_runs_resumes_and_reports_bad_lines(tmp_path):
    # Scene paths are relative to the jobs file: link the bundled scenes beside it.
    (tmp_path / "meshes").symlink_to(SOURCE_DIR / "meshes")
    jobs = write_jobs(tmp_path, [
        '{"scene": "meshes/wall2d/scene.json", "seeds": [1, 2], "time_limit_s": 30}',
        '{"scene": "meshes/hill2d/scene.json", "seeds": [1]}',
        '{"scene": "meshes/wall2d/scene.json", "seeds": [1, 2',
        '{"scene": "meshes/nowhere/scene.json", "seeds": [4], "time_limit_s": 30}',
        '{"scene": "meshes/hill2d/scene.json", "seeds": [-3]}',
    ])
    code, out, err = run_cli("batch", jobs, "-o", tmp_path / "out", "--jobs", 2)
    assert code == 0, err
    assert f"{jobs}: line 3: not valid JSON (skipped)" in err
    summary = read_summary(tmp_path / "out" / "summary.jsonl")
    assert [(r["line"], r["seed"]) for r in summary] == [(1, 1), (1, 2), (2, 1), (3, None), (4, 4), (5, None)]
    by_line = {(r["line"], r["seed"]): r for r in summary}
    for key in ((1, 1), (1, 2), (2, 1)):
        run = by_line[key]
        assert run["solved"] and run["frames"] > 0 and run["plan_seconds"] > 0, run
        assert (tmp_path / "out" / run["output"] / "motion.json").is_file()
    assert by_line[(1, 1)]["output"] == "runs/meshes_wall2d_scene/seed-1"
    assert "line 3: not valid JSON" in by_line[(3, None)]["error"]
    assert "line 5" in by_line[(5, None)]["error"] and "seeds" in by_line[(5, None)]["error"]
    # A run whose scene is missing fails alone, with the CLI's message; the others stand.
    missing = by_line[(4, 4)]
    assert not missing["solved"] and missing["exit_code"] == 2 and "nowhere/scene.json" in missing["error"]
    # The table: one row per scene with its success rate.
    rows = {line.split()[0]: line.split() for line in out.splitlines()[1:]}
    assert rows["meshes/wall2d/scene.json"][1:4] == ["2", "2", "100%"]
    assert rows["meshes/nowhere/scene.json"][1:4] == ["1", "0", "0%"]
    # The runs pass verify.
    code, _, _ = run_cli("verify", SOURCE_DIR / "meshes" / "wall2d" / "scene.json",
                         tmp_path / "out" / "runs" / "meshes_wall2d_scene" / "seed-2" / "motion.json", "--quiet")
    assert code == 0

    # A rerun skips every finished run and writes the same summary.
    marker = tmp_path / "out" / "runs" / "meshes_wall2d_scene" / "seed-1" / "run.json"
    before = marker.stat().st_mtime_ns
    code, _, err = run_cli("batch", jobs, "-o", tmp_path / "out", "--jobs", 2)
    assert code == 0 and "4 of 4 runs already finished" in err
    assert marker.stat().st_mtime_ns == before
    assert read_summary(tmp_path / "out" / "summary.jsonl") == summary

    # A run cut off (no run.json) runs again on the next call.
    marker.unlink()
    code, _, err = run_cli("batch", jobs, "-o", tmp_path / "out", "--quiet")
    assert code == 0 and err == ""
    assert marker.is_file()


def test_shards_split_the_runs_and_merge_gathers_them(tmp_path):
    jobs = write_jobs(tmp_path, [
        f'{{"scene": "{SOURCE_DIR}/meshes/hill2d/scene.json", "seeds": [1, 2, 3], "time_limit_s": 30}}',
    ])
    shards = []
    for k in (1, 2):
        code, _, err = run_cli("batch", jobs, "-o", tmp_path / "out", "--shard", f"{k}/2", "--quiet")
        assert code == 0, err
        shards.append(read_summary(tmp_path / "out" / f"summary-{k}-of-2.jsonl"))
    assert [r["seed"] for r in shards[0]] == [1, 3] and [r["seed"] for r in shards[1]] == [2]
    assert not (tmp_path / "out" / "summary.jsonl").exists()
    code, out, err = run_cli("batch", jobs, "-o", tmp_path / "out", "--merge")
    assert code == 0, err
    merged = read_summary(tmp_path / "out" / "summary.jsonl")
    assert sorted(r["seed"] for r in merged) == [1, 2, 3] and all(r["solved"] for r in merged)
    assert "100%" in out


def test_bad_batch_options_exit_2_with_one_line(tmp_path):
    jobs = write_jobs(tmp_path, ['{"scene": "x.json", "seeds": [1]}'])
    for arguments, message in (
        ((tmp_path / "none.jsonl", "-o", tmp_path / "out"), "none.jsonl: cannot open jobs file"),
        ((jobs, "-o", tmp_path / "out", "--shard", "3/2"), "--shard must be K/N"),
        ((jobs, "-o", tmp_path / "out", "--shard", "1/2", "--merge"), "--merge gathers every shard"),
    ):
        code, _, err = run_cli("batch", *arguments)
        assert code == 2 and len(err.splitlines()) == 1 and message in err, err


def child_running(parent, marker, timeout=60):
    """The pid of a child process of `parent` whose command line holds `marker`."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for stat in pathlib.Path("/proc").glob("[0-9]*/stat"):
            try:
                fields = stat.read_text().rsplit(")", 1)[1].split()
                if int(fields[1]) == parent and marker in (stat.parent / "cmdline").read_bytes():
                    return int(stat.parent.name)
            except (OSError, IndexError, ValueError):
                continue
        time.sleep(0.05)
    raise AssertionError(f"no child of {parent} running {marker!r}")


def test_a_crashed_run_loses_only_itself(tmp_path):
    jobs = write_jobs(tmp_path, [
        f'{{"scene": "{SOURCE_DIR}/meshes/course2d/scene.json", "seeds": [7], "time_limit_s": 60}}',
        f'{{"scene": "{SOURCE_DIR}/meshes/hill2d/scene.json", "seeds": [1], "time_limit_s": 30}}',
    ])
    batch = subprocess.Popen([BINARY, "batch", str(jobs), "-o", str(tmp_path / "out"), "--jobs", "2", "--quiet"])
    try:
        os.kill(child_running(batch.pid, b"course2d"), signal.SIGSEGV)  # as if that run crashed
        assert batch.wait(timeout=300) == 0
    finally:
        if batch.poll() is None:
            batch.kill()
    crashed, other = read_summary(tmp_path / "out" / "summary.jsonl")
    assert not crashed["solved"] and crashed["error"] == "crashed: signal 11 (Segmentation fault)"
    assert other["solved"] and other["frames"] > 0
