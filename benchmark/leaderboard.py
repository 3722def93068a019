"""Aggregating per-clip results into leaderboard rows, and writing leaderboard.json / .md.

Fractions are in [0, 1] (the page and the Markdown show percentages); a metric with an
empty denominator is None ("n/a"). Definitions: docs/metrics.md.
"""
from __future__ import annotations

import statistics
from collections import defaultdict
from pathlib import Path

from .results import atomic_write_bytes, atomic_write_json
from .truth import CONDITION_KEYS

LEADERBOARD_SCHEMA = "wavebench-leaderboard/1"
UPPER_BOUND_NOTE = "it reads the ground truth; it checks the scorer and bounds every metric"


def _ratio(num: float, den: float):
    return num / den if den else None


def summarize(results: list[dict]) -> dict:
    """Every leaderboard metric over a set of per-clip results of one adapter."""
    scores = [r["score"] for r in results]
    ok = [r for r in results if r["status"] == "ok"]
    signal = [s for s in scores if s["kind"] == "signal"]
    no_signal = [s for s in scores if s["kind"] == "no_signal"]
    n_signal = len(signal)
    correct = sum(s["outcome"] in ("correct", "detected") for s in signal)  # "detected": box-less real clips
    false_pos = sum(s["outcome"] == "false_positive" for s in signal)
    table3 = {}
    for group in ("walk", "run", "walk_run"):
        members = [s for s in no_signal if s["table3_group"] == group]
        if members:
            table3[group] = {"n": len(members),
                             "fdr": _ratio(sum(s["outcome"] == "false_detection" for s in members), len(members))}
    trials = [s["trial"] for s in scores if s.get("trial")]
    successes = [t for t in trials if t["outcome"] == "success"]
    ttd = sorted(s["time_to_detection_s"] for s in signal if s["time_to_detection_s"] is not None)
    tp = sum(s["frame_tp"] for s in scores)
    fp = sum(s["frame_fp"] for s in scores)
    fn = sum(s["frame_fn"] for s in scores)
    ok_minutes = sum(r["score"]["duration_s"] for r in ok) / 60.0
    reported_frames = sum(r["runtime"]["frames_reported"] for r in ok)
    ok_frames = sum(r["num_frames"] for r in ok)
    return {
        "clips": len(results), "errors": len(results) - len(ok),
        "signal_clips": n_signal,
        "signal_clips_without_boxes": sum(s.get("box_metrics") is False for s in signal),
        "dr": _ratio(correct, n_signal), "fdr": _ratio(false_pos, n_signal),
        "mr": _ratio(n_signal - correct - false_pos, n_signal),
        "no_signal_clips": len(no_signal),
        "no_signal_fdr": _ratio(sum(s["outcome"] == "false_detection" for s in no_signal), len(no_signal)),
        "table3": table3,
        "trials": len(trials), "trial_success": _ratio(len(successes), len(trials)),
        "trial_mean_tries": statistics.fmean(t["tries"] for t in successes if t["tries"]) if any(t["tries"] for t in successes) else None,
        "ttd_median_s": statistics.median(ttd) if ttd else None,
        "ttd_mean_s": statistics.fmean(ttd) if ttd else None,
        "ttd_s": ttd,
        "false_alarms_per_min": _ratio(sum(r["score"]["false_alarms"] for r in ok), ok_minutes),
        "precision": _ratio(tp, tp + fp), "recall": _ratio(tp, tp + fn),
        "ms_per_frame": _ratio(sum(r["runtime"]["ms_total_reported"] for r in ok), reported_frames),
        "wall_ms_per_frame": _ratio(1000.0 * sum(r["runtime"]["wall_s"] for r in ok), ok_frames),
        "stage_ms_per_frame": _stage_means(ok),
    }


def _stage_means(results: list[dict]) -> dict:
    """Mean ms per frame of every stage the adapter reports (the rows of the paper's Table V)."""
    sums: dict = defaultdict(lambda: [0.0, 0])
    for r in results:
        for stage, (total, count) in (r["runtime"].get("stages_ms") or {}).items():
            sums[stage][0] += total
            sums[stage][1] += count
    return {stage: total / count for stage, (total, count) in sums.items() if count}


def condition_value(value) -> str:
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    return "n/a" if value is None else str(value)


def breakdown(results: list[dict]) -> dict:
    """{condition: {value: metrics}} for altitude, light, shake and distractors."""
    out = {}
    for key in CONDITION_KEYS:
        groups = defaultdict(list)
        for r in results:
            groups[condition_value((r.get("conditions") or {}).get(key))].append(r)
        out[key] = {value: _without_lists(summarize(members)) for value, members in sorted(groups.items(), key=condition_order)}
    return out


def condition_order(item):
    value = item[0]
    try:
        return (0, float(value), "")
    except ValueError:
        return (1, 0.0, value)


def _without_lists(metrics: dict) -> dict:
    return {k: v for k, v in metrics.items() if k != "ttd_s"}


