"""The metric declarations (benchmark/metrics.py): each metric once, and what reads them agrees."""
import re
from pathlib import Path

import pytest

from benchmark import metrics
from benchmark.regression import TOLERANCES

REPO = Path(__file__).resolve().parents[1]


def documented_tolerances() -> dict:
    """{metric key: (better, tolerance)} from the regression table of docs/metrics.md."""
    text = (REPO / "docs" / "metrics.md").read_text()
    table = text.split("| metric | better | tolerance |", 1)[1].split("\n\n", 1)[0]
    out = {}
    for line in table.splitlines()[2:]:
        _, names, better, tolerance, _ = (cell.strip() for cell in line.split("|"))
        for key in re.findall(r"`(\w+)`", names):
            out[key] = (better, float(tolerance.split()[0]))
    return out


def test_the_documented_tolerances_are_the_declared_ones():
    declared = {m.name: (m.better, m.tolerance) for m in metrics.GATED}
    assert documented_tolerances() == declared
    assert TOLERANCES == declared  # what `regress` compares


def test_a_metric_is_declared_once():
    with pytest.raises(ValueError, match="declared twice"):
        metrics.declare(metrics.Metric(name="dr", aggregate=len))


def test_every_column_has_a_label_and_every_gated_metric_a_direction():
    assert all(label for label, _ in metrics.COLUMNS)
    assert all(m.better in (metrics.HIGHER, metrics.LOWER) for m in metrics.GATED)
    assert {label for label, _ in metrics.BREAKDOWN_COLUMNS} <= {label for label, _ in metrics.COLUMNS}


def test_interval_kinds_follow_the_declaration():
    assert {n for n, m in metrics.METRICS.items() if m.interval == metrics.WILSON} == set(metrics.CLIP_RATES)
    assert set(metrics.RESAMPLED) == {"precision", "recall", "false_alarms_per_min", "ttd_median_s"}
