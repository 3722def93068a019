"""The static leaderboard page: index.html with matplotlib plots and clip previews.

The page uses only relative links (plots/, previews/, videos/), so the results folder can
be copied or served as it is; a clip without a preview image or video says so in its place.
"""
from __future__ import annotations

import html
import os
import shutil
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)

from .leaderboard import (NO_PREVIEW, NO_VIDEO, PAIRED_SHOWN, UPPER_BOUND_NOTE, clip_conditions,  # noqa: E402
                          clip_media, condition_order, display_name, outcome_text, paired_lines, reading_notes,
                          stamp_line)
from .metrics import BREAKDOWN_COLUMNS, CLIP_RATES, COLUMNS  # noqa: E402
from clipformat.files import atomic_write_bytes  # noqa: E402
from .sim_real import load_comparisons, sim_real_html  # noqa: E402
from .clip_truth import CONDITION_KEYS, SWEPT_CONDITIONS  # noqa: E402

STYLE = """
body { font-family: sans-serif; margin: 2em; color: #222; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.3em 0.6em; text-align: right; white-space: nowrap; }
th:first-child, td:first-child { text-align: left; }
tr.upper-bound { background: #eef; font-style: italic; }
.badge { background: #447; color: white; border-radius: 3px; padding: 0 0.3em; font-size: 0.8em; }
img { max-width: 100%; border: 1px solid #ccc; }
img.thumb { width: 240px; }
table#clips td { text-align: left; white-space: normal; vertical-align: top; min-width: 7em; }
td.short, span.short { color: #a40; }
ul.notes li { margin: 0.3em 0; }
"""


def _save(fig, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp.png")
    fig.savefig(tmp, dpi=90, bbox_inches="tight")
    plt.close(fig)
    tmp.replace(path)


def numeric_values(board: dict, key: str) -> set:
    """The numeric values of a condition at which some row has a DR (clips with a waver)."""
    values = set()
    for row in board["rows"]:
        for value, m in row["breakdown"].get(key, {}).items():
            try:
                number = float(value)
            except ValueError:
                continue
            if m.get("dr") is not None:
                values.add(number)
    return values


def plot_detection_vs(key: str, board: dict, path: Path) -> None:
    """DR per value of a numeric condition with its 95 % Wilson interval as a band (an error bar
    where one value)."""
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for row in board["rows"]:
        points = []
        for value, m in row["breakdown"].get(key, {}).items():
            r = (m.get("rates") or {}).get("dr")
            if value != "n/a" and m["dr"] is not None:
                points.append((float(value), m["dr"], (r or {}).get("ci95") or [m["dr"], m["dr"]]))
        if not points:
            continue
        points.sort()
        xs, ys = [p[0] for p in points], [100 * p[1] for p in points]
        line, = ax.plot(xs, ys, marker="o", linestyle="--" if row["upper_bound"] else "-", label=display_name(row))
        lows, highs = [100 * p[2][0] for p in points], [100 * p[2][1] for p in points]
        if len(points) > 1:
            ax.fill_between(xs, lows, highs, color=line.get_color(), alpha=0.12, linewidth=0)
        else:
            ax.errorbar(xs, ys, yerr=[[max(0.0, ys[0] - lows[0])], [max(0.0, highs[0] - ys[0])]],
                        color=line.get_color(), capsize=3)
    ax.set_xlabel(SWEPT_CONDITIONS[key])
    ax.set_ylabel("detection rate (%), 95 % Wilson band")
    ax.set_ylim(-5, 105)
    ax.grid(alpha=0.3)
    if ax.lines:
        ax.legend(fontsize=7)
    else:
        ax.text(0.5, 0.5, f"no waving clips with a value of {key}", ha="center", transform=ax.transAxes)
    _save(fig, path)


def plot_time_to_detection(board: dict, path: Path) -> None:
    fig, ax = plt.subplots(figsize=(6, 3.5))
    labels = [display_name(row) for row in board["rows"]]
    for i, row in enumerate(board["rows"]):
        values = row["metrics"]["ttd_s"]
        if values:
            ax.boxplot([values], positions=[i], widths=0.5)
            ax.scatter([i] * len(values), values, s=8, alpha=0.6)
    ax.set_xticks(range(len(labels)), labels, rotation=30, ha="right", fontsize=7)
    ax.set_ylabel("time to first correct detection (s)")
    ax.grid(alpha=0.3)
    _save(fig, path)


def plot_runtime(board: dict, path: Path) -> None:
    fig, ax = plt.subplots(figsize=(6, 3.5))
    labels = [display_name(row) for row in board["rows"]]
    reported = [row["metrics"]["ms_per_frame"] or 0.0 for row in board["rows"]]
    wall = [row["metrics"]["wall_ms_per_frame"] or 0.0 for row in board["rows"]]
    xs = range(len(labels))
    ax.bar([x - 0.2 for x in xs], reported, width=0.4, label="reported by the adapter")
    ax.bar([x + 0.2 for x in xs], wall, width=0.4, label="wall clock (incl. start, decoding)")
    ax.set_xticks(list(xs), labels, rotation=30, ha="right", fontsize=7)
    ax.set_ylabel("ms per frame")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3, axis="y")
    _save(fig, path)


