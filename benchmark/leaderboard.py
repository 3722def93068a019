"""Aggregating per-clip results into leaderboard rows, and writing leaderboard.json / .md.

Fractions are in [0, 1] (the page and the Markdown show percentages); a metric with an
empty denominator is None ("n/a"). Every rate over clips carries its counts and a 95 %
Wilson interval; precision, recall, false alarms per minute and the median time to
detection carry a seeded bootstrap interval over clips (benchmark/stats.py). Definitions:
docs/metrics.md.
"""
from __future__ import annotations

from collections import defaultdict
from pathlib import Path

from . import stats
from .metrics import (BOOTSTRAP_METHOD, BOOTSTRAP_MIN_CLIPS, CLIP_RATES, COLUMNS, IN_ROW, INTERVAL_METHODS, PAIRED,
                      PERIODICITY_WINDOW_S, bootstrap_intervals, counted_signal, rate, rate_cell, table3,
                      window_note, without_boxes)
from clipformat.files import atomic_write_bytes, atomic_write_json
from .clip_truth import CONDITION_KEYS

LEADERBOARD_SCHEMA = "wavebench-leaderboard/2"
UPPER_BOUND_NOTE = "it reads the ground truth; it checks the scorer and bounds every metric"


def summarize(results: list[dict], intervals: bool = True) -> dict:
    """Every declared metric (benchmark/metrics.py) over a set of per-clip results of one adapter,
    with each clip rate's counts and interval and the Table III groups.

    `intervals=False` skips the bootstrap intervals (the breakdowns keep their Wilson ones).
    """
    metrics = {metric.name: metric.compute(results) for metric in IN_ROW}
    metrics["rates"] = {name: rate(results, name) for name in CLIP_RATES}
    metrics["table3"] = table3(results)
    if intervals:
        metrics["ci95"] = bootstrap_intervals(results)
    return metrics


def condition_value(value) -> str:
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    return "n/a" if value is None else str(value)


def breakdown(results: list[dict]) -> dict:
    """{condition: {value: metrics}} for every condition of CONDITION_KEYS."""
    out = {}
    for key in CONDITION_KEYS:
        groups = defaultdict(list)
        for r in results:
            groups[condition_value((r.get("conditions") or {}).get(key))].append(r)
        out[key] = {value: _without_lists(summarize(members, intervals=False))
                    for value, members in sorted(groups.items(), key=condition_order)}
    return out


def condition_order(item):
    value = item[0]
    try:
        return (0, float(value), "")
    except ValueError:
        return (1, 0.0, value)


def _without_lists(metrics: dict) -> dict:
    return {k: v for k, v in metrics.items() if k != "ttd_s"}


def _clip_reason(r: dict) -> str:
    if r["status"] != "ok":
        return f"{r['status']}: {r['reason']}"
    trial = r["score"].get("trial")
    return trial.get("reason", "") if trial else ""


def clip_table(results: list[dict]) -> list[dict]:
    """One entry per clip: its conditions, notes, and every adapter's outcome, time to detection and reason.

    Enough to recompute every CLIP_RATES rate (`results_from_clip_table`)."""
    by_clip = defaultdict(list)
    for r in results:
        by_clip[r["clip_id"]].append(r)
    table = []
    for clip_id in sorted(by_clip):
        members = by_clip[clip_id]
        first = members[0]
        notes = []
        if without_boxes(first):
            notes.append("no boxes: judged in time only")
        short = window_note(first)
        if short:
            notes.append(short)
        outcomes = {}
        for r in sorted(members, key=lambda r: r["adapter"]):
            left_out = r["score"]["kind"] == "signal" and not counted_signal(r)
            trial = r["score"].get("trial")
            outcomes[r["adapter"]] = {
                "outcome": r["score"]["outcome"], "counted": not left_out,
                "trial": trial["outcome"] if trial else None,
                "status": r["status"], "ttd_s": r["score"].get("time_to_detection_s"),
                "reason": "the oracle reads boxes and this clip has none" if left_out else _clip_reason(r),
            }
        table.append({"clip": clip_id, "kind": first["score"]["kind"], "table3_group": first["score"].get("table3_group"),
                      "conditions": first.get("conditions") or {},
                      "without_boxes": without_boxes(first), "short_for_window": short is not None,
                      "notes": notes, "outcomes": outcomes})
    return table


def results_from_clip_table(board: dict) -> list[dict]:
    """Per-clip results as far as CLIP_RATES needs them, from a leaderboard's clip table."""
    upper = {row["adapter"]: row["upper_bound"] for row in board["rows"]}
    out = []
    for entry in board.get("clip_table") or []:
        for adapter, o in entry["outcomes"].items():
            score = {"kind": entry["kind"], "outcome": o["outcome"], "table3_group": entry.get("table3_group"),
                     "trial": {"outcome": o["trial"]} if o.get("trial") else None}
            if entry.get("without_boxes"):
                score["box_metrics"] = False
            out.append({"clip_id": entry["clip"], "adapter": adapter, "upper_bound": upper.get(adapter, False),
                        "status": o["status"], "score": score})
    return out


