#!/usr/bin/python3
"""How the study's comparisons move with the readings (docs/READINGS.md).

    tools/readings_report.py RESULTS_DIR [--out DIR] [--bin BUILD/bin]

RESULTS_DIR is a finished run of tools/experiments/readings.yaml (or any
experiment with readings and layouts). The algorithms are those of the
results, named and ordered as `troupe-run keys` lists them. Per world and
reading: each algorithm's mean Util_Final (the mean of its layouts' means) with a 95 %
interval, its rank, and the three pairwise differences with 95 % intervals,
all from a cluster bootstrap: layouts drawn with replacement, each with all
its trials (so the interval holds both how trials vary and how layouts do,
each counted once); the two algorithms of a difference share the drawn
layouts. Every later algorithm is compared with every earlier one. A difference
"keeps its sign" under a reading when its interval lies on the same side of
0 as under the default reading. Writes DIR/readings_tables.md and
DIR/figures/readings_signs.png.
"""

import argparse
import csv
import os
import sys
from collections import defaultdict

import numpy as np

import troupe_keys

RESAMPLES = 4000
# The algorithms of the results, in the table's order, their pairs (later − earlier),
# their short labels and column heads: set by use() from troupe-run keys.
ALGORITHMS, PAIRS, SHORT, TITLE = (), (), {}, {}


def use(keys, present):
    """Takes the algorithms of the results (present), in the order of troupe-run keys."""
    global ALGORITHMS, PAIRS, SHORT, TITLE
    unknown = sorted(set(present) - set(keys.names))
    if unknown:
        sys.exit(f"readings_report: the results name algorithms troupe-run keys does not know: {', '.join(unknown)} "
                 f"(it knows {', '.join(keys.names)})")
    ALGORITHMS = tuple(a for a in keys.names if a in present)
    PAIRS = tuple((ALGORITHMS[j], ALGORITHMS[i]) for i in range(len(ALGORITHMS)) for j in range(i + 1, len(ALGORITHMS)))
    SHORT = {a: keys.short(a) for a in ALGORITHMS}
    TITLE = {a: keys.title(a) for a in ALGORITHMS}


def load(path):
    """{(cell, reading, algorithm): {layout: [Util_Final, ...]}} of the trials that ran. A cell is
    the world, with the parameter file, team size and condition where they are not the default."""
    cells = defaultdict(lambda: defaultdict(list))
    failed = 0
    with open(path) as f:
        for row in csv.DictReader(f):
            if row["status"] == "failed":
                failed += 1
                continue
            cell = row["world"] + "".join(f"/{v}" for v in (row["params"], row["condition"]) if v not in ("", "default"))
            if row["robots"] != "4":
                cell += f"/{row['robots']} robots"
            cells[(cell, row["reading"] or "default", row["algorithm"])][row["layout"] or "own"].append(float(row["util_final"]))
    return cells, failed


def layout_means(by_layout, layouts):
    """Each layout's mean Util_Final (nan for a layout with no trial)."""
    return np.array([np.mean(by_layout[l]) if by_layout.get(l) else np.nan for l in layouts])


def resampled_means(means, layout_draws):
    """The mean of the drawn layouts' means, for each row of draws."""
    return np.nanmean(means[layout_draws], axis=1)


def interval(samples):
    return float(np.percentile(samples, 2.5)), float(np.percentile(samples, 97.5))


def sign(lo, hi):
    return "+" if lo > 0 else "−" if hi < 0 else "0"


def analyse(cells):
    worlds = sorted({w for w, _, _ in cells})
    readings = []
    for _, r, _ in cells:
        if r not in readings:
            readings.append(r)
    if "default" in readings:
        readings.remove("default")
        readings.insert(0, "default")
    out = {}
    for w in worlds:
        for r in readings:
            if not all((w, r, a) in cells for a in ALGORITHMS):
                continue
            layouts = sorted(set().union(*(cells[(w, r, a)].keys() for a in ALGORITHMS)))
            m = {a: layout_means(cells[(w, r, a)], layouts) for a in ALGORITHMS}
            rng = np.random.default_rng(12345)  # the same draws for every cell: a report reads the same every run
            draws = rng.integers(0, len(layouts), size=(RESAMPLES, len(layouts)))
            means = {a: resampled_means(m[a], draws) for a in ALGORITHMS}
            entry = {"n": {a: sum(len(x) for x in cells[(w, r, a)].values()) for a in ALGORITHMS}, "layouts": len(layouts),
                     "mean": {a: float(np.nanmean(m[a])) for a in ALGORITHMS},
                     "ci": {a: interval(means[a]) for a in ALGORITHMS}, "diff": {}}
            for a, b in PAIRS:
                lo, hi = interval(means[a] - means[b])
                entry["diff"][(a, b)] = (entry["mean"][a] - entry["mean"][b], lo, hi, sign(lo, hi))
            entry["rank"] = sorted(ALGORITHMS, key=lambda a: -entry["mean"][a])
            out[(w, r)] = entry
    return worlds, readings, out


