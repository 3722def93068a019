"""Sim-vs-real: do the adapters rank the same on a synthetic suite and on a real one?

For the adapters scored on both suites (upper bounds left out: they read the truth), the
Spearman and Kendall (tau-b) rank correlation of one clip rate (CLIP_RATES), with a 95 %
percentile bootstrap interval: each resample draws clips with replacement within each
suite, the same draw for every adapter (the adapters stay paired on their clips).
Written to <synthetic results>/sim-vs-real-<real suite>.json / .md and shown on the
synthetic suite's page. Command: `wavebench compare-suites SYN REAL`.
"""
from __future__ import annotations

import html
import json
from pathlib import Path

import numpy as np

from . import stats
from .leaderboard import LEADERBOARD_SCHEMA, results_from_clip_table
from .metrics import CLIP_RATES, rate
from clipformat.files import atomic_write_bytes, atomic_write_json

SCHEMA = "wavebench-sim-vs-real/1"
FILE_PREFIX = "sim-vs-real-"
DEFAULT_METRIC = "dr"


class CompareError(ValueError):
    """A results folder that cannot be compared (missing, not scored, no shared adapters)."""


def load_suite_results(folder: Path) -> tuple[dict, list[dict]]:
    """(leaderboard.json, its per-clip outcomes) of one results folder."""
    path = Path(folder) / "leaderboard.json"
    if not path.is_file():
        raise CompareError(f"{path}: no leaderboard; score the suite first (`wavebench run`)")
    board = json.loads(path.read_text())
    if not board.get("clip_table"):
        raise CompareError(f"{path}: no per-clip table (written before {LEADERBOARD_SCHEMA}); "
                           f"score the suite again (`wavebench run --suite {board.get('suite', '<suite>')} "
                           f"--results {Path(folder).parent} --adapters ...`)")
    return board, results_from_clip_table(board)


def _indicators(results: list[dict], adapters: list[str], metric: str) -> tuple[list[str], np.ndarray, np.ndarray]:
    """(clip ids, member[adapter, clip], hit[adapter, clip]) as 0/1 arrays."""
    spec = CLIP_RATES[metric]
    clips = sorted({r["clip_id"] for r in results})
    column = {c: i for i, c in enumerate(clips)}
    member = np.zeros((len(adapters), len(clips)))
    hit = np.zeros((len(adapters), len(clips)))
    row = {a: i for i, a in enumerate(adapters)}
    for r in results:
        if r["adapter"] in row and spec.member(r):
            member[row[r["adapter"]], column[r["clip_id"]]] = 1
            hit[row[r["adapter"]], column[r["clip_id"]]] = bool(spec.hit(r))
    return clips, member, hit


def _values(member: np.ndarray, hit: np.ndarray, index: np.ndarray) -> np.ndarray:
    """Per adapter, the rate over the resampled clips `index` (NaN when no member clip)."""
    den = member[:, index].sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0, hit[:, index].sum(axis=1) / np.where(den > 0, den, 1), np.nan)


def _correlate(x: np.ndarray, y: np.ndarray) -> tuple[float | None, float | None]:
    keep = np.isfinite(x) & np.isfinite(y)
    return stats.rank_correlations(list(x[keep]), list(y[keep]))


def compare(syn_dir: Path, real_dir: Path, metric: str = "dr", seed: int = stats.BOOTSTRAP_SEED,
            resamples: int = stats.BOOTSTRAP_RESAMPLES) -> dict:
    if metric not in CLIP_RATES:
        raise CompareError(f"unknown metric {metric!r} (known: {', '.join(CLIP_RATES)})")
    syn_board, syn = load_suite_results(syn_dir)
    real_board, real = load_suite_results(real_dir)
    upper = {r["adapter"] for r in syn + real if r.get("upper_bound")}
    adapters = sorted(({r["adapter"] for r in syn} & {r["adapter"] for r in real}) - upper)
    per_adapter = []
    for a in adapters:
        s, r = rate([x for x in syn if x["adapter"] == a], metric), rate([x for x in real if x["adapter"] == a], metric)
        per_adapter.append({"adapter": a, "synthetic": s, "real": r})
    scored = [p for p in per_adapter if p["synthetic"]["n"] and p["real"]["n"]]
    if len(scored) < 2:
        raise CompareError(f"{len(scored)} adapter(s) have {CLIP_RATES[metric].label} on both suites "
                           f"(upper bounds left out): a rank correlation needs at least 2")
    names = [p["adapter"] for p in scored]
    rho, tau = stats.rank_correlations([p["synthetic"]["value"] for p in scored], [p["real"]["value"] for p in scored])
    syn_clips, syn_member, syn_hit = _indicators(syn, names, metric)
    real_clips, real_member, real_hit = _indicators(real, names, metric)
    rng = np.random.default_rng(seed)
    draws = {"spearman": [], "kendall": []}
    undefined = 0
    for _ in range(resamples):
        si = rng.integers(0, len(syn_clips), len(syn_clips))
        ri = rng.integers(0, len(real_clips), len(real_clips))
        b_rho, b_tau = _correlate(_values(syn_member, syn_hit, si), _values(real_member, real_hit, ri))
        if b_rho is None:
            undefined += 1
            continue
        draws["spearman"].append(b_rho)
        draws["kendall"].append(b_tau)
    intervals = {k: ([float(v) for v in np.percentile(d, [2.5, 97.5])] if d else None) for k, d in draws.items()}
    return {
        "schema": SCHEMA, "metric": metric, "metric_label": CLIP_RATES[metric].label,
        "synthetic": {"suite": syn_board["suite"], "suite_hash": syn_board["suite_hash"], "clips": len(syn_clips)},
        "real": {"suite": real_board["suite"], "suite_hash": real_board["suite_hash"], "clips": len(real_clips)},
        "adapters": per_adapter, "correlated": names,
        "spearman": rho, "kendall": tau, "ci95": intervals,
        "bootstrap": {"resamples": resamples, "seed": seed, "undefined": undefined,
                      "method": "percentile bootstrap, clips drawn with replacement within each suite, the same "
                                "draw for every adapter; resamples where a side is constant are left out"},
    }


