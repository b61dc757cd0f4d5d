#!/usr/bin/python3
"""Writes a world file with N robots in an arena of env1's area per robot
(side 8.75 * sqrt(N / 4) m) and 6 pucks per robot: the scale worlds of
docs/PERFORMANCE.md, as a file, for runs over LCM and for the viewer.

    scale_world.py N OUT.yaml [--time-limit-s S]
"""
import argparse
import math


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("robots", type=int)
    ap.add_argument("out")
    ap.add_argument("--time-limit-s", type=float, default=43200)
    a = ap.parse_args()
    n = a.robots
    side = 8.75 * math.sqrt(n / 4)
    per_row = math.ceil(math.sqrt(n))
    spacing = side / 2 / per_row
    pucks = 6 * n
    cols = math.ceil(math.sqrt(pucks))
    counts = (pucks // 3, pucks // 3, pucks - 2 * (pucks // 3))
    with open(a.out, "w") as f:
        f.write(f"# {n} robots in {side:.2f} x {side:.2f} m (env1's area per robot), {pucks} pucks: tools/bench/scale_world.py\n")
        f.write(f"name: scale{n}\ntime_limit_s: {a.time_limit_s:g}\n")
        f.write(f"arena: {{width_m: {side:.4f}, height_m: {side:.4f}}}\n")
        f.write(f"home: {{x_min_m: 0.0, x_max_m: {side / 7:.4f}, y_min_m: 0.0, y_max_m: {side:.4f}}}\n")
        f.write("pucks:\n")
        f.write(f"  grid: {{x_min_m: {side / 7 + 0.5:.4f}, x_max_m: {side / 2 - 0.5:.4f}, y_min_m: 0.5, y_max_m: {side - 0.5:.4f},"
                f" columns: {cols}, rows: {cols}}}\n")
        f.write(f"  counts: {{red: {counts[0]}, green: {counts[1]}, blue: {counts[2]}}}\n  shuffle_seed: 1\nrobots:\n")
        for i in range(n):
            x = side / 2 + (i % per_row + 0.5) * spacing
            y = (i // per_row + 0.5) * spacing * 2
            f.write(f"  - {{name: robot{i}, x_m: {x:.4f}, y_m: {y:.4f}, heading_deg: 180}}\n")


if __name__ == "__main__":
    main()