def plots_for(board: dict) -> list[tuple]:
    """(file, title, plot) for the page: DR against altitude always, against every other swept
    condition that takes two values or more on clips with a waver, then time to detection and runtime."""
    plots = []
    for key, label in SWEPT_CONDITIONS.items():
        if key == "altitude_m" or len(numeric_values(board, key)) >= 2:
            name = "altitude" if key == "altitude_m" else key
            plots.append((f"detection_vs_{name}.png", f"Detection rate against {label}",
                          lambda b, p, k=key: plot_detection_vs(k, b, p)))
    return plots + [("time_to_detection.png", "Time to first correct detection after the gesture starts", plot_time_to_detection),
                    ("runtime.png", "Runtime per frame", plot_runtime)]


def _table(rows: list[dict], columns, metrics_of) -> str:
    head = "<tr><th>adapter</th>" + "".join(f"<th>{html.escape(h)}</th>" for h, _ in columns) + "</tr>"
    body = []
    for row in rows:
        metrics = metrics_of(row)
        if metrics is None:
            continue
        name = html.escape(row["adapter"])
        if row["upper_bound"]:
            name += f' <span class="badge" title="{UPPER_BOUND_NOTE}">upper bound</span>'
        css = ' class="upper-bound"' if row["upper_bound"] else ""
        body.append(f"<tr{css}><td>{name}</td>" + "".join(f"<td>{html.escape(get(metrics))}</td>" for _, get in columns) + "</tr>")
    return f"<table>{head}{''.join(body)}</table>"


def stage_table(board: dict) -> str:
    """Mean ms per frame per reported stage (the paper's Table V), for adapters that report stages."""
    rows = [row for row in board["rows"] if row["metrics"].get("stage_ms_per_frame")]
    if not rows:
        return ""
    stages = sorted({stage for row in rows for stage in row["metrics"]["stage_ms_per_frame"]})
    columns = [(stage, lambda m, s=stage: "" if s not in m["stage_ms_per_frame"] else f"{m['stage_ms_per_frame'][s]:.2f}")
               for stage in stages]
    return "<h3>Per-stage time (ms per frame, as reported)</h3>" + _table(rows, columns, lambda row: row["metrics"])


def _media_cell(media: dict | None) -> str:
    e = html.escape
    media = media or {"preview": None, "video": None}
    if media["preview"]:
        cell = (f"<a href='{e(media['preview'])}'><img class='thumb preview' src='{e(media['preview'])}' "
                f"alt='frames of the clip with ground truth and boxes'></a><br>")
    else:
        cell = f"<span class='absent'>{e(NO_PREVIEW)}</span><br>"
    if media["video"]:
        return cell + f"<a class='video' href='{e(media['video'])}'>video (preview.mp4)</a>"
    return cell + f"<span class='absent'>{e(NO_VIDEO)}</span>"


