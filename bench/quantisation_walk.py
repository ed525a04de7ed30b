#!/usr/bin/env python3
"""How far the encoder counts' quantisation alone moves dead reckoning, in pure kinematics.

    /usr/bin/python3 bench/quantisation_walk.py [--trials N]

The default robot (wheel radius 0.036 m, 508.8 counts per revolution, wheel base 0.235 m) starts
from rest with both wheel angles at 0 and drives a curve at constant wheel speeds drawn per
trial (about 4.4-5.4 counts per 10 ms interval on one wheel and 3.9-4.7 or 4.5-5.4 on the
other). The truth integrates the wheels' true angle increments, dead reckoning the
increments of their floors, both with SPEC §5.1's mid-heading step. The heading difference
stays under one count (k/b = 1.9 mrad: it telescopes); the position difference does not.
Printed: the r.m.s. over trials of the position error across the heading after 3, 11, 101,
1001 and 3000 intervals, against k²/(4b), the across-heading offset of one interval's
fractional counts.
"""
import math
import random
import sys

K = 2.0 * math.pi * 0.036 / 508.8  # metres per count
B = 0.235


def step(pose, u_left, u_right):
    s_left, s_right = u_left * K, u_right * K
    ds, dtheta = 0.5 * (s_left + s_right), (s_right - s_left) / B
    x, y, theta = pose
    mid = theta + 0.5 * dtheta
    return x + ds * math.cos(mid), y + ds * math.sin(mid), theta + dtheta


def main():
    trials = 200
    if len(sys.argv) == 3 and sys.argv[1] == "--trials":
        trials = int(sys.argv[2])
    elif len(sys.argv) != 1:
        sys.exit("usage: quantisation_walk.py [--trials N]")
    marks = (2, 10, 100, 1000, 2999)
    rng = random.Random(1)
    print("k^2/(4b) = %.2e m" % (K * K / (4.0 * B)))
    for left_counts, right_counts in ((4.37, 3.91), (4.5, 4.5), (4.2, 4.5), (0.9, 1.3)):
        squares = [0.0] * len(marks)
        worst_heading = 0.0
        for _ in range(trials):
            v_left = left_counts * (1.0 + 0.2 * rng.random())
            v_right = right_counts * (1.0 + 0.2 * rng.random())
            truth = counted = (0.0, 0.0, 0.3)
            angle_left = angle_right = 0.0
            floor_left = floor_right = 0
            for i in range(marks[-1] + 1):
                angle_left += v_left
                angle_right += v_right
                next_left, next_right = math.floor(angle_left), math.floor(angle_right)
                truth = step(truth, v_left, v_right)
                counted = step(counted, next_left - floor_left, next_right - floor_right)
                floor_left, floor_right = next_left, next_right
                worst_heading = max(worst_heading, abs(truth[2] - counted[2]))
                if i in marks:
                    dx, dy = truth[0] - counted[0], truth[1] - counted[1]
                    across = -math.sin(counted[2]) * dx + math.cos(counted[2]) * dy
                    squares[marks.index(i)] += across * across
        rms = ["%.2e" % math.sqrt(s / trials) for s in squares]
        print("counts per interval ~%.2f, %.2f: across-heading error r.m.s. after %s intervals: %s m;"
              " worst heading error %.2e rad" % (left_counts, right_counts,
                                                 ", ".join(str(m + 1) for m in marks), ", ".join(rms),
                                                 worst_heading))


if __name__ == "__main__":
    main()
