#!/usr/bin/env python3
"""Where planar10 can put a foot while its hands hold a top (docs/locomotion.md, "A shelf before
a wall", session 15): the geometry behind issue 9's shallow shelves.

Random postures (pelvis anywhere before and above the block, any lean), the foot on a given
point by the leg's two-link IK (knee forward), each hand within 0.99 of the arm's length of its
hold (PostureMoves' bound), the joints within the limits, the torso, head, thigh and shin clear
of the block (their radii); prints how many of SAMPLES are valid per case. The block is x >= 2,
y <= 1 (a top at 1 m, its edge's corner at (2, 1)). Dimensions as src/character/Planar10.h;
hip flexion up to 2.3 rad and knee to 2.5 rad as Planar10.cpp, or raised to 2.6 / 2.7.
    bench/shelf_reach.py [SAMPLES]
"""
import math
import random
import sys

TORSO, HEAD, ARM, THIGH, SHIN = 0.52, 0.24, 0.99 * (0.30 + 0.33), 0.45, 0.49
TORSO_R, HEAD_R, THIGH_R, SHIN_R = 0.11, 0.09, 0.07, 0.05
TOP, EDGE = 1.0, 2.0


def clear(a, b, radius, skip_end=False):
    for k in range(8 if skip_end else 11):  # a sole on the top: its last tenth touches
        x, y = a[0] + (b[0] - a[0]) * k / 10, a[1] + (b[1] - a[1]) * k / 10
        if math.hypot(max(EDGE - x, 0.0), max(y - TOP, 0.0)) < radius:
            return False
    return True


def valid(rng, foot, hands, hip_limit, knee_limit):
    pelvis = (rng.uniform(1.2, 2.8), rng.uniform(0.6, 2.0))
    lean = rng.uniform(-1.2, 2.0)
    d = math.dist(pelvis, foot)
    if not 0.05 < d < THIGH + SHIN:
        return False
    inner = math.acos(max(-1.0, min(1.0, (THIGH ** 2 + d ** 2 - SHIN ** 2) / (2 * THIGH * d))))
    thigh = math.atan2(foot[0] - pelvis[0], foot[1] - pelvis[1]) - inner  # from straight up, forward +
    knee_bend = math.pi - math.acos(max(-1.0, min(1.0, (THIGH ** 2 + SHIN ** 2 - d ** 2) / (2 * THIGH * SHIN))))
    hip = lean + math.pi - thigh  # flexion
    if knee_bend > knee_limit or not -0.5 <= hip <= hip_limit:
        return False
    neck = (pelvis[0] + TORSO * math.sin(lean), pelvis[1] + TORSO * math.cos(lean))
    head = (neck[0] + HEAD * math.sin(lean), neck[1] + HEAD * math.cos(lean))
    knee = (pelvis[0] + THIGH * math.sin(thigh), pelvis[1] + THIGH * math.cos(thigh))
    if any(math.dist(neck, h) > ARM for h in hands):
        return False
    on_top = foot[1] <= TOP + 1e-9
    return (clear(pelvis, neck, TORSO_R) and clear(neck, head, HEAD_R) and clear(pelvis, knee, THIGH_R) and
            clear(knee, foot, SHIN_R, skip_end=on_top))


def main():
    samples = int(sys.argv[1]) if len(sys.argv) > 1 else 400000
    edge, first = (EDGE, TOP), (EDGE + 0.3, TOP)
    corner_foot = (EDGE - 0.10, TOP + 0.10)
    cases = [
        ("foot 0.10 m before and above the corner, a hand on the edge", corner_foot, [edge], 2.3, 2.5),
        ("the same, hip and knee limits raised", corner_foot, [edge], 2.6, 2.7),
        ("the same, no hand", corner_foot, [], 2.3, 2.5),
        ("foot 0.10 m straight above the corner, a hand on the edge", (EDGE, TOP + 0.10), [edge], 2.3, 2.5),
        ("foot 0.10 m before and above the corner, hands 0.3 and 0.5 m in", corner_foot, [first, (EDGE + 0.5, TOP)], 2.3, 2.5),
        ("foot on the top 0.3 m in, a hand on the edge", first, [edge], 2.3, 2.5),
        ("foot on the edge, hands 0.3 and 0.5 m in", edge, [first, (EDGE + 0.5, TOP)], 2.3, 2.5),
        ("the same, hip and knee limits raised", edge, [first, (EDGE + 0.5, TOP)], 2.6, 2.7),
    ]
    for name, foot, hands, hip_limit, knee_limit in cases:
        rng = random.Random(1)
        count = sum(valid(rng, foot, hands, hip_limit, knee_limit) for _ in range(samples))
        print("%-66s hip <= %.1f, knee <= %.1f rad: %6d of %d valid" % (name, hip_limit, knee_limit, count, samples))
    return 0


if __name__ == "__main__":
    sys.exit(main())