def _rate_text(r: dict) -> str:
    if not r["n"]:
        return "n/a"
    lo, hi = r["ci95"]
    return f"{100 * r['value']:.0f} % [{100 * lo:.0f}, {100 * hi:.0f}] ({r['k']}/{r['n']})"


def _corr_text(value, interval) -> str:
    if value is None:
        return "n/a (a side is constant)"
    return f"{value:+.2f}" + (f" [{interval[0]:+.2f}, {interval[1]:+.2f}]" if interval else " [no interval]")


def summary_lines(c: dict) -> list[str]:
    b = c["bootstrap"]
    lines = [f"{c['metric_label']} of {len(c['correlated'])} adapters on `{c['synthetic']['suite']}` "
             f"({c['synthetic']['clips']} clips) and on `{c['real']['suite']}` ({c['real']['clips']} clips); "
             f"upper bounds left out.",
             f"Spearman rho {_corr_text(c['spearman'], c['ci95']['spearman'])}, Kendall tau-b "
             f"{_corr_text(c['kendall'], c['ci95']['kendall'])} (95 % {b['method']}; {b['resamples']} resamples, "
             f"seed {b['seed']}, {b['undefined']} undefined)."]
    if min(c["synthetic"]["clips"], c["real"]["clips"]) < 30 or len(c["correlated"]) < 5:
        lines.append("Few clips or few adapters: the interval, not the point value, is the finding.")
    return lines


def markdown(c: dict) -> str:
    lines = [f"# Sim vs real: {c['synthetic']['suite']} vs {c['real']['suite']}", ""] + summary_lines(c)
    lines += ["", f"| adapter | {c['metric_label']} synthetic | {c['metric_label']} real |", "|---|---|---|"]
    lines += [f"| {p['adapter']} | {_rate_text(p['synthetic'])} | {_rate_text(p['real'])} |" for p in c["adapters"]]
    return "\n".join(lines) + "\n"


def sim_real_html(c: dict, board: dict) -> str:
    e = html.escape
    parts = [f"<h2>Sim vs real: {e(c['synthetic']['suite'])} vs {e(c['real']['suite'])}</h2>",
             "<div class='sim-vs-real'>"]
    if c["synthetic"]["suite_hash"] != board.get("suite_hash"):
        parts.append("<p><b>Stale:</b> computed on another version of this suite; run "
                     "<code>wavebench compare-suites</code> again.</p>")
    parts += [f"<p>{e(line)}</p>" for line in summary_lines(c)]
    parts.append(f"<table class='sim-vs-real'><tr><th>adapter</th><th>{e(c['metric_label'])} synthetic</th>"
                 f"<th>{e(c['metric_label'])} real</th></tr>")
    parts += [f"<tr><td>{e(p['adapter'])}</td><td>{e(_rate_text(p['synthetic']))}</td><td>{e(_rate_text(p['real']))}</td></tr>"
              for p in c["adapters"]]
    parts.append("</table></div>")
    return "\n".join(parts)


def write(c: dict, out_dir: Path) -> Path:
    """sim-vs-real-<real suite>[-<metric>].json / .md: DR keeps the plain name, every other
    metric its own files, so comparing on a second metric does not replace the first."""
    stem = f"{FILE_PREFIX}{c['real']['suite']}" + ("" if c["metric"] == DEFAULT_METRIC else f"-{c['metric']}")
    atomic_write_json(Path(out_dir) / f"{stem}.json", c)
    atomic_write_bytes(Path(out_dir) / f"{stem}.md", markdown(c).encode())
    return Path(out_dir) / f"{stem}.json"


def load_comparisons(out_dir: Path) -> list[dict]:
    out = []
    for path in sorted(Path(out_dir).glob(f"{FILE_PREFIX}*.json")):
        data = json.loads(path.read_text())
        if data.get("schema") == SCHEMA:
            out.append(data)
    return out
