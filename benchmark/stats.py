"""The statistics behind every interval and comparison the leaderboard shows (docs/metrics.md).

- `wilson`: the 95 % Wilson score interval of a rate k/n over clips.
- `bootstrap`: a seeded percentile bootstrap over clips, for quantities that are not one
  rate over clips (frame-level precision, false alarms per minute, median time to detection).
- `exact_mcnemar` and `holm`: paired comparisons of two adapters on the same clips.
- `rank_correlations`: Spearman's rho and Kendall's tau-b of two score lists.

Everything here is deterministic: the bootstrap takes its seed as an argument.
"""
from __future__ import annotations

import math

import numpy as np

Z95 = 1.959963984540054  # two-sided 95 %
BOOTSTRAP_RESAMPLES = 2000
BOOTSTRAP_SEED = 0


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float] | None:
    """The Wilson score interval of k successes in n trials; None when n is 0."""
    if n <= 0:
        return None
    p = k / n
    denominator = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denominator
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denominator
    return (0.0 if k == 0 else max(0.0, centre - half)), (1.0 if k == n else min(1.0, centre + half))


def bootstrap(statistic, columns: list[np.ndarray], seed: int = BOOTSTRAP_SEED,
              resamples: int = BOOTSTRAP_RESAMPLES) -> tuple[float, float] | None:
    """The 95 % percentile interval of `statistic(*columns)` over clips resampled with replacement.

    `columns` are per-clip arrays of equal length; `statistic` takes the resampled columns
    as 2-D arrays (resamples x clips) and returns one value per resample (NaN when undefined,
    e.g. an empty denominator; those resamples are left out). None when nothing is defined.
    """
    n = len(columns[0]) if columns else 0
    if n == 0:
        return None
    rng = np.random.default_rng(seed)
    index = rng.integers(0, n, size=(resamples, n))
    values = np.asarray(statistic(*(np.asarray(c, dtype=float)[index] for c in columns)), dtype=float)
    values = values[np.isfinite(values)]
    if values.size == 0:
        return None
    low, high = np.percentile(values, [2.5, 97.5])
    return float(low), float(high)


def exact_mcnemar(only_a: int, only_b: int) -> float:
    """Two-sided exact McNemar p-value (a sign test on the discordant clips)."""
    n = only_a + only_b
    if n == 0:
        return 1.0
    tail = sum(math.comb(n, i) for i in range(min(only_a, only_b) + 1)) / 2.0 ** n
    return min(1.0, 2.0 * tail)


def holm(p_values: list[float]) -> list[float]:
    """Holm-Bonferroni adjusted p-values, in the order given (family-wise error control)."""
    order = sorted(range(len(p_values)), key=lambda i: p_values[i])
    adjusted, running = [1.0] * len(p_values), 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (len(p_values) - rank) * p_values[i]))
        adjusted[i] = running
    return adjusted


def rank_correlations(x: list[float], y: list[float]) -> tuple[float | None, float | None]:
    """(Spearman's rho, Kendall's tau-b) with average ranks for ties; None when undefined
    (fewer than two pairs, or one side constant)."""
    from scipy.stats import kendalltau, spearmanr

    if len(x) < 2 or len(set(x)) < 2 or len(set(y)) < 2:
        return None, None
    rho = float(spearmanr(x, y).statistic)
    tau = float(kendalltau(x, y).statistic)
    return (rho if math.isfinite(rho) else None), (tau if math.isfinite(tau) else None)