def clip_section(board: dict, media: dict) -> str:
    """The per-clip outcome table: clip, preview, conditions, and every adapter's outcome."""
    e = html.escape
    table = board.get("clip_table") or []
    if not table:
        return ""
    rows = board["rows"]
    parts = ["<h2>Per-clip outcomes</h2>",
             "<p>Per adapter: the clip's outcome, time to the first correct box, the trial outcome and the reason. "
             "Preview frames (the first clips, up to --previews): green: upper body of the signaller; grey: other "
             "people; yellow: hands; blue: correct signal box; orange: on the signaller without a hand; red: false; "
             "white: other tracks. A clip marked <span class='short'>short</span> is shorter than the periodicity "
             "window.</p>",
             "<table id='clips'><tr><th>clip</th><th>preview</th><th>conditions</th><th>kind</th>"
             + "".join(f"<th>{e(display_name(row))}</th>" for row in rows) + "<th>notes</th></tr>"]
    for entry in table:
        kind = e(entry["kind"]) + (" <span class='short'>short</span>" if entry["short_for_window"] else "")
        cells = [e(entry["clip"]), _media_cell(media.get(entry["clip"])), e(clip_conditions(entry)), kind]
        for row in rows:
            outcome = entry["outcomes"].get(row["adapter"])
            cells.append(e(outcome_text(outcome)) if outcome else "not run")
        cells.append(e("; ".join(entry["notes"])))
        parts.append(f"<tr id='clip-{e(entry['clip'])}'>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
    parts.append("</table>")
    return "\n".join(parts)


def paired_section(board: dict) -> str:
    e = html.escape
    sentences, comparisons = paired_lines(board)
    parts = ["<h2>Paired comparisons (same clips)</h2>", "<div id='paired'>"]
    parts += [f"<p>{e(s)}</p>" for s in sentences]
    if comparisons:
        parts.append("<table id='paired-table'><tr><th>metric</th><th>A</th><th>B</th><th>clips</th><th>A only</th>"
                     "<th>B only</th><th>p</th><th>Holm p</th><th>real</th></tr>")
        for c in comparisons[:PAIRED_SHOWN]:
            parts.append(f"<tr><td>{e(CLIP_RATES[c['metric']].label)}</td><td>{e(c['a'])}</td><td>{e(c['b'])}</td>"
                         f"<td>{c['clips']}</td><td>{c['a_only']}</td><td>{c['b_only']}</td><td>{c['p']:.3g}</td>"
                         f"<td>{c['p_holm']:.3g}</td><td>{'yes' if c['real'] else 'no'}</td></tr>")
        parts.append("</table>")
        if len(comparisons) > PAIRED_SHOWN:
            parts.append(f"<p>The smallest {PAIRED_SHOWN} p-values of {len(comparisons)}; every comparison is in "
                         f"leaderboard.json (<code>paired</code>).</p>")
    parts.append("</div>")
    return "\n".join(parts)


def page(board: dict, media: dict, sim_real: list[dict] = ()) -> str:
    e = html.escape
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>wavebench: {e(board['suite'])}</title>",
             f"<style>{STYLE}</style></head><body>",
             f"<h1>Leaderboard: {e(board['suite'])}</h1>", f"<p class='stamp'>{e(stamp_line(board))}</p>",
             "<table id='versions'><tr><th>adapter</th><th>version</th><th>suite hash</th><th>generator</th><th>Blender</th></tr>"]
    for row in board["rows"]:
        parts.append(f"<tr><td>{e(display_name(row))}</td><td>{e(', '.join(row['adapter_version']))}</td>"
                     f"<td>{e(row['suite_hash'])}</td><td>{e(', '.join(row['generator_version']))}</td>"
                     f"<td>{e(', '.join(row['blender_version']))}</td></tr>")
    parts.append("</table>")
    parts.append("<h2>Scores</h2>" + _table(board["rows"], COLUMNS, lambda row: row["metrics"]).replace("<table>", "<table id='leaderboard'>", 1))
    if any(row["upper_bound"] for row in board["rows"]):
        parts.append(f"<p>Rows marked <span class='badge'>upper bound</span> are not detectors: {UPPER_BOUND_NOTE}.</p>")
    parts.append("<p>DR / FDR / MR: Table II protocol on waving clips; FDR walk / run: Table III; "
                 "trial success: Table IV; definitions in docs/metrics.md.</p>")
    parts.append("<ul class='notes' id='notes'>" + "".join(f"<li>{e(n)}</li>" for n in reading_notes(board)) + "</ul>")
    parts.append(paired_section(board))
    parts += [sim_real_html(c, board) for c in sim_real]
    for name, title, _ in plots_for(board):
        parts.append(f"<h3>{e(title)}</h3><img class='plot' src='plots/{name}' alt='{e(title)}'>")
    parts.append(stage_table(board))
    for key in CONDITION_KEYS:
        values = sorted({v for row in board["rows"] for v in row["breakdown"].get(key, {})}, key=lambda v: condition_order((v,)))
        if values == ["n/a"]:
            continue  # a condition no clip states (real footage has no altitude or sun)
        for value in values:
            parts.append(f"<h3>{e(key)} = {e(value)}</h3>")
            parts.append(_table(board["rows"], BREAKDOWN_COLUMNS, lambda row, k=key, v=value: row["breakdown"][k].get(v)))
    failures = [(row["adapter"], f) for row in board["rows"] for f in row["failures"]]
    if failures:
        parts.append("<h2>Failed runs</h2><ul id='failures'>")
        parts += [f"<li>{e(a)} on {e(f['clip'])}: <b>{e(f['status'])}</b>: {e(f['reason'])}</li>" for a, f in failures]
        parts.append("</ul>")
    parts.append(clip_section(board, media))
    parts.append("</body></html>")
    return "\n".join(parts)


def copy_videos(out_dir: Path, truths) -> None:
    """videos/<clip>.mp4: each clip folder's preview.mp4 (a hard link where it can be), for the
    per-clip table's link. Large, and derived from the clips: results are committed without
    them, and a page written without them says so in place of the link.
    """
    for truth in truths:
        source = Path(truth.path) / "preview.mp4"
        if not source.is_file():
            continue
        target = Path(out_dir) / "videos" / f"{truth.clip_id}.mp4"
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = target.with_name(f".{target.name}.tmp")
        tmp.unlink(missing_ok=True)
        try:
            os.link(source, tmp)
        except OSError:
            shutil.copyfile(source, tmp)
        os.replace(tmp, target)


def write_page(board: dict, out_dir: Path) -> Path:
    out_dir = Path(out_dir)
    for name, _, plot in plots_for(board):
        plot(board, out_dir / "plots" / name)
    path = out_dir / "index.html"
    atomic_write_bytes(path, page(board, clip_media(out_dir, board["clips"]), load_comparisons(out_dir)).encode())
    return path