def build(results: list[dict], suite: str, suite_hash: str) -> dict:
    """The leaderboard: one row per adapter, upper bounds first, then by detection rate."""
    current = [r for r in results if r["suite_hash"] == suite_hash]
    stale = sorted({r["adapter"] for r in results if r["suite_hash"] != suite_hash} - {r["adapter"] for r in current})
    by_adapter = defaultdict(list)
    for r in current:
        by_adapter[r["adapter"]].append(r)
    rows = []
    for adapter, members in by_adapter.items():
        rows.append({
            "adapter": adapter,
            "adapter_version": sorted({r["adapter_version"] for r in members}),
            "upper_bound": any(r["upper_bound"] for r in members),
            "suite_hash": suite_hash,
            "generator_version": sorted({r["generator_version"] for r in members}),
            "blender_version": sorted({r["blender_version"] for r in members}),
            "metrics": summarize(members),
            "breakdown": breakdown(members),
            "failures": [{"clip": r["clip_id"], "status": r["status"], "reason": r["reason"]}
                         for r in members if r["status"] != "ok"],
            "warnings": _sum_warnings(members),
        })
    rows.sort(key=lambda row: (not row["upper_bound"], -(row["metrics"]["dr"] or 0.0),
                               row["metrics"]["no_signal_fdr"] or 0.0, row["adapter"]))
    return {"schema": LEADERBOARD_SCHEMA, "suite": suite, "suite_hash": suite_hash,
            "clips": sorted({r["clip_id"] for r in current}), "stale_adapters": stale, "rows": rows}


def _sum_warnings(members: list[dict]) -> dict:
    total: dict = defaultdict(int)
    for r in members:
        for kind, count in (r.get("warnings") or {}).items():
            total[kind] += count
    return dict(sorted(total.items()))


def pct(value) -> str:
    return "n/a" if value is None else f"{100.0 * value:.1f} %"


def num(value, digits: int = 2) -> str:
    return "n/a" if value is None else f"{value:.{digits}f}"


def display_name(row: dict) -> str:
    return f"{row['adapter']} (upper bound)" if row["upper_bound"] else row["adapter"]


COLUMNS = [  # (header, getter) shared by the Markdown and the HTML tables
    ("DR", lambda m: pct(m["dr"])),
    ("FDR", lambda m: pct(m["fdr"])),
    ("MR", lambda m: pct(m["mr"])),
    ("FDR walk", lambda m: pct(m["table3"].get("walk", {}).get("fdr"))),
    ("FDR run", lambda m: pct(m["table3"].get("run", {}).get("fdr"))),
    ("FDR no-signal", lambda m: pct(m["no_signal_fdr"])),
    ("trial success", lambda m: pct(m["trial_success"])),
    ("TTD median s", lambda m: num(m["ttd_median_s"])),
    ("FA/min", lambda m: num(m["false_alarms_per_min"])),
    ("precision", lambda m: pct(m["precision"])),
    ("recall", lambda m: pct(m["recall"])),
    ("ms/frame", lambda m: num(m["ms_per_frame"])),
    ("wall ms/frame", lambda m: num(m["wall_ms_per_frame"])),
    ("errors", lambda m: f"{m['errors']}/{m['clips']}"),
]
BREAKDOWN_COLUMNS = [c for c in COLUMNS if c[0] in ("DR", "FDR", "FDR no-signal", "trial success", "FA/min", "recall")]


def stamp_line(board: dict) -> str:
    gen = sorted({v for row in board["rows"] for v in row["generator_version"]})
    blender = sorted({v for row in board["rows"] for v in row["blender_version"]})
    return (f"suite `{board['suite']}`, hash `{board['suite_hash']}`, {len(board['clips'])} clips; "
            f"generator {', '.join(gen) or 'n/a'}; Blender {', '.join(blender) or 'n/a'}")


def markdown(board: dict) -> str:
    lines = [f"# Leaderboard: {board['suite']}", "", stamp_line(board), "",
             "| adapter | version | " + " | ".join(h for h, _ in COLUMNS) + " |",
             "|---|---|" + "---|" * len(COLUMNS)]
    for row in board["rows"]:
        cells = [display_name(row), ", ".join(row["adapter_version"])] + [get(row["metrics"]) for _, get in COLUMNS]
        lines.append("| " + " | ".join(cells) + " |")
    if any(row["upper_bound"] for row in board["rows"]):
        lines += ["", f"Rows marked *(upper bound)* are not detectors: {UPPER_BOUND_NOTE}."]
    for key in CONDITION_KEYS:
        values = sorted({v for row in board["rows"] for v in row["breakdown"][key]}, key=lambda v: condition_order((v,)))
        if len(values) < 2:
            continue
        lines += ["", f"## By {key}", "", "| adapter | " + " | ".join(values) + " |", "|---|" + "---|" * len(values)]
        for row in board["rows"]:
            cells = []
            for value in values:
                m = row["breakdown"][key].get(value)
                cells.append("" if m is None else f"DR {pct(m['dr'])}, FDR-ns {pct(m['no_signal_fdr'])}")
            lines.append(f"| {display_name(row)} | " + " | ".join(cells) + " |")
    failures = [(row["adapter"], f) for row in board["rows"] for f in row["failures"]]
    if failures:
        lines += ["", "## Failed runs", ""]
        lines += [f"- {adapter} on {f['clip']}: {f['status']}: {f['reason']}" for adapter, f in failures]
    if board["stale_adapters"]:
        lines += ["", f"Left out (scored on another version of this suite): {', '.join(board['stale_adapters'])}"]
    return "\n".join(lines) + "\n"


def write(board: dict, out_dir: Path) -> None:
    atomic_write_bytes(Path(out_dir) / "leaderboard.md", markdown(board).encode())
    atomic_write_json(Path(out_dir) / "leaderboard.json", board)
