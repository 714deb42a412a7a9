"""Floor profiles of a vertical section: what a walker meets along a slice.

A section is a list of 2D segments (a along the plane, b up, metres). `crossings(a)` are the
heights where the vertical line at a meets the section; a floor at a is a crossing with at
least `MIN_HEADROOM` of free space above it (the next crossing up, or none). Used by
make_corpus.py to put start and goal on the ground and to measure what each scene holds,
and by find_windows.py to look for features in game levels.
"""
import bisect
import math

MIN_HEADROOM = 1.0   # m: below this nobody passes, not even crawling
STANDING_HEADROOM = 1.9
GAP_DEPTH = 0.5      # m: a floor this far below the walk's level under a stride is a pit


def slice_triangles(vertices, triangles, axis, offset, up=2):
    """Segments where the plane `coordinate[axis] == offset` cuts the triangles.

    Plane coordinates: a = the remaining horizontal axis, b = the `up` axis."""
    other = 3 - axis - up
    segments = []
    for tri in triangles:
        p = [vertices[i] for i in tri]
        d = [q[axis] - offset for q in p]
        if (d[0] > 0 and d[1] > 0 and d[2] > 0) or (d[0] < 0 and d[1] < 0 and d[2] < 0):
            continue
        points = []
        for i in range(3):
            j = (i + 1) % 3
            if (d[i] <= 0) != (d[j] <= 0) and d[i] != d[j]:
                t = d[i] / (d[i] - d[j])
                points.append((p[i][other] + t * (p[j][other] - p[i][other]),
                               p[i][up] + t * (p[j][up] - p[i][up])))
        if len(points) == 2 and points[0] != points[1]:
            segments.append((points[0], points[1]))
    return segments


class Profile:
    def __init__(self, segments):
        self.segments = [s for s in segments if abs(s[0][0] - s[1][0]) > 1e-9]
        self.walls = sorted((s[0][0], min(s[0][1], s[1][1]), max(s[0][1], s[1][1]))
                            for s in segments if abs(s[0][0] - s[1][0]) <= 1e-9)
        self.segments.sort(key=lambda s: min(s[0][0], s[1][0]))
        self.starts = [min(s[0][0], s[1][0]) for s in self.segments]
        self.longest = max((abs(s[0][0] - s[1][0]) for s in self.segments), default=0.0)

    def crossings(self, a):
        hi = bisect.bisect_right(self.starts, a)
        lo = bisect.bisect_left(self.starts, a - self.longest)
        heights = []
        for (a0, b0), (a1, b1) in self.segments[lo:hi]:
            if min(a0, a1) <= a <= max(a0, a1):
                heights.append(b0 + (a - a0) / (a1 - a0) * (b1 - b0))
        return sorted(heights)

    def floors(self, a, min_headroom=MIN_HEADROOM):
        """[(height, headroom)] of every floor at a, lowest first."""
        c = self.crossings(a)
        out = []
        for i, h in enumerate(c):
            above = c[i + 1] - h if i + 1 < len(c) else math.inf
            if above >= min_headroom:
                out.append((h, above))
        return out

    def ground_below(self, a, below=math.inf, min_headroom=MIN_HEADROOM):
        """The highest floor at a no higher than `below`, as (height, headroom), or None."""
        best = None
        for h, room in self.floors(a, min_headroom):
            if h <= below:
                best = (h, room)
        return best

    def walk(self, a0, a1, b0, step=0.1):
        """Follows the floor from (a0, ground under b0) to a1, taking at each step the floor
        nearest the current height. Returns [(a, height, headroom)] or None where no floor."""
        first = self.ground_below(a0, b0)
        if first is None:
            return None
        path = [(a0, first[0], first[1])]
        n = max(1, int(round(abs(a1 - a0) / step)))
        for k in range(1, n + 1):
            a = a0 + (a1 - a0) * k / n
            floors = self.floors(a)
            if not floors:
                path.append((a, None, None))
                continue
            last = next((p[1] for p in reversed(path) if p[1] is not None), first[0])
            h, room = min(floors, key=lambda f: abs(f[0] - last))
            path.append((a, h, room))
        return path

    def walls_crossed(self, path):
        """The vertical faces a walk along `path` runs into: [(a, bottom, top)] of each wall
        between two samples that reaches into the band from just above the higher of their
        floors up to MIN_HEADROOM over it, where not even a crawl passes. A riser or a ledge's
        face ends at the floor above it and a low ceiling's lintel starts above the band, so
        neither counts; a jamb or a pillar the plane cuts does. Over a gap (no floor) the last
        floor is the reference, and so it is over a pit (a floor more than GAP_DEPTH below it:
        the pit's sides are not in the way of a stride over it)."""
        crossed = []
        last = None
        for i, ((a0, h0, _), (a1, h1, _)) in enumerate(zip(path, path[1:])):
            # the sample after the pair too: a riser's face that falls on a1 belongs to the
            # floor beyond it
            h2 = path[i + 2][1] if i + 2 < len(path) else None
            floors = [h for h in (h0, h1, h2) if h is not None and (last is None or h >= last - GAP_DEPTH)]
            floor = max(floors) if floors else last
            last = next((h for h in (h1, h0) if h in floors), last)
            if floor is None:
                continue
            lo, hi = floor + 0.05, floor + MIN_HEADROOM
            left, right = min(a0, a1), max(a0, a1)
            k = bisect.bisect_right(self.walls, (left, math.inf, math.inf))
            while k < len(self.walls) and self.walls[k][0] <= right:
                _, bottom, top = self.walls[k]
                if bottom < hi and top > lo:
                    crossed.append(self.walls[k])
                k += 1
        return crossed


def describe(path):
    """Measured features of a walk: rises and drops (height changes over 0.3 m), slope,
    headroom, gaps. Used for the corpus table in docs/corpus.md."""
    heights = [p for p in path if p[1] is not None]
    rises, drops, slopes = [], [], []
    for i in range(len(heights) - 1):
        (a0, h0, _), (a1, h1, _) = heights[i], heights[i + 1]
        dh = h1 - h0
        run = abs(a1 - a0)
        if run < 0.31 and dh > 0.15:
            rises.append(dh)
        elif run < 0.31 and dh < -0.15:
            drops.append(-dh)
        elif run > 0:
            slopes.append(math.degrees(math.atan2(abs(dh), run)))
    # A gap: a run of samples with no floor, or a floor more than GAP_DEPTH below the level
    # before it, that ends on a floor back within 0.3 m of that level (a pit one strides
    # over; a drop that goes on is a drop). Samples are 0.1 m apart along the walk.
    gap = 0.0
    run, level = 0.0, None
    for p in path:
        if p[1] is None or (level is not None and p[1] < level - GAP_DEPTH):
            run += 0.1
            continue
        if run and level is not None and abs(p[1] - level) <= 0.3:
            gap = max(gap, run)
        run, level = 0.0, p[1]
    return {
        "max_rise_m": round(max(rises, default=0.0), 2),
        "risers": len(rises),
        "max_drop_m": round(max(drops, default=0.0), 2),
        "max_slope_deg": round(max(slopes, default=0.0), 1),
        "min_headroom_m": round(min((p[2] for p in heights), default=math.inf), 2),
        "gap_m": round(gap, 1),
        "climb_m": round(heights[-1][1] - heights[0][1], 2) if heights else 0.0,
    }