PAIRED_METRICS = PAIRED  # the clip rates declared `paired`
PAIRED_ALPHA = 0.05
PAIRED_SHOWN = 12  # rows of the comparison table in the Markdown and on the page
PAIRED_METHOD = ("exact McNemar test (two-sided sign test on the clips where exactly one of the two adapters "
                 "has a hit), over the clips both ran; p-values Holm-adjusted over every comparison with a "
                 "discordant clip; a difference is real when the adjusted p < 0.05")


def paired_comparisons(rows: list[dict], by_adapter: dict) -> dict:
    """Every pair of detector rows (not upper bounds) on every paired metric, on the same clips."""
    detectors = [row["adapter"] for row in rows if not row["upper_bound"]]
    comparisons, ties = [], 0
    for metric in PAIRED_METRICS:
        spec = CLIP_RATES[metric]
        hits = {a: {r["clip_id"]: bool(spec.hit(r)) for r in by_adapter[a] if spec.member(r)} for a in detectors}
        for i, a in enumerate(detectors):
            for b in detectors[i + 1:]:
                shared = sorted(set(hits[a]) & set(hits[b]))
                if not shared:
                    continue
                a_only = sum(hits[a][c] and not hits[b][c] for c in shared)
                b_only = sum(hits[b][c] and not hits[a][c] for c in shared)
                if a_only + b_only == 0:
                    ties += 1
                    continue
                better = a if (a_only > b_only) == spec.higher_is_better else b
                comparisons.append({"metric": metric, "a": a, "b": b, "clips": len(shared),
                                    "a_only": a_only, "b_only": b_only, "better": better,
                                    "p": stats.exact_mcnemar(a_only, b_only)})
    for c, adjusted in zip(comparisons, stats.holm([c["p"] for c in comparisons])):
        c["p_holm"] = adjusted
        c["real"] = adjusted < PAIRED_ALPHA
    comparisons.sort(key=lambda c: (c["p"], c["metric"], c["a"], c["b"]))
    return {"method": PAIRED_METHOD, "alpha": PAIRED_ALPHA, "metrics": list(PAIRED_METRICS),
            "comparisons": comparisons, "pairs_without_discordant_clips": ties}


def build(results: list[dict], suite: str, suite_hash: str, expected_clips: tuple[str, ...] = ()) -> dict:
    """The leaderboard: one row per adapter, upper bounds first, then by detection rate.
    `expected_clips`: the suite's clip ids; those without a result are listed as missing."""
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
    scored = {r["clip_id"] for r in current}
    return {"schema": LEADERBOARD_SCHEMA, "suite": suite, "suite_hash": suite_hash,
            "clips": sorted(scored), "missing_clips": [c for c in expected_clips if c not in scored],
            "stale_adapters": stale, "rows": rows,
            "interval_methods": INTERVAL_METHODS, "periodicity_window_s": PERIODICITY_WINDOW_S,
            "paired": paired_comparisons(rows, by_adapter), "clip_table": clip_table(current)}


def _sum_warnings(members: list[dict]) -> dict:
    total: dict = defaultdict(int)
    for r in members:
        for kind, count in (r.get("warnings") or {}).items():
            total[kind] += count
    return dict(sorted(total.items()))


def display_name(row: dict) -> str:
    return f"{row['adapter']} (upper bound)" if row["upper_bound"] else row["adapter"]


def stamp_line(board: dict) -> str:
    gen = sorted({v for row in board["rows"] for v in row["generator_version"]})
    blender = sorted({v for row in board["rows"] for v in row["blender_version"]})
    missing = len(board.get("missing_clips", []))
    count = (f"{len(board['clips'])} of {len(board['clips']) + missing} clips (partial)" if missing
             else f"{len(board['clips'])} clips")
    return (f"suite `{board['suite']}`, hash `{board['suite_hash']}`, {count}; "
            f"generator {', '.join(gen) or 'n/a'}; Blender {', '.join(blender) or 'n/a'}")


SMALL_SUITE_CLIPS = 30


