"""bench/corpus/make_corpus.py's OFF reader on files written by hand: plain OFF, COFF with a
colour after each vertex (CGAL's dino.off), counts on the keyword's line, a quad fanned into two
triangles, and a truncated file reported by name."""
import sys

import pytest
from conftest import SOURCE_DIR

sys.path.insert(0, str(SOURCE_DIR / "bench" / "corpus"))
import make_corpus as mc  # noqa: E402

SQUARE = ["0 0 0", "1 0 0", "1 1 0", "0 1 0"]


def test_plain_off_with_a_quad_gives_two_triangles():
    text = "\n".join(["OFF", "4 1 0"] + SQUARE + ["4 0 1 2 3"])
    vertices, triangles = mc._read_off(text, "square.off")
    assert vertices == [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
    assert triangles == [(0, 1, 2), (0, 2, 3)]


def test_coff_colours_after_vertices_and_faces_are_skipped():
    coloured = [v + " 192 192 192 255" for v in SQUARE]
    text = "\n".join(["COFF", "# a comment", "4 2 0"] + coloured + ["3 0 1 2 255 0 0", "3 0 2 3"])
    vertices, triangles = mc._read_off(text, "dino.off")
    assert vertices[2] == (1.0, 1.0, 0.0)
    assert triangles == [(0, 1, 2), (0, 2, 3)]


def test_counts_on_the_keyword_line():
    text = "\n".join(["OFF 4 1 0"] + SQUARE + ["3 0 1 2"])
    vertices, triangles = mc._read_off(text, "inline.off")
    assert len(vertices) == 4 and triangles == [(0, 1, 2)]


def test_a_truncated_file_is_reported_by_name():
    text = "\n".join(["OFF", "4 1 0"] + SQUARE[:2])
    with pytest.raises(mc.CorpusError, match="cut.off"):
        mc._read_off(text, "cut.off")
