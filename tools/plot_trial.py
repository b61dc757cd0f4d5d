#!/usr/bin/python3
"""Draws where a trial ended from its results.json: the arena, its walls and
home region, every puck not yet home in its colour (carried ones at their
robot's gripper), and every robot with its heading, name, what it did most,
and the reach of its obstacle sensing (0.6 m: the dashed circle; the strip
ahead of it that troupe's reading of Obstacle Detected looks at: the two
lines).

    plot_trial.py RESULTS.json --out PNG [--title TEXT]
"""
import argparse
import json
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches as patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

PUCK_COLOURS = {"red": "#d62728", "green": "#2ca02c", "blue": "#1f77b4"}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results")
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default=None)
    ap.add_argument("--obstacle-range-m", type=float, default=0.6)
    ap.add_argument("--path-half-width-m", type=float, default=0.2)
    ap.add_argument("--zoom", type=float, nargs=4, metavar=("X0", "X1", "Y0", "Y1"), help="show only this window (m)")
    a = ap.parse_args()
    r = json.load(open(a.results))
    w, h = r["arena"]["width_m"], r["arena"]["height_m"]
    home = r["home"]
    rr, pr = r["robot_radius_m"], r["puck_radius_m"]

    fig, ax = plt.subplots(figsize=(7, 7))
    ax.add_patch(patches.Rectangle((home["x_min_m"], home["y_min_m"]), home["x_max_m"] - home["x_min_m"],
                                   home["y_max_m"] - home["y_min_m"], color="#f3e9c6", zorder=0, label="home"))
    ax.add_patch(patches.Rectangle((0, 0), w, h, fill=False, lw=2, color="black"))
    for x0, y0, x1, y1 in r.get("walls", []):
        ax.plot([x0, x1], [y0, y1], color="black", lw=2)
    for p in r["pucks"]:
        if p["status"] in ("home", "removed"):
            continue
        ax.add_patch(patches.Circle((p["x_m"], p["y_m"]), pr, color=PUCK_COLOURS[p["colour"]], zorder=3))
    for robot in r["robots"]:
        x, y, yaw = robot["x_m"], robot["y_m"], robot["yaw_rad"]
        rr = robot.get("radius_m", r["robot_radius_m"])  # its own model's (older results: the one radius)
        ax.add_patch(patches.Circle((x, y), rr, fill=False, lw=1.5, color="#333333", zorder=4))
        ax.add_patch(patches.Circle((x, y), a.obstacle_range_m, fill=False, ls=":", lw=0.8, color="#888888", zorder=2))
        c, s = math.cos(yaw), math.sin(yaw)
        ax.plot([x, x + rr * c], [y, y + rr * s], color="#333333", lw=1.5, zorder=5)
        for side in (-1, 1):  # the strip ahead that Obstacle Detected looks at
            ox, oy = -s * side * a.path_half_width_m, c * side * a.path_half_width_m
            ax.plot([x + ox, x + ox + a.obstacle_range_m * c], [y + oy, y + oy + a.obstacle_range_m * s],
                    color="#bbbbbb", lw=0.8, zorder=2)
        behaviours = robot.get("behaviours", {})
        most = max(behaviours, key=lambda b: behaviours[b]["steps"]) if behaviours else ""
        carrying = " (carrying)" if robot.get("carrying") is not None else ""
        ax.annotate(f"{robot['name']}{carrying}\n{most.replace('_', ' ')}", (x, y), xytext=(0, rr * 120 + 6),
                    textcoords="offset points", ha="center", fontsize=7)
    if a.zoom:
        ax.set_xlim(a.zoom[0], a.zoom[1])
        ax.set_ylim(a.zoom[2], a.zoom[3])
    else:
        ax.set_xlim(-0.1, w + 0.1)
        ax.set_ylim(-0.1, h + 0.1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    home_n = sum(p["status"] == "home" for p in r["pucks"])
    ax.set_title(a.title or f"{r['world']} seed {r['seed']}: {r['status']} at {r['sim_time_s']:.0f} s, "
                 f"{home_n} of {len(r['pucks'])} pucks home", fontsize=9)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
