"""bench/corpus3d/make_corpus3d.py offline: its geometry (clipping to a box, the floor under an
end) and a scene it writes, planned and verified by the CLI. The Debian packages the corpus
reads are not needed: a small level made here stands in for the converted Quake III map."""
import importlib.util
import json
import sys

import pytest

from conftest import SOURCE_DIR, run_cli

sys.path.insert(0, str(SOURCE_DIR / "bench" / "corpus"))
_spec = importlib.util.spec_from_file_location("make_corpus3d", SOURCE_DIR / "bench" / "corpus3d" / "make_corpus3d.py")
corpus3d = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(corpus3d)


def quad(vertices, triangles, corners):
    """Appends a planar quad (4 corners in order) as two triangles."""
    base = len(vertices)
    vertices.extend(corners)
    triangles.extend([(base, base + 1, base + 2), (base, base + 2, base + 3)])


def area(vertices, triangle):
    a, b, c = (vertices[i] for i in triangle)
    u = [b[k] - a[k] for k in range(3)]
    w = [c[k] - a[k] for k in range(3)]
    n = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
    return 0.5 * sum(x * x for x in n) ** 0.5


def test_clipping_keeps_the_part_of_a_large_face_inside_the_box():
    vertices, triangles = [], []
    quad(vertices, triangles, [(-10, -10, 0), (10, -10, 0), (10, 10, 0), (-10, 10, 0)])
    clipped_vertices, clipped = corpus3d.clip_to_box(vertices, triangles, [-1, -2, -1], [1, 2, 1])
    assert sum(area(clipped_vertices, t) for t in clipped) == pytest.approx(8.0, abs=1e-6)
    for v in clipped_vertices:
        assert -1 - 1e-9 <= v[0] <= 1 + 1e-9 and -2 - 1e-9 <= v[1] <= 2 + 1e-9
    # A face wholly outside the box is dropped.
    assert corpus3d.clip_to_box(vertices, triangles, [20, 20, 0], [21, 21, 1])[1] == []


def test_the_floor_under_an_end_is_the_highest_with_headroom_below_the_cap():
    vertices, triangles = [], []
    for z in (0.0, 1.0, 3.0):  # 1 m between the first two floors: no headroom on the lowest
        quad(vertices, triangles, [(-5, -5, z), (5, -5, z), (5, 5, z), (-5, 5, z)])
    assert corpus3d.floor_below(vertices, triangles, 0.3, 0.2, 10.0) == pytest.approx(3.0)
    assert corpus3d.floor_below(vertices, triangles, 0.3, 0.2, 2.5) == pytest.approx(1.0)
    assert corpus3d.floor_below(vertices, triangles, 0.3, 0.2, 0.5) is None
    assert corpus3d.floor_below(vertices, triangles, 7.0, 0.2, 10.0) is None  # beside every floor


def test_a_level_scene_it_writes_plans_and_verifies(tmp_path, monkeypatch):
    # A room 8 x 4 m (+Z up, metres) split by a wall with a 1 m doorway, standing in for a map.
    vertices, triangles = [], []
    quad(vertices, triangles, [(-30, -30, 0), (30, -30, 0), (30, 30, 0), (-30, 30, 0)])  # beyond the crop box
    for y0, y1 in ((-2.0, -0.5), (0.5, 2.0)):
        for x in (3.9, 4.1):
            quad(vertices, triangles, [(x, y0, 0), (x, y1, 0), (x, y1, 3), (x, y0, 3)])
    monkeypatch.setattr(corpus3d.corpus, "openarena_level", lambda cache, level: (vertices, triangles))
    spec = {"name": "doorway", "kind": "test", "source": ("openarena", "test"),
            "start": (1.0, -1.2, 1.0), "goal": (7.0, 1.2, 1.0)}
    features = corpus3d.build_scene(spec, str(tmp_path), {})
    assert features["walk_m"] == pytest.approx(6.47, abs=0.01)
    folder = tmp_path / "scenes3d" / "doorway"
    scene = json.loads((folder / "scene.json").read_text())
    assert scene["start"]["root"] == [1.0, -1.2, 0.9] and scene["goal"]["root"] == [7.0, 1.2, 0.9]
    code, _, err = run_cli("plan", folder / "scene.json", "-o", tmp_path / "out", "--seed", "1", "--quiet", "--no-viewer")
    assert code == 0, err
    code, _, err = run_cli("verify", folder / "scene.json", tmp_path / "out" / "motion.json", "--quiet")
    assert code == 0, err


def test_a_rock_scene_puts_its_goal_on_the_rock_top(tmp_path, monkeypatch):
    # A 1.5 m block on a ground plane standing in for a converted CGAL rock (+Z up, metres).
    vertices, triangles = [], []
    quad(vertices, triangles, [(-7, -3, 0), (7, -3, 0), (7, 3, 0), (-7, 3, 0)])
    quad(vertices, triangles, [(-1, -1, 1.5), (1, -1, 1.5), (1, 1, 1.5), (-1, 1, 1.5)])
    monkeypatch.setattr(corpus3d.corpus, "cgal_rock", lambda cache, member, height: (vertices, triangles))
    spec = {"name": "block", "kind": "test", "source": ("cgal", "block.off", 1.5),
            "start": (-3.5, 0.0, 0.5), "goal": (0.4, -0.1, 2.0)}
    features = corpus3d.build_scene(spec, str(tmp_path), {})
    assert features["climb_m"] == pytest.approx(1.5)
    scene = json.loads((tmp_path / "scenes3d" / "block" / "scene.json").read_text())
    assert scene["start"]["root"] == [-3.5, 0.0, 0.9] and scene["goal"]["root"] == [0.4, -0.1, 2.4]
    # An end with no floor under its cap is reported by the scene's name.
    with pytest.raises(corpus3d.corpus.CorpusError, match="scene block: no floor"):
        corpus3d.build_scene(dict(spec, goal=(0.4, -0.1, 1.0)), str(tmp_path), {})
