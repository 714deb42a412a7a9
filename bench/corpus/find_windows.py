#!/usr/bin/env python3
"""Looks for corpus candidates in OpenArena levels: axis-aligned vertical slices, walked
along the floor, windows whose measured features fit a category (stairs, a single rise, a
ledge, a drop, a low ceiling, a gap). A development aid: its picks were checked and copied
into the table in make_corpus.py; the corpus itself does not run it.

    bench/corpus/find_windows.py MAP [MAP...]     (after make_corpus.py has fetched the data)
"""
import math
import os
import sys
import zipfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import profile as prof  # noqa: E402
import q3bsp  # noqa: E402
from make_corpus import cache_dir, OPENARENA_PK3, QUAKE_UNIT_M  # noqa: E402

CATEGORIES = {
    "stairs": lambda d, L: d["risers"] >= 3 and d["max_rise_m"] <= 0.45 and d["max_drop_m"] == 0
    and d["min_headroom_m"] >= 1.9 and d["gap_m"] == 0,
    "rise": lambda d, L: d["risers"] == 1 and 0.2 <= d["max_rise_m"] <= 0.7 and d["max_drop_m"] == 0
    and d["max_slope_deg"] < 10 and d["min_headroom_m"] >= 1.9 and d["gap_m"] == 0,
    "ledge": lambda d, L: d["risers"] == 1 and 0.8 <= d["max_rise_m"] <= 1.6 and d["max_drop_m"] == 0
    and d["max_slope_deg"] < 10 and d["min_headroom_m"] >= 1.9 and d["gap_m"] == 0,
    "drop": lambda d, L: d["risers"] == 0 and 1.0 <= d["max_drop_m"] <= 2.0 and d["max_slope_deg"] < 10
    and d["min_headroom_m"] >= 1.9 and d["gap_m"] == 0,
    "low_ceiling": lambda d, L: d["risers"] == 0 and d["max_drop_m"] == 0 and d["max_slope_deg"] < 10
    and 1.0 <= d["min_headroom_m"] <= 1.6 and d["gap_m"] == 0,
    "gap": lambda d, L: 0.5 <= d["gap_m"] <= 0.8 and abs(d["climb_m"]) < 0.2
    and d["min_headroom_m"] >= 1.9,
}


def scan(name, vertices, triangles, window=6.0):
    lo = [min(v[k] for v in vertices) for k in range(3)]
    hi = [max(v[k] for v in vertices) for k in range(3)]
    for axis in (0, 1):
        other = 1 - axis
        offset = math.ceil(lo[axis]) + 0.5
        while offset < hi[axis]:
            profile = prof.Profile(prof.slice_triangles(vertices, triangles, axis, offset))
            a = lo[other] + 0.5
            while a + window < hi[other]:
                for a0, a1 in ((a, a + window), (a + window, a)):
                    for floor, room in profile.floors(a0, prof.STANDING_HEADROOM):
                        path = profile.walk(a0, a1, floor + 0.05)
                        if not path or path[-1][1] is None or path[-1][2] < prof.STANDING_HEADROOM:
                            continue
                        d = prof.describe(path)
                        if profile.walls_crossed(path):
                            continue  # a jamb or pillar in the way: the plane cuts a wall
                        for category, test in CATEGORIES.items():
                            if test(d, window):
                                yield category, name, axis, offset, a0, floor, a1, path[-1][1], d
                a += 1.0
            offset += 2.0


def main():
    pk3 = zipfile.ZipFile(os.path.join(cache_dir(), OPENARENA_PK3))
    seen = {}
    for name in sys.argv[1:]:
        vertices, triangles = q3bsp.read_bsp(pk3.read("maps/%s.bsp" % name))
        vertices = [tuple(c * QUAKE_UNIT_M for c in v) for v in vertices]
        for hit in scan(name, vertices, triangles):
            key = (hit[0], hit[1])
            seen[key] = seen.get(key, 0) + 1
            if seen[key] <= 3:
                category, m, axis, offset, a0, b0, a1, b1, d = hit
                print("%-11s %-12s axis %d at %6.2f m: a %6.2f (b %5.2f) -> %6.2f (b %5.2f) %s"
                      % (category, m, axis, offset, a0, b0, a1, b1, d), flush=True)


if __name__ == "__main__":
    main()
