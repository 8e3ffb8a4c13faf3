"""Statistics of the evaluation: means with t confidence intervals, the Kruskal-Wallis test the
report uses (Sec. IV-B, p = 0.0307) and a paired test for the per-run differences."""

import math

import numpy as np
from scipy import stats


def mean_ci(values, confidence=0.95):
    """(mean, half-width) of a Student-t confidence interval; half-width 0 for fewer than 2."""
    values = np.asarray(values, dtype=float)
    if values.size == 0:
        return float("nan"), float("nan")
    mean = float(np.mean(values))
    if values.size < 2:
        return mean, 0.0
    sem = float(np.std(values, ddof=1)) / math.sqrt(values.size)
    return mean, float(stats.t.ppf(0.5 + confidence / 2.0, values.size - 1)) * sem


def kruskal(a, b):
    """Kruskal-Wallis H and p of two samples (p = 1 when all values are equal)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if np.all(np.concatenate([a, b]) == a.flat[0]):
        return 0.0, 1.0
    h, p = stats.kruskal(a, b)
    return float(h), float(p)


def wilcoxon(differences):
    """Two-sided Wilcoxon signed-rank p of paired differences (1 when all are zero)."""
    differences = np.asarray(differences, dtype=float)
    if np.count_nonzero(differences) == 0:
        return 1.0
    # Zero differences (unchanged selections) rule out the exact distribution: say so up front.
    method = "approx" if np.any(differences == 0) else "auto"
    return float(stats.wilcoxon(differences, method=method).pvalue)


def share_ci(successes, trials, confidence=0.95):
    """(share, low, high): Wilson score interval of a proportion."""
    if trials == 0:
        return float("nan"), float("nan"), float("nan")
    z = float(stats.norm.ppf(0.5 + confidence / 2.0))
    p = successes / float(trials)
    denominator = 1.0 + z * z / trials
    centre = (p + z * z / (2.0 * trials)) / denominator
    half = z * math.sqrt(p * (1.0 - p) / trials + z * z / (4.0 * trials * trials)) / denominator
    return p, max(0.0, centre - half), min(1.0, centre + half)
