"""What a finished troupe-tune study leaves: best.yaml, table.md, tune.json, convergence.png."""

import json
import os

import numpy as np

import bootstrap


def nested(settings):
    """{"timer.alarm_steps.red": 0, ...} as a parameter file's nested mapping."""
    out = {}
    for key, value in settings.items():
        node = out
        parts = key.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = value
    return out


def yaml_text(mapping, indent=0):
    lines = []
    for key, value in mapping.items():
        if isinstance(value, dict):
            lines.append(" " * indent + f"{key}:")
            lines.append(yaml_text(value, indent + 2))
        else:
            lines.append(" " * indent + f"{key}: {value}")
    return "\n".join(lines)


def number(value, integer):
    return str(int(round(value))) if integer else f"{value:.4g}"


def write(args, study, space, settings_of, fresh, per_candidate, table):
    best, baseline = study.best(), study.told[0]
    settings = settings_of(best["x"])
    tuned = {key: (int(settings[key]) if space[key][2] else settings[key]) for key in space}
    held = study.config["set"]
    world_names = [os.path.splitext(os.path.basename(w))[0] for w in args.world]
    candidates = len(study.told)
    search_s = study.search_s
    world_keys = sorted(k for k in {**held, **tuned} if table[k]["kind"] == "world")
    header = [f"# troupe-tune: {args.algorithm} tuned on {', '.join(world_names)}: {args.statistic} of {args.objective}",
              f"# over {args.seeds} seeds per world; candidate {best['number']} of {candidates}, {best['value']:.2f}",
              f"# (the study's parameters: {baseline['value']:.2f} on the same seeds). docs/TUNING.md"]
    body = {**held, **tuned}
    if world_keys:  # a parameter file holds the controllers' keys only
        header.append("# World keys, not in this file (set them in the world file or with --set): " +
                      ", ".join(f"{k} = {body[k]}" for k in world_keys))
    with open(os.path.join(args.out, "best.yaml"), "w") as f:
        f.write("\n".join(header) + "\n" + yaml_text(nested({k: v for k, v in body.items() if k not in world_keys})) + "\n")

    rows = ["| key | the study's value | tuned | range searched |", "|---|---|---|---|"]
    for key, (lo, hi, integer, default) in space.items():
        edge = " (at the edge)" if min(abs(tuned[key] - lo), abs(tuned[key] - hi)) <= 0.01 * (hi - lo) else ""
        rows.append(f"| `{key}` | {number(default, integer)} | {number(tuned[key], integer)}{edge} | "
                    f"{number(lo, integer)} to {number(hi, integer)} |")
    perf = []
    if args.eval_seeds > 0:
        perf = [f"On {args.eval_seeds} fresh seeds per world ({args.objective}, mean ± sd; the difference tuned − study "
                "with a 95 % bootstrap interval, paired by seed):", "",
                "| world | the study's parameters | tuned | difference |", "|---|---|---|---|"]
        for i, w in enumerate(world_names):
            a, b = np.array(fresh["study"][i]), np.array(fresh["tuned"][i])
            lo, hi = bootstrap.mean_interval(b - a, seed=7)
            perf.append(f"| {w} | {a.mean():.1f} ± {_sd(a):.1f} | {b.mean():.1f} ± {_sd(b):.1f} | "
                        f"{b.mean() - a.mean():+.1f} [{lo:+.1f}, {hi:+.1f}] |")
    text = [f"# {args.algorithm} tuned on {', '.join(world_names)}", "",
            f"Objective: {args.statistic} of {args.objective} over {args.seeds} seeds per world "
            f"({per_candidate} trials per candidate); {candidates} candidates, CMA-ES population {study.popsize}; "
            f"search {search_s:.0f} s with {args.jobs} jobs."
            + (f" Held: {', '.join(f'{k} = {v:g}' for k, v in held.items())}." if held else ""), "",
            f"Best: candidate {best['number']}, {best['value']:.2f} on the tuning seeds (the study's parameters: "
            f"{baseline['value']:.2f}).", "", *rows, "", *perf, ""]
    with open(os.path.join(args.out, "table.md"), "w") as f:
        f.write("\n".join(text))
    values = [(c["number"], c["value"]) for c in study.told]
    summary = {"algorithm": args.algorithm, "worlds": world_names, "objective": args.objective, "statistic": args.statistic,
               "seeds": args.seeds, "candidates": candidates, "popsize": study.popsize, "best_candidate": best["number"],
               "best_value": best["value"], "study_value": baseline["value"], "tuned": tuned,
               "study": {k: v[3] for k, v in space.items()}, "space": {k: [v[0], v[1]] for k, v in space.items()},
               "held": held, "fresh": fresh, "search_s": search_s, "jobs": args.jobs, "values": values}
    with open(os.path.join(args.out, "tune.json"), "w") as f:
        json.dump(summary, f, indent=1)
    if not args.no_plot:
        plot(args, values, per_candidate, baseline["value"], world_names)


def _sd(values):
    return float(values.std(ddof=1)) if len(values) > 1 else 0.0


def plot(args, values, per_candidate, study_value, world_names):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    numbers = np.array([n for n, _ in values])
    v = np.array([x for _, x in values])
    trials = (numbers + 1) * per_candidate
    best = np.maximum.accumulate(v)
    fig, ax = plt.subplots(figsize=(6.4, 3.6), dpi=120)
    ax.scatter(trials, v, s=8, color="0.6", label="candidates")
    ax.step(trials, best, where="post", color="C0", label="best so far")
    ax.axhline(study_value, color="C3", linestyle="--", label="the study's parameters")
    ax.set_xlabel("trials")
    ax.set_ylabel(f"{args.statistic} of {args.objective}")
    ax.set_title(f"{args.algorithm} on {', '.join(world_names)}")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "convergence.png"))
    plt.close(fig)
