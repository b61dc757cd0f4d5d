#!/usr/bin/python3
"""Draws an experiment's figures from its trial folders (ROOT/trials/*/).

    plot_results.py ROOT

Writes ROOT/figures/: util_mean.png and util_sd.png (grouped bars per
environment, one bar per algorithm: the study's Figures 2 and 3),
util_curve_<world>.png (mean Util_Final(t) to the end of the longest trial,
one line per algorithm, on a logarithmic time axis so that fast and slow
algorithms are both seen; the 1800 s and 3600 s horizons marked), and
timelines/<key>.png (each deposit as a coloured mark against time). Lists
the figures, relative to ROOT, in ROOT/figures.txt for summary.md to link.
Truncated trials are drawn as they stand; failed ones are left out.
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"red": "#d62728", "green": "#2ca02c", "blue": "#1f77b4"}
HORIZONS_S = (1800, 3600)


def load_trials(root):
    trials = []
    base = os.path.join(root, "trials")
    for name in sorted(os.listdir(base)):
        folder = os.path.join(base, name)
        meta_path = os.path.join(folder, "trial.json")
        result_path = os.path.join(folder, "results.json")
        if name.endswith(".partial") or not os.path.exists(meta_path) or not os.path.exists(result_path):
            continue
        with open(meta_path) as f:
            meta = json.load(f)
        if meta["status"] != "ok":
            continue
        with open(result_path) as f:
            meta["results"] = json.load(f)
        trials.append(meta)
    return trials


def label_groups(trials):
    """Names each trial's group: its world, with its team size where a world was run with
    several, and its condition where the experiment names conditions."""
    sizes, order, conditions = {}, {}, []
    for t in sorted(trials, key=lambda t: t["index"]):
        sizes.setdefault(t["world_name"], set()).add(t["robots"])
        if t.get("condition", "") not in conditions:
            conditions.append(t.get("condition", ""))
    for t in trials:
        several = len(sizes[t["world_name"]]) > 1
        group = f"{t['world_name']} ({t['robots']} robots)" if several else t["world_name"]
        condition = t.get("condition", "")
        if condition:
            group += f" / {condition}"
        t["group"] = group
        order[group] = (t["world_name"], t["robots"], conditions.index(condition))
    return order


def cells(trials):
    order = label_groups(trials)
    worlds = sorted(order, key=order.get)
    algorithms = []  # in the experiment's order: as they first appear in trial index order
    for t in sorted(trials, key=lambda t: t["index"]):
        if t["algorithm"] not in algorithms:
            algorithms.append(t["algorithm"])
    return worlds, algorithms


def stats(values):
    if not values:
        return 0.0, 0.0
    mean = sum(values) / len(values)
    if len(values) < 2:
        return mean, 0.0
    return mean, math.sqrt(sum((v - mean) ** 2 for v in values) / (len(values) - 1))


def grouped_bars(trials, worlds, algorithms, which, path, ylabel, title):
    fig, ax = plt.subplots(figsize=(max(8, 1.1 * len(worlds)), 4.5))
    width = 0.8 / max(1, len(algorithms))
    for i, a in enumerate(algorithms):
        means, sds = [], []
        for w in worlds:
            m, s = stats([t["results"]["util_final"] for t in trials if t["group"] == w and t["algorithm"] == a])
            means.append(m)
            sds.append(s)
        xs = [k + (i - (len(algorithms) - 1) / 2) * width for k in range(len(worlds))]
        if which == "mean":
            ax.bar(xs, means, width, yerr=sds, capsize=3, label=a)
        else:
            ax.bar(xs, sds, width, label=a)
    ax.set_xticks(range(len(worlds)))
    ax.set_xticklabels([w.replace(" (", "\n(").replace(" / ", "\n") for w in worlds], fontsize=8 if len(worlds) > 6 else 10)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    if which == "mean":
        ax.set_ylim(0, 105)
    # Below the axes: inside, it would hide the first group's bars.
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1 if len(worlds) < 6 else -0.18), ncol=len(algorithms))
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def util_curve(trial, grid):
    r = trial["results"]
    ordered = r["colours"]["green"]["total"] + r["colours"]["blue"]["total"]
    deposits = sorted(r["deposits"], key=lambda d: d["step"])
    out, util, k = [], 0.0, 0
    for step in grid:
        while k < len(deposits) and deposits[k]["step"] <= step:
            util += deposits[k]["util_gain"]
            k += 1
        out.append(100.0 * util / ordered if ordered else 100.0)
    return out


def main(root):
    trials = load_trials(root)
    figures_dir = os.path.join(root, "figures")
    os.makedirs(os.path.join(figures_dir, "timelines"), exist_ok=True)
    figures = []
    if not trials:
        open(os.path.join(root, "figures.txt"), "w").close()
        return
    worlds, algorithms = cells(trials)

    grouped_bars(trials, worlds, algorithms, "mean", os.path.join(figures_dir, "util_mean.png"),
                 "Util_Final (mean ± sd)", "Mean Util_Final per environment")
    figures.append("figures/util_mean.png")
    grouped_bars(trials, worlds, algorithms, "sd", os.path.join(figures_dir, "util_sd.png"),
                 "standard deviation of Util_Final", "Standard deviation of Util_Final per environment")
    figures.append("figures/util_sd.png")

    for w in worlds:
        fig, ax = plt.subplots(figsize=(8, 4.5))
        in_world = [t for t in trials if t["group"] == w]
        last = max(t["results"]["steps"] for t in in_world)
        dt = in_world[0]["results"]["time_step_s"]
        first = max(1, int(10 / dt))  # from 10 s, on a logarithmic axis
        grid = sorted({int(first * (last / first) ** (i / 400)) for i in range(401)} | {last})
        for a in algorithms:
            curves = [util_curve(t, grid) for t in in_world if t["algorithm"] == a]
            if not curves:
                continue
            mean = [sum(c[i] for c in curves) / len(curves) for i in range(len(grid))]
            ax.plot([s * dt for s in grid], mean, label=f"{a} ({len(curves)} trials)")
        for h in HORIZONS_S:
            ax.axvline(h, color="#999999", ls="--", lw=0.8)
        ax.set_xscale("log")
        ax.set_xlabel("simulated time (s), to the end of the longest trial")
        ax.set_ylabel("Util so far, normalised (x100)")
        ax.set_title(f"Mean Util(t) in {w} (dashed: the 1800 s and 3600 s horizons)")
        ax.legend()
        fig.tight_layout()
        path = "figures/util_curve_" + w.replace(" (", "_").replace(" robots)", "robots").replace(" / ", "_") + ".png"
        fig.savefig(os.path.join(root, path), dpi=100)
        plt.close(fig)
        figures.append(path)

    for t in trials:
        r = t["results"]
        fig, ax = plt.subplots(figsize=(8, 1.8))
        for d in r["deposits"]:
            ax.plot(d["step"] * r["time_step_s"], 0, "|", color=COLOURS[d["colour"]], markersize=28, mew=2.5)
        ax.set_yticks([])
        ax.set_xlim(0, max(1.0, r["sim_time_s"]))
        ax.set_xlabel("simulated time (s)")
        ax.set_title(f"{t['world_name']} {t['algorithm']} trial {t['trial']}: Util_Final {r['util_final']:.1f}", fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(figures_dir, "timelines", f"{t['key']}.png"), dpi=80)
        plt.close(fig)

    with open(os.path.join(root, "figures.txt"), "w") as f:
        f.write("\n".join(figures) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_results.py RESULTS_FOLDER")
    main(sys.argv[1])
