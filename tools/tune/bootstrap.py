"""Percentile bootstrap intervals, seeded, so a report is the same on every run."""

import numpy as np


def mean_interval(values, level=0.95, resamples=10000, seed=1):
    """The interval of the mean of values at the given level."""
    values = np.asarray(values, dtype=float)
    if len(values) < 2:
        m = float(values.mean()) if len(values) else float("nan")
        return m, m
    rng = np.random.default_rng(seed)
    means = values[rng.integers(0, len(values), size=(resamples, len(values)))].mean(axis=1)
    tail = (1 - level) / 2 * 100
    return float(np.percentile(means, tail)), float(np.percentile(means, 100 - tail))