def reading_notes(board: dict) -> list[str]:
    """What a reader must know to weigh the numbers (plain text; the Markdown and the page show it)."""
    rows = board["rows"]
    notes = [f"Each rate over clips: value, 95 % Wilson interval in percent, and (hits/clips). Precision and "
             f"recall: (matched boxes/boxes) over frames, TTD median: (n detected clips), FA/min: (false alarms "
             f"in minutes run); their interval is a {BOOTSTRAP_METHOD}, "
             f"given when at least {BOOTSTRAP_MIN_CLIPS} clips carry the quantity ('few clips' otherwise)."]
    missing = board.get("missing_clips", [])
    if missing:
        notes.append(f"Partial: {len(board['clips'])} of {len(board['clips']) + len(missing)} clips scored so far "
                     f"(the suite is scored in parts, `wavebench run --only`); not yet scored: {', '.join(missing)}. "
                     f"Every rate here is over the scored clips only.")
    mixed = [f"{row['adapter']} ({', '.join(row['adapter_version'])})" for row in rows if len(row["adapter_version"]) > 1]
    if mixed:
        notes.append(f"Scored by more than one version of the same adapter (parts scored at different times): "
                     f"{'; '.join(mixed)}. Such a row mixes two detectors: score its clips again.")
    if len(board["clips"]) < SMALL_SUITE_CLIPS:
        notes.append(f"Only {len(board['clips'])} clips: the intervals are wide and these are not the paper's "
                     f"figures (the paper's Tables II-IV are over 22-100 clips per cell; docs/reproduction.md).")
    boxless = max((row["metrics"].get("signal_clips_without_boxes", 0) for row in rows), default=0)
    if boxless:
        n_signal = max(row["metrics"]["signal_clips"] for row in rows)
        notes.append(f"{boxless} of {n_signal} waving clips have no boxes (real footage labelled per clip; "
                     f"signal_clips_without_boxes = {boxless}): DR counts a signal box inside the gesture window; "
                     f"on the body or off it cannot be told, so FDR is over the waving clips with boxes only "
                     f"(n/a when there are none) and DR + FDR + MR need not add up to 100 %.")
    left_out = max((row["metrics"].get("upper_bound_clips_left_out", 0) for row in rows if row["upper_bound"]), default=0)
    if left_out:
        notes.append(f"The upper bound reads boxes: the {left_out} waving clip(s) without boxes give it nothing to "
                     f"read, so they are left out of its DR / FDR / MR (n/a when no waving clip has boxes); "
                     f"this is not a failure of the scorer.")
    short = [c["clip"] for c in board.get("clip_table", []) if c["short_for_window"]]
    if short:
        notes.append(f"{len(short)} clip(s) are shorter than the {board.get('periodicity_window_s', PERIODICITY_WINDOW_S):g} s "
                     f"periodicity window (the paper's N = 4 x fps; marked 'short' in the per-clip table): a detector "
                     f"with that window cannot call anything periodic there, so their miss / clean says little: "
                     f"{', '.join(short)}.")
    return notes


def paired_lines(board: dict) -> tuple[list[str], list[dict]]:
    """(sentences, comparisons to tabulate) of the paired-comparison section."""
    paired = board.get("paired") or {}
    comparisons = paired.get("comparisons", [])
    labels = {name: CLIP_RATES[name].label for name in CLIP_RATES}
    real = [c for c in comparisons if c["real"]]
    lines = [f"Method: {paired.get('method', '')}. With d discordant clips the smallest possible p is 2^(1-d): "
             f"at least 6 are needed for p < 0.05 before any adjustment."]
    if real:
        for c in real:
            worse = c["b"] if c["better"] == c["a"] else c["a"]
            lines.append(f"Real: {c['better']} better than {worse} on {labels[c['metric']]} "
                         f"({c['a']} only {c['a_only']}, {c['b']} only {c['b_only']} of {c['clips']} clips; "
                         f"p = {c['p']:.3g}, Holm {c['p_holm']:.3g}).")
    else:
        lines.append(f"No difference between detectors is shown to be real on "
                     f"{', '.join(labels[m] for m in paired.get('metrics', []))} "
                     f"({len(comparisons)} comparisons with a discordant clip, "
                     f"{paired.get('pairs_without_discordant_clips', 0)} without).")
    return lines, comparisons


def clip_conditions(entry: dict) -> str:
    conditions = entry["conditions"]
    parts = [f"{key} {condition_value(conditions[key])}" for key in CONDITION_KEYS if conditions.get(key) is not None]
    return ", ".join(parts) or "n/a"


def outcome_text(o: dict) -> str:
    """'correct 4.10 s; trial success: found the subject in try 1'."""
    text = o["outcome"] if o.get("counted", True) else "n/a"
    if o["ttd_s"] is not None:
        text += f" {o['ttd_s']:.2f} s"
    if o.get("trial"):
        text += f"; trial {o['trial']}"
    if o["reason"]:
        text += f": {o['reason']}"
    return text


