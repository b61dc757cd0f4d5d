#!/usr/bin/python3
"""The tables of docs/TUNING.md from a finished tools/tune/protocol.sh run.

    tools/tune/protocol_report.py results/tuning [--bin BUILD/bin] > tables.md

The algorithms are those of `troupe-run keys` that have keys of their own to
tune, in its order, as far as the run holds them.
"""

import argparse
import csv
import json
import os
import sys

import numpy as np

import bootstrap

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import troupe_keys  # noqa: E402

SCOPES = (("env1-final", "env1, Util_Final"), ("env1-3600", "env1, Util @ 3600 s"), ("all-3600", "env1–4 at once, @ 3600 s"),
          ("env2-3600", "env2 alone, @ 3600 s"), ("env3-3600", "env3 alone, @ 3600 s"), ("env4-3600", "env4 alone, @ 3600 s"))
ALGORITHMS = ()  # set by main() from troupe-run keys: the algorithms with keys of their own
KEYS = None


def load(root):
    out = {}
    for scope, _ in SCOPES:
        for a in ALGORITHMS:
            path = os.path.join(root, f"{scope}-{a}", "tune.json")
            if os.path.exists(path):
                out[(scope, a)] = json.load(open(path))
    return out


def number(v, integer):
    return str(int(v)) if integer else f"{v:.3f}"


def parameters(tunes):
    lines = []
    for a in ALGORITHMS:
        scopes = [(s, label) for s, label in SCOPES if (s, a) in tunes]
        if not scopes:
            continue
        first = tunes[(scopes[0][0], a)]
        lines += ["| key | the study's | " + " | ".join(l for _, l in scopes) + " |",
                  "|---|---|" + "---|" * len(scopes)]
        for key in first["study"]:
            integer = KEYS.keys[key]["integer"] if key in KEYS.keys else False
            short = key.split(".", 1)[1]
            cells = []
            for s, _ in scopes:
                t = tunes[(s, a)]
                lo, hi = t["space"][key]
                v = t["tuned"][key]
                edge = " ◂" if min(abs(v - lo), abs(v - hi)) <= 0.01 * (hi - lo) else ""
                cells.append(number(v, integer) + edge)
            lines.append(f"| `{short}` | {number(first['study'][key], integer)} | " + " | ".join(cells) + " |")
        lines.append("")
    return lines


def searches(tunes):
    lines = ["| tuned for | algorithm | candidates × trials | search | best on the tuning seeds (the study's) | fresh seeds: the study's | tuned | tuned − study [95 %] |",
             "|---|---|---|---|---|---|---|---|"]
    for s, label in SCOPES:
        for a in ALGORITHMS:
            t = tunes.get((s, a))
            if not t:
                continue
            per = len(t["worlds"]) * t["seeds"]
            fresh = t["fresh"]
            study = np.concatenate([np.array(v) for v in fresh["study"]])  # per world, all worlds
            tuned = np.concatenate([np.array(v) for v in fresh["tuned"]])
            lo, hi = bootstrap.mean_interval(tuned - study, seed=7)
            lines.append(f"| {label} | {a} | {t['candidates']} × {per} | {t['search_s'] / 60:.1f} min | "
                         f"{t['best_value']:.1f} ({t['study_value']:.1f}) | {study.mean():.1f} | {tuned.mean():.1f} | "
                         f"{tuned.mean() - study.mean():+.1f} [{lo:+.1f}, {hi:+.1f}] |")
    return lines + [""]


def paper(root):
    path = os.path.join(root, "paper", "summary.csv")
    if not os.path.exists(path):
        return []
    rows = list(csv.DictReader(open(path)))
    params = []
    for r in rows:
        if r["params"] not in params:
            params.append(r["params"])
    names = {"default": "the study's"}
    names.update({f"{s}.yaml": label for s, label in SCOPES})
    algorithms = [a for a in ALGORITHMS if any(r["algorithm"] == a for r in rows)]
    out = []
    for column, title in (("util_final", "Util_Final (mean ± sd, five trials, each run until every puck is home)"),
                          ("util_3600s", "Util at 3600 s (mean)")):
        out += [f"**{title}**", "", "| world | algorithm | " + " | ".join(names.get(p, p) for p in params) + " |",
                "|---|---|" + "---|" * len(params)]
        cells = {(r["world"], r["algorithm"], r["params"]): r for r in rows}
        for w in sorted({r["world"] for r in rows}):
            for a in algorithms:
                line = []
                for p in params:
                    r = cells.get((w, a, p))
                    if r is None:
                        line.append("–")
                    elif column == "util_final":
                        extra = f" ({r['trials_truncated']} truncated)" if r["trials_truncated"] not in ("", "0") else ""
                        line.append(f"{float(r['util_final_mean']):.1f} ± {float(r['util_final_sd']):.1f}{extra}")
                    else:
                        line.append(f"{float(r['util_3600s_mean']):.1f}" if r.get("util_3600s_mean") else "–")
                out.append(f"| {w} | {a} | " + " | ".join(line) + " |")
        out.append("")
    finish = ["**Time to finish (s, mean of the done trials)**", "", "| world | algorithm | " + " | ".join(names.get(p, p) for p in params) + " |",
              "|---|---|" + "---|" * len(params)]
    cells = {(r["world"], r["algorithm"], r["params"]): r for r in rows}
    for w in sorted({r["world"] for r in rows}):
        for a in algorithms:
            finish.append(f"| {w} | {a} | " + " | ".join(
                (f"{float(cells[(w, a, p)]['finish_s_mean']):.0f}" if cells.get((w, a, p)) and cells[(w, a, p)]["finish_s_mean"] else "–")
                for p in params) + " |")
    return out + finish + [""]


def main(argv):
    global ALGORITHMS, KEYS
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("root", nargs="?", default="results/tuning", help="the protocol's results folder")
    p.add_argument("--bin", default=None, help="where troupe-run is, for the algorithms and their keys (default: build/bin)")
    a = p.parse_args(argv)
    try:
        KEYS = troupe_keys.load(a.bin)
    except troupe_keys.KeysError as e:
        sys.exit(f"protocol_report: {e}")
    ALGORITHMS = tuple(name for name in KEYS.names if KEYS.keys_of(name))
    root = a.root
    tunes = load(root)
    print("\n".join(["### The tuned parameters", "", *parameters(tunes), "### The searches", "", *searches(tunes),
                     "### The paper's experiment with each tuned parameter file", "", *paper(root)]))


if __name__ == "__main__":
    main(sys.argv[1:])
