"""bench/corpus/profile.py on sections drawn by hand: the walls a walk runs into (a pillar the
plane cuts counts, a riser, a ledge's face and a low lintel do not) and gaps (a pit one strides
over counts, a drop that goes on does not)."""
import sys

from conftest import SOURCE_DIR

sys.path.insert(0, str(SOURCE_DIR / "bench" / "corpus"))
import profile as prof  # noqa: E402


def walk(segments, a0, a1, b0=0.05):
    section = prof.Profile(segments)
    path = section.walk(a0, a1, b0)
    return section, path


def test_a_pillar_in_the_way_is_a_wall_a_riser_ledge_and_lintel_are_not():
    floor = [((0.0, 0.0), (2.0, 0.0)), ((0.0, 4.0), (10.0, 4.0))]
    riser = [((2.0, 0.0), (2.0, 0.4)), ((2.0, 0.4), (5.0, 0.4))]
    ledge = [((5.0, 0.4), (5.0, 1.7)), ((5.0, 1.7), (10.0, 1.7))]
    lintel = [((7.0, 4.0), (7.0, 3.1)), ((7.0, 3.1), (8.0, 3.1)), ((8.0, 3.1), (8.0, 4.0))]
    section, path = walk(floor + riser + ledge + lintel, 0.5, 9.5)
    assert section.walls_crossed(path) == []
    pillar = [((3.0, 0.4), (3.0, 3.9)), ((3.3, 0.4), (3.3, 3.9)), ((3.0, 3.9), (3.3, 3.9))]
    section, path = walk(floor + riser + ledge + lintel + pillar, 0.5, 9.5)
    assert [w[0] for w in section.walls_crossed(path)] == [3.0, 3.3]


def test_a_pit_is_a_gap_its_sides_are_not_walls_and_a_drop_that_goes_on_is_no_gap():
    pit = [((0.0, 0.0), (2.0, 0.0)), ((2.0, 0.0), (2.0, -2.0)), ((2.0, -2.0), (2.6, -2.0)),
           ((2.6, -2.0), (2.6, 0.0)), ((2.6, 0.0), (5.0, 0.0))]
    section, path = walk(pit, 0.5, 4.5)
    assert prof.describe(path)["gap_m"] == 0.6
    assert section.walls_crossed(path) == []
    drop = [((0.0, 0.0), (2.0, 0.0)), ((2.0, 0.0), (2.0, -1.6)), ((2.0, -1.6), (6.0, -1.6))]
    section, path = walk(drop, 0.5, 5.5)
    d = prof.describe(path)
    assert d["gap_m"] == 0.0 and d["max_drop_m"] == 1.6
