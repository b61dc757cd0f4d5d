#!/usr/bin/python3
"""Draws docs/figures/scaling.png from the output of `tools/troupe bench`
(key: value lines): steps/s and robot-steps/s against team size, in process
(core_N_*) and lock-step over LCM with a data lane per robot process
(lockstep_scripted_* for 4, lcm_<N>r_<P>p_* beyond).

    tools/troupe bench > bench.txt; plot_scaling.py bench.txt docs/figures/scaling.png
"""
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    figures = {}
    for line in open(sys.argv[1]):
        k, _, v = line.partition(":")
        try:
            figures[k.strip()] = float(v)
        except ValueError:
            pass
    inproc = {4: figures.get("core_world_steps_per_s")}
    lcm = {4: (figures.get("lockstep_scripted_steps_per_s"), 4)}
    for k, v in figures.items():
        m = re.fullmatch(r"core_(\d+)_steps_per_s", k)
        if m:
            inproc[int(m[1])] = v
        m = re.fullmatch(r"lcm_(\d+)r_(\d+)p_steps_per_s", k)
        if m:
            lcm[int(m[1])] = (v, int(m[2]))
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, per_robot in zip(axes, (False, True)):
        for label, series, style in (("in process", {n: s for n, s in inproc.items() if s}, "o-"),
                                     ("lock-step over LCM, a data lane per process",
                                      {n: s for n, (s, _) in lcm.items() if s}, "s-")):
            ns = sorted(series)
            ax.plot(ns, [series[n] * (n if per_robot else 1) for n in ns], style, label=label)
        for n, (s, p) in lcm.items():
            if s:
                ax.annotate(f"{p} proc.", (n, s * (n if per_robot else 1)), textcoords="offset points", xytext=(4, -12), fontsize=7)
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        ax.set_xlabel("robots")
        ax.set_ylabel("robot-steps per second" if per_robot else "steps per second")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle("troupe: throughput against team size (env1's area per robot), 2 cores")
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
