"""Comparing a scored suite with a stored baseline leaderboard (tolerances: docs/metrics.md).

Every metric declared with a tolerance (benchmark/metrics.py) is compared. Each tolerance is absolute, in the metric's own unit (fractions for rates). A metric
regresses when it moves in its bad direction by more than its tolerance and, when the
baseline gives the metric a 95 % interval, the current value also falls outside that
interval on the bad side: a change the baseline's own sample size cannot tell from noise
is reported ("within the interval") but does not fail. Errors and runtime have no
interval (tolerance only); runtime is compared only when a relative runtime tolerance is
given (it depends on the machine). Deterministic: the intervals are read from the baseline.
"""
from __future__ import annotations

from dataclasses import dataclass

from .metrics import GATED, HIGHER, METRICS, RUNTIME_METRIC

TOLERANCES = {m.name: (m.better, m.tolerance) for m in GATED}  # metric: (better direction, absolute tolerance)
EPS = 1e-12


@dataclass(frozen=True)
class Finding:
    adapter: str
    metric: str
    baseline: object
    current: object
    regressed: bool
    note: str
    changed: bool = False  # moved beyond the tolerance in the bad direction, regressed or not

    def line(self) -> str:
        mark = "REGRESSED" if self.regressed else "changed" if self.changed else "ok"
        return f"{mark:<9} {self.adapter:<28} {self.metric:<22} {_fmt(self.baseline):>10} -> {_fmt(self.current):<10} {self.note}"


def _fmt(value) -> str:
    if value is None:
        return "n/a"
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def baseline_interval(metrics: dict, metric: str):
    """The baseline's 95 % interval of `metric` ([low, high]), or None (none stored, first schema)."""
    rate = (metrics.get("rates") or {}).get(metric)
    if rate is not None:
        return rate.get("ci95")
    return (metrics.get("ci95") or {}).get(metric)


def _check(adapter: str, metric: str, base, cur, direction: str, tolerance: float, interval=None) -> Finding:
    if base is None:
        return Finding(adapter, metric, base, cur, False, "no baseline value")
    if cur is None:
        return Finding(adapter, metric, base, cur, True, "now n/a")
    worse = (base - cur) if direction == HIGHER else (cur - base)
    beyond_tolerance = worse > tolerance + EPS
    note = f"{direction} is better, tolerance {tolerance:g}"
    if interval is None:
        return Finding(adapter, metric, base, cur, beyond_tolerance, note, beyond_tolerance)
    low, high = interval
    outside = cur < low - EPS if direction == HIGHER else cur > high + EPS
    note += f", baseline 95 % interval [{low:.3g}, {high:.3g}]"
    if beyond_tolerance and not outside:
        note += ": within the interval, not flagged"
    return Finding(adapter, metric, base, cur, beyond_tolerance and outside, note, beyond_tolerance)


def compare(baseline: dict, current: dict, runtime_tolerance: float | None = None) -> list[Finding]:
    """Findings for every adapter of the baseline; a missing adapter is a regression."""
    rows = {row["adapter"]: row for row in current["rows"]}
    findings = []
    for base_row in baseline["rows"]:
        name = base_row["adapter"]
        row = rows.get(name)
        if row is None:
            findings.append(Finding(name, "(adapter)", "present", "missing", True, "not in the current results"))
            continue
        base_metrics = base_row["metrics"]
        for metric, (direction, tolerance) in TOLERANCES.items():
            findings.append(_check(name, metric, base_metrics.get(metric), row["metrics"].get(metric),
                                   direction, tolerance, baseline_interval(base_metrics, metric)))
        if runtime_tolerance is not None:
            base = base_metrics.get(RUNTIME_METRIC)
            allowed = None if base is None else base * runtime_tolerance
            findings.append(_check(name, RUNTIME_METRIC, base, row["metrics"].get(RUNTIME_METRIC),
                                   METRICS[RUNTIME_METRIC].better, allowed or 0.0))
    return findings
