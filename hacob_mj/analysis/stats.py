"""Mann-Whitney U tests between conditions, with the paper's star notation."""
from __future__ import annotations

import itertools
import math

import numpy as np

STARS = ((1e-4, "****"), (1e-3, "***"), (1e-2, "**"), (5e-2, "*"))


def stars(p: float) -> str:
    """'*' p<0.05, '**' p<0.01, '***' p<0.001, '****' p<0.0001, '' otherwise."""
    for threshold, mark in STARS:
        if p < threshold:
            return mark
    return ""


def format_p(p: float) -> str:
    """A p-value for a table: two significant digits, '<1e-4' below the paper's smallest star."""
    return f"{p:.2g}" if p >= 1e-4 else "<1e-4"


def mann_whitney(a, b) -> tuple[float, float]:
    """Two-sided Mann-Whitney U of samples a and b: (U of a, p). Identical constant samples
    give p = 1 (no evidence of a difference) instead of scipy's NaN."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if a.size == 0 or b.size == 0:
        raise ValueError("mann_whitney: both samples need at least one value")
    from scipy.stats import mannwhitneyu    # here, as below: scipy.stats costs a worker ~1 s to import
    u, p = mannwhitneyu(a, b, alternative="two-sided")
    p = float(p)
    return float(u), (1.0 if math.isnan(p) else p)


def pairwise(samples: dict[str, dict[str, list]], measures) -> list[dict]:
    """Every pair of conditions (in the given order) on every measure.

    ``samples[condition][measure]`` is the per-trial values.
    """
    tests = []
    for measure in measures:
        for a, b in itertools.combinations(samples, 2):
            u, p = mann_whitney(samples[a][measure], samples[b][measure])
            tests.append({"measure": measure, "a": a, "b": b, "u": u, "p": p, "stars": stars(p)})
    return tests


def binomial_ci(k: int, n: int, level: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a proportion k / n, in percent (scipy's binomtest)."""
    from scipy.stats import binomtest
    if isinstance(k, bool) or isinstance(n, bool) or not 0 <= int(k) <= int(n) or int(n) < 1:
        raise ValueError(f"binomial_ci: need 0 <= k <= n and n >= 1, got k={k!r}, n={n!r}")
    ci = binomtest(int(k), int(n)).proportion_ci(confidence_level=level, method="wilson")
    return 100.0 * float(ci.low), 100.0 * float(ci.high)


def median_ci(values, level: float = 0.95) -> tuple[float, float, float]:
    """Distribution-free interval for a median from order statistics: (lo, hi, coverage).

    The j-th smallest and j-th largest of n values bracket the median with probability
    1 - 2 P(Binomial(n, 1/2) < j); j is the largest rank that keeps this at or above
    ``level``. Below 6 values no pair reaches 95 %: the interval is then (min, max), and
    ``coverage`` says how much less it is.
    """
    from scipy.stats import binom
    x = np.sort(np.asarray(values, dtype=float))
    n = x.size
    if n < 1:
        raise ValueError("median_ci: need at least one value, got none")
    if not np.all(np.isfinite(x)):
        raise ValueError(f"median_ci: values must be finite, got {x[~np.isfinite(x)][0]} among {n}")
    j = 1
    while j + 1 <= (n + 1) // 2 and 1 - 2 * binom.cdf(j, n, 0.5) >= level:
        j += 1
    return float(x[j - 1]), float(x[n - j]), float(1 - 2 * binom.cdf(j - 1, n, 0.5))


def fisher(k1: int, n1: int, k2: int, n2: int) -> float:
    """Two-sided Fisher exact test of two proportions k1 / n1 and k2 / n2: p."""
    from scipy.stats import fisher_exact
    return float(fisher_exact([[k1, n1 - k1], [k2, n2 - k2]]).pvalue)


def holm(pvalues) -> list[float]:
    """Holm's step-down adjustment of a family of p-values, in their order: the i-th smallest
    of m is multiplied by (m - i + 1), made non-decreasing along that order and capped at 1.
    A test is significant at level a after the correction when its adjusted p is below a;
    this controls the chance of any false difference in the family, with no assumption on
    how the tests depend on each other (those of one comparison share their trials)."""
    p = np.asarray(pvalues, dtype=float)
    if p.ndim != 1 or np.isnan(p).any() or ((p < 0) | (p > 1)).any():
        raise ValueError(f"holm: p-values must be a flat list within [0, 1], got {pvalues!r}")
    order = np.argsort(p, kind="stable")
    m = p.shape[0]
    adjusted = np.empty(m)
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * float(p[i])))
        adjusted[i] = running
    return [float(x) for x in adjusted]