def clip_media(out_dir: Path, clips: list[str]) -> dict:
    """{clip: {"preview": relative path or None, "video": relative path or None}} for what the folder holds."""
    out = {}
    for clip in clips:
        preview, video = f"previews/{clip}.jpg", f"videos/{clip}.mp4"
        out[clip] = {"preview": preview if (Path(out_dir) / preview).is_file() else None,
                     "video": video if (Path(out_dir) / video).is_file() else None}
    return out


NO_PREVIEW = "no preview (not written: the clip was not at hand or beyond --previews)"
NO_VIDEO = "no video (the clip folder was not at hand when this was written; results are committed without clips)"


def _md_media(media: dict | None) -> str:
    media = media or {"preview": None, "video": None}
    cell = f"[frames]({media['preview']})" if media["preview"] else NO_PREVIEW
    return cell + (f" · [video]({media['video']})" if media["video"] else " · no video")


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def markdown(board: dict, media: dict | None = None) -> str:
    media = media or {}
    lines = [f"# Leaderboard: {board['suite']}", "", stamp_line(board), "",
             "| adapter | version | " + " | ".join(h for h, _ in COLUMNS) + " |",
             "|---|---|" + "---|" * len(COLUMNS)]
    for row in board["rows"]:
        cells = [display_name(row), ", ".join(row["adapter_version"])] + [get(row["metrics"]) for _, get in COLUMNS]
        lines.append("| " + " | ".join(cells) + " |")
    if any(row["upper_bound"] for row in board["rows"]):
        lines += ["", f"Rows marked *(upper bound)* are not detectors: {UPPER_BOUND_NOTE}."]
    lines += [""] + [f"- {note}" for note in reading_notes(board)]
    sentences, comparisons = paired_lines(board)
    lines += ["", "## Paired comparisons (same clips)", ""] + sentences
    if comparisons:
        shown = comparisons[:PAIRED_SHOWN]
        lines += ["", "| metric | A | B | clips | A only | B only | p | Holm p | real |", "|---|---|---|---|---|---|---|---|---|"]
        lines += [f"| {CLIP_RATES[c['metric']].label} | {c['a']} | {c['b']} | {c['clips']} | {c['a_only']} | "
                  f"{c['b_only']} | {c['p']:.3g} | {c['p_holm']:.3g} | {'yes' if c['real'] else 'no'} |" for c in shown]
        if len(comparisons) > len(shown):
            lines += ["", f"The smallest {len(shown)} p-values of {len(comparisons)}; every comparison is in leaderboard.json (`paired`)."]
    for key in CONDITION_KEYS:
        values = sorted({v for row in board["rows"] for v in row["breakdown"].get(key, {})}, key=lambda v: condition_order((v,)))
        if len(values) < 2:
            continue
        lines += ["", f"## By {key}", "", "| adapter | " + " | ".join(values) + " |", "|---|" + "---|" * len(values)]
        for row in board["rows"]:
            cells = []
            for value in values:
                m = row["breakdown"][key].get(value)
                cells.append("" if m is None else f"DR {rate_cell(m, 'dr')}, FDR-ns {rate_cell(m, 'no_signal_fdr')}")
            lines.append(f"| {display_name(row)} | " + " | ".join(cells) + " |")
    table = board.get("clip_table") or []
    if table:
        adapters = [row["adapter"] for row in board["rows"]]
        lines += ["", "## Per-clip outcomes", "",
                  "Outcome, time to detection, trial outcome and reason per adapter; 'short': the clip is shorter "
                  "than the periodicity window.", "",
                  "| clip | preview | conditions | kind | " + " | ".join(display_name(row) for row in board["rows"]) + " | notes |",
                  "|---|---|---|---|" + "---|" * len(adapters) + "---|"]
        for entry in table:
            kind = entry["kind"] + (" (short)" if entry["short_for_window"] else "")
            cells = [entry["clip"], _md_media(media.get(entry["clip"])), clip_conditions(entry), kind]
            cells += [outcome_text(entry["outcomes"][a]) if a in entry["outcomes"] else "not run" for a in adapters]
            cells.append("; ".join(entry["notes"]))
            lines.append("| " + " | ".join(_md_cell(c) for c in cells) + " |")
    failures = [(row["adapter"], f) for row in board["rows"] for f in row["failures"]]
    if failures:
        lines += ["", "## Failed runs", ""]
        lines += [f"- {adapter} on {f['clip']}: {f['status']}: {f['reason']}" for adapter, f in failures]
    if board["stale_adapters"]:
        lines += ["", f"Left out (scored on another version of this suite): {', '.join(board['stale_adapters'])}"]
    return "\n".join(lines) + "\n"


def write(board: dict, out_dir: Path) -> None:
    media = clip_media(out_dir, board["clips"])
    atomic_write_bytes(Path(out_dir) / "leaderboard.md", markdown(board, media).encode())
    atomic_write_json(Path(out_dir) / "leaderboard.json", board)