def layout_table(cells, worlds):
    count = len(next(iter(cells.values())))
    lines = [f"| world | algorithm | own layout | all {count} layouts | lowest layout | highest layout |", "|---|---|---|---|---|---|"]
    for w in worlds:
        for a in ALGORITHMS:
            by = cells.get((w, "default", a))
            if not by:
                continue
            per = {l: float(np.mean(x)) for l, x in by.items()}
            low, high = min(per, key=per.get), max(per, key=per.get)
            allv = np.concatenate([np.array(x) for x in by.values()])
            lines.append(f"| {w} | {a} | {per.get('own', float('nan')):.1f} | {allv.mean():.1f} | {per[low]:.1f} ({low}) | "
                         f"{per[high]:.1f} ({high}) |")
    return lines


def tables(worlds, readings, res, cells, failed):
    lines = []
    for w in worlds:
        lines += [f"### {w}", "",
                  "| reading | " + " | ".join(TITLE[a] for a in ALGORITHMS) + " | ranking | " +
                  " | ".join(f"{SHORT[a]} − {SHORT[b]}" for a, b in PAIRS) + " |",
                  "|---|" + "---|" * (len(ALGORITHMS) + 1 + len(PAIRS))]
        for r in readings:
            e = res.get((w, r))
            if not e:
                continue
            cols = [f"{e['mean'][a]:.1f} [{e['ci'][a][0]:.1f}, {e['ci'][a][1]:.1f}]" for a in ALGORITHMS]
            rank = " > ".join(SHORT[a] for a in e["rank"])
            diffs = []
            base = res.get((w, "default"))
            for pair in PAIRS:
                m, lo, hi, s = e["diff"][pair]
                changed = base is not None and base["diff"][pair][3] != s
                text = f"{m:+.1f} [{lo:+.1f}, {hi:+.1f}]"
                diffs.append(f"**{text}**" if changed else text)
            lines.append(f"| {r} | " + " | ".join(cols) + f" | {rank} | " + " | ".join(diffs) + " |")
        lines.append("")
    lines += ["Bold: the difference's interval is on another side of 0 than under the default reading "
              "(or spans 0 where the default's does not, or the other way).", ""]
    lines += ["### The layout alone (default reading)", "", *layout_table(cells, worlds), ""]
    if failed:
        lines += [f"{failed} trials failed and are left out.", ""]
    return lines


def figure(worlds, readings, res, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap
    rows = [(w, p) for w in worlds for p in PAIRS]
    grid = np.zeros((len(rows), len(readings)))
    fig, ax = plt.subplots(figsize=(1.2 + 1.05 * len(readings), 0.9 + 0.36 * len(rows)), dpi=120)
    code = {"−": 0, "0": 1, "+": 2}
    for i, (w, p) in enumerate(rows):
        for j, r in enumerate(readings):
            e = res.get((w, r))
            if e is None:
                grid[i, j] = np.nan
                continue
            m, lo, hi, s = e["diff"][p]
            grid[i, j] = code[s]
            base = res.get((w, "default"))
            kept = base is None or base["diff"][p][3] == s
            ax.text(j, i, f"{m:+.0f}" + ("" if kept else " !"), ha="center", va="center", fontsize=7,
                    color="black", fontweight="normal" if kept else "bold")
    ax.imshow(grid, cmap=ListedColormap(["#e8a0a0", "#dddddd", "#9fd49f"]), vmin=0, vmax=2, aspect="auto")
    ax.set_xticks(range(len(readings)), readings, rotation=35, ha="right", fontsize=8)
    ax.set_yticks(range(len(rows)), [f"{w}: {SHORT[a]} − {SHORT[b]}" for w, (a, b) in rows], fontsize=8)
    for k in range(1, len(worlds)):
        ax.axhline(k * len(PAIRS) - 0.5, color="white", linewidth=2)
    ax.set_title("Util_Final differences (95 % intervals): green > 0, red < 0, grey spans 0\n! the sign is not the default reading's", fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("results", help="the experiment's results folder (with trials.csv)")
    p.add_argument("--out", default=None, help="where readings_tables.md and figures/ go (default: the results folder)")
    p.add_argument("--bin", default=None, help="where troupe-run is, for the algorithms' names (default: build/bin)")
    a = p.parse_args(argv)
    out = a.out or a.results
    path = os.path.join(a.results, "trials.csv")
    if not os.path.exists(path):
        sys.exit(f"readings_report: no {path} (run the experiment first)")
    try:
        keys = troupe_keys.load(a.bin)
    except troupe_keys.KeysError as e:
        sys.exit(f"readings_report: {e}")
    cells, failed = load(path)
    use(keys, {alg for _, _, alg in cells})
    if len(ALGORITHMS) < 2:
        sys.exit(f"readings_report: {path} holds {len(ALGORITHMS)} algorithm(s); the report compares two or more")
    worlds, readings, res = analyse(cells)
    if not res:
        sys.exit(f"readings_report: no world with all of its algorithms ({', '.join(ALGORITHMS)}) under a reading")
    os.makedirs(os.path.join(out, "figures"), exist_ok=True)
    with open(os.path.join(out, "readings_tables.md"), "w") as f:
        f.write("\n".join(tables(worlds, readings, res, cells, failed)))
    figure(worlds, readings, res, os.path.join(out, "figures", "readings_signs.png"))
    print(f"readings_report: {os.path.join(out, 'readings_tables.md')}, {os.path.join(out, 'figures', 'readings_signs.png')}")


if __name__ == "__main__":
    main(sys.argv[1:])
