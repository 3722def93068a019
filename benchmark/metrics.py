"""Every leaderboard metric, declared once (definitions: docs/metrics.md).

One `declare(...)` says all there is to say about a metric: its key in leaderboard.json,
its label, how it aggregates one adapter's per-clip results, how its table cell reads,
which direction is better, how far it may move before `wavebench regress` fails, and the
kind of 95 % interval it carries. The leaderboard rows (`leaderboard.summarize`), the
Markdown and HTML tables, the paired comparisons, sim-vs-real and the regression gate all
read METRICS. To add a metric: one declaration here, and its row in docs/metrics.md.

Conventions: a per-clip result is the harness's dict (`status`, `score`, `runtime`,
`num_frames`, ...); fractions are in [0, 1] (cells show percentages); an empty
denominator gives None, shown "n/a", never 0. Declaration order is column order.
"""
from __future__ import annotations

import statistics
from collections import defaultdict
from dataclasses import dataclass
from typing import Callable

import numpy as np

from . import stats

HIGHER, LOWER = "higher", "lower"  # the better direction
WILSON, BOOTSTRAP = "wilson", "bootstrap"  # interval kinds: a rate over clips; a resampled statistic
DETECTED = ("correct", "detected")  # "detected": a real clip without boxes, judged in time only
PERIODICITY_WINDOW_S = 4.0  # the paper's window N = 4 x fps: a detector cannot call a track periodic sooner
BOOTSTRAP_MIN_CLIPS = 5  # fewer clips carrying a quantity: no bootstrap interval (it would be degenerate)
WILSON_METHOD = "Wilson score interval, 95 %"
BOOTSTRAP_METHOD = (f"percentile bootstrap over clips, 95 %, "
                    f"{stats.BOOTSTRAP_RESAMPLES} resamples, seed {stats.BOOTSTRAP_SEED}")
INTERVAL_METHODS = {  # as leaderboard.json (schema 2) states them: which metrics carry which interval
    "rates over clips (DR, FDR, MR, FDR walk/run/no-signal, trial success)": WILSON_METHOD,
    "precision, recall, FA/min, TTD median": BOOTSTRAP_METHOD,
}
RUNTIME_METRIC = "ms_per_frame"  # compared by `regress` only with --runtime-tolerance (it depends on the machine)


@dataclass(frozen=True, kw_only=True)
class Metric:
    """A value over one adapter's per-clip results. Without `cell` it is a count the row
    carries (in leaderboard.json) but no column shows."""

    name: str
    aggregate: Callable[[list[dict]], object]
    label: str = ""
    cell: Callable[[dict], str] | None = None  # the table cell, from a row's metrics
    in_breakdown: bool = False  # also a column of the per-condition tables on the page
    better: str | None = None
    tolerance: float | None = None  # absolute, in the metric's unit: how far `regress` lets it move
    interval: str | None = None
    in_row: bool = True  # a key of the row's metrics; False: a clip rate found only under rates.<name>

    def compute(self, results: list[dict]):
        return self.aggregate(results)


@dataclass(frozen=True, kw_only=True)
class ClipRate(Metric):
    """A rate over clips: which clips form the denominator (`member`), which are hits.

    Its row carries `rates.<name> = {k, n, value, ci95}` (Wilson); `paired` rates are
    compared between detectors clip by clip (McNemar)."""

    member: Callable[[dict], bool]
    hit: Callable[[dict], bool]
    aggregate: None = None  # a rate aggregates through `member` and `hit`
    interval: str = WILSON
    column: bool = True
    paired: bool = False

    def __post_init__(self):
        if self.column:  # every shown rate reads the same: value, interval, counts
            object.__setattr__(self, "cell", lambda m: rate_cell(m, self.name))

    def counts(self, results: list[dict]) -> dict:
        members = [r for r in results if self.member(r)]
        k = sum(bool(self.hit(r)) for r in members)
        interval = stats.wilson(k, len(members))
        return {"k": k, "n": len(members), "value": ratio(k, len(members)),
                "ci95": list(interval) if interval else None}

    def compute(self, results: list[dict]):
        return self.counts(results)["value"]

    @property
    def higher_is_better(self) -> bool:
        return self.better == HIGHER


@dataclass(frozen=True, kw_only=True)
class ResampledMetric(Metric):
    """A statistic that is not one rate over clips, with a bootstrap interval over clips.

    `resampling(results)` gives (clips that carry the quantity, statistic, per-clip columns)
    for stats.bootstrap."""

    resampling: Callable[[list[dict]], tuple[int, Callable, list]]
    interval: str = BOOTSTRAP

    def interval_over(self, results: list[dict]) -> list | None:
        carriers, statistic, columns = self.resampling(results)
        interval = stats.bootstrap(statistic, columns) if carriers >= BOOTSTRAP_MIN_CLIPS else None
        return list(interval) if interval else None


METRICS: dict[str, Metric] = {}


def declare(metric: Metric) -> Metric:
    if metric.name in METRICS:
        raise ValueError(f"metric {metric.name!r} declared twice")
    METRICS[metric.name] = metric
    return metric


# ---- per-clip facts the declarations read


def ratio(num: float, den: float):
    return num / den if den else None


def without_boxes(r: dict) -> bool:
    """A real clip labelled without boxes (judged in time only)."""
    return r["score"].get("box_metrics") is False


def counted_signal(r: dict) -> bool:
    """A waving clip that counts towards DR / MR. The oracle reads boxes: a clip without
    boxes gives it nothing to read, so it is left out of the upper bound's rates."""
    return r["score"]["kind"] == "signal" and not (r.get("upper_bound") and without_boxes(r))


def left_out_of_upper_bound(r: dict) -> bool:
    return r["score"]["kind"] == "signal" and not counted_signal(r)


def window_note(r: dict, window_s: float = PERIODICITY_WINDOW_S) -> str | None:
    """A warning when the clip (after the gesture starts, on a waving clip) is shorter than the
    periodicity window: a detector that needs the window cannot decide, so a miss or a
    `clean` says little."""
    fps, frames = r.get("fps"), r.get("num_frames")
    if not fps or frames is None:
        return None
    start = r["score"].get("gesture_start_frame") if r["score"]["kind"] == "signal" else 0
    span = (frames - (start or 0)) / fps
    if span >= window_s:
        return None
    what = "after the gesture starts" if r["score"]["kind"] == "signal" else "in all"
    return (f"{span:.1f} s {what}, shorter than the {window_s:g} s periodicity window "
            f"(the paper's N = 4 x fps): a detector cannot decide here")


def ok_runs(results: list[dict]) -> list[dict]:
    return [r for r in results if r["status"] == "ok"]


def of_kind(results: list[dict], kind: str) -> list[dict]:
    return [r["score"] for r in results if r["score"]["kind"] == kind]


def total(key: str, results: list[dict]) -> int:
    return sum(r["score"][key] for r in results)


def detection_times(results: list[dict]) -> list[float]:
    """Seconds from the gesture start to the first correct box, clip order (the bootstrap's columns)."""
    return [s["time_to_detection_s"] for s in of_kind(results, "signal") if s["time_to_detection_s"] is not None]


def ok_minutes(results: list[dict]) -> float:
    return sum(r["score"]["duration_s"] for r in ok_runs(results)) / 60.0


def trials(results: list[dict]) -> list[dict]:
    return [r["score"]["trial"] for r in results if r["score"].get("trial")]


def mean_tries(results: list[dict]) -> float | None:
    tries = [t["tries"] for t in trials(results) if t["outcome"] == "success" and t["tries"]]
    return statistics.fmean(tries) if tries else None


def stage_means(results: list[dict]) -> dict:
    """Mean ms per frame of every stage the adapter reports (the rows of the paper's Table V)."""
    sums: dict = defaultdict(lambda: [0.0, 0])
    for r in ok_runs(results):
        for stage, (spent, count) in (r["runtime"].get("stages_ms") or {}).items():
            sums[stage][0] += spent
            sums[stage][1] += count
    return {stage: spent / count for stage, (spent, count) in sums.items() if count}


def per_frame_ms(results: list[dict], spent: Callable[[dict], float], frames: Callable[[dict], int],
                 to_ms: float = 1.0):
    """Milliseconds per frame over the clips that ran: to_ms x the summed `spent` / the summed frames."""
    ok = ok_runs(results)
    return ratio(to_ms * sum(spent(r) for r in ok), sum(frames(r) for r in ok))


def no_signal(group: str | None = None) -> Callable[[dict], bool]:
    return lambda r: r["score"]["kind"] == "no_signal" and (group is None or r["score"].get("table3_group") == group)


def outcome_is(*outcomes: str) -> Callable[[dict], bool]:
    return lambda r: r["score"]["outcome"] in outcomes


def fraction(num: np.ndarray, den: np.ndarray) -> np.ndarray:
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0, num / np.where(den > 0, den, 1), np.nan)


def frame_columns(results: list[dict], *keys: str) -> list[np.ndarray]:
    return [np.array([r["score"][key] for r in results], dtype=float) for key in keys]


def box_fraction(hits: np.ndarray, others: np.ndarray) -> np.ndarray:
    """hits / (hits + others) per resample, the columns summed over the resampled clips."""
    return fraction(hits.sum(1), hits.sum(1) + others.sum(1))


def box_resampling(other: str) -> Callable[[list[dict]], tuple[int, Callable, list]]:
    def resampling(results):
        tp, others = frame_columns(results, "frame_tp", other)
        return int(((tp + others) > 0).sum()), box_fraction, [tp, others]
    return resampling


def alarm_resampling(results: list[dict]) -> tuple[int, Callable, list]:
    ok = ok_runs(results)
    columns = [[r["score"]["false_alarms"] for r in ok], [r["score"]["duration_s"] / 60.0 for r in ok]]
    return len(ok), lambda alarms, minutes: fraction(alarms.sum(1), minutes.sum(1)), columns


def ttd_resampling(results: list[dict]) -> tuple[int, Callable, list]:
    ttd = detection_times(results)
    return len(ttd), lambda t: np.median(t, axis=1), [ttd]


# ---- table cells


def pct(value) -> str:
    return "n/a" if value is None else f"{100.0 * value:.1f} %"


def num(value, digits: int = 2) -> str:
    return "n/a" if value is None else f"{value:.{digits}f}"


def bounds(ci, scale: float = 100.0, digits: int = 0) -> str:
    return "" if not ci else f" [{scale * ci[0]:.{digits}f}, {scale * ci[1]:.{digits}f}]"


def rate_cell(m: dict, name: str) -> str:
    """'60 % [23, 88] (3/5)': the rate, its 95 % interval and its clips; 'n/a' with no clip to count."""
    r = (m.get("rates") or {}).get(name)
    if r is None:  # a leaderboard of the first schema: no counts
        return pct(m.get(name))
    if not r["n"]:
        return "n/a"
    return f"{100.0 * r['value']:.0f} %{bounds(r['ci95'])} ({r['k']}/{r['n']})"


def boot_bounds(m: dict, name: str, scale: float = 100.0, digits: int = 0) -> str:
    ci = m.get("ci95")
    if ci is None:  # a breakdown cell, or a leaderboard of the first schema
        return ""
    return bounds(ci[name], scale, digits) if ci.get(name) else " [few clips]"


def boxes_cell(name: str, other: str) -> Callable[[dict], str]:
    """'75 % [60, 90] (3/4)': a fraction of boxes, its interval and (frame_tp / frame_tp + `other`)."""
    def cell(m):
        if m.get(name) is None:
            return "n/a"
        k = m.get("frame_tp", 0)
        return f"{100.0 * m[name]:.0f} %{boot_bounds(m, name)} ({k}/{k + m.get(other, 0)})"
    return cell


def ttd_cell(m: dict) -> str:
    if m.get("ttd_median_s") is None:
        return "n/a"
    return f"{m['ttd_median_s']:.2f}{boot_bounds(m, 'ttd_median_s', 1.0, 2)} (n={len(m.get('ttd_s') or []) or '?'})"


def fa_cell(m: dict) -> str:
    if m.get("false_alarms_per_min") is None:
        return "n/a"
    ci = boot_bounds(m, "false_alarms_per_min", 1.0, 2)
    if "false_alarms" not in m:
        return num(m["false_alarms_per_min"])
    return f"{m['false_alarms_per_min']:.2f}{ci} ({m['false_alarms']} in {m['minutes']:.1f} min)"


# ---- the declarations: the rates over clips (Tables II-IV) ...

declare(ClipRate(name="dr", label="DR", member=counted_signal, hit=outcome_is(*DETECTED),
                 better=HIGHER, tolerance=0.05, in_breakdown=True, paired=True))
declare(ClipRate(name="fdr", label="FDR", member=lambda r: counted_signal(r) and not without_boxes(r),
                 hit=outcome_is("false_positive"), better=LOWER, tolerance=0.05, in_breakdown=True))
declare(ClipRate(name="mr", label="MR", member=counted_signal,
                 hit=lambda r: r["score"]["outcome"] not in (*DETECTED, "false_positive"), better=LOWER))
declare(ClipRate(name="fdr_walk", label="FDR walk", member=no_signal("walk"), hit=outcome_is("false_detection"),
                 better=LOWER, in_row=False))
declare(ClipRate(name="fdr_run", label="FDR run", member=no_signal("run"), hit=outcome_is("false_detection"),
                 better=LOWER, in_row=False))
declare(ClipRate(name="fdr_walk_run", label="FDR walk+run", member=no_signal("walk_run"),
                 hit=outcome_is("false_detection"), better=LOWER, column=False, in_row=False))
declare(ClipRate(name="no_signal_fdr", label="FDR no-signal", member=no_signal(), hit=outcome_is("false_detection"),
                 better=LOWER, tolerance=0.05, in_breakdown=True, paired=True))
declare(ClipRate(name="trial_success", label="trial success", member=lambda r: bool(r["score"].get("trial")),
                 hit=lambda r: r["score"]["trial"]["outcome"] == "success",
                 better=HIGHER, tolerance=0.10, in_breakdown=True, paired=True))

# ... the statistics with a bootstrap interval ...

declare(ResampledMetric(name="ttd_median_s", label="TTD median s", cell=ttd_cell, better=LOWER, tolerance=0.5,
                        aggregate=lambda rs: statistics.median(sorted(detection_times(rs))) if detection_times(rs) else None,
                        resampling=ttd_resampling))
declare(ResampledMetric(name="false_alarms_per_min", label="FA/min", cell=fa_cell, better=LOWER, tolerance=0.5,
                        in_breakdown=True, aggregate=lambda rs: ratio(total("false_alarms", ok_runs(rs)), ok_minutes(rs)),
                        resampling=alarm_resampling))
declare(ResampledMetric(name="precision", label="precision", cell=boxes_cell("precision", "frame_fp"),
                        better=HIGHER, tolerance=0.05, resampling=box_resampling("frame_fp"),
                        aggregate=lambda rs: ratio(total("frame_tp", rs), total("frame_tp", rs) + total("frame_fp", rs))))
declare(ResampledMetric(name="recall", label="recall", cell=boxes_cell("recall", "frame_fn"), in_breakdown=True,
                        better=HIGHER, tolerance=0.05, resampling=box_resampling("frame_fn"),
                        aggregate=lambda rs: ratio(total("frame_tp", rs), total("frame_tp", rs) + total("frame_fn", rs))))

# ... runtime and failures ...

declare(Metric(name=RUNTIME_METRIC, label="ms/frame", cell=lambda m: num(m[RUNTIME_METRIC]), better=LOWER,
               aggregate=lambda rs: per_frame_ms(rs, lambda r: r["runtime"]["ms_total_reported"],
                                                 lambda r: r["runtime"]["frames_reported"])))
declare(Metric(name="wall_ms_per_frame", label="wall ms/frame", cell=lambda m: num(m["wall_ms_per_frame"]),
               aggregate=lambda rs: per_frame_ms(rs, lambda r: r["runtime"]["wall_s"], lambda r: r["num_frames"], 1000.0)))
declare(Metric(name="errors", label="errors", cell=lambda m: f"{m['errors']}/{m['clips']}", better=LOWER, tolerance=0,
               aggregate=lambda rs: len(rs) - len(ok_runs(rs))))

# ... and the counts a row carries for the notes, the cells and the reader (no column).

declare(Metric(name="clips", aggregate=len))
declare(Metric(name="signal_clips", aggregate=lambda rs: len(of_kind(rs, "signal"))))
declare(Metric(name="signal_clips_without_boxes",
               aggregate=lambda rs: sum(s.get("box_metrics") is False for s in of_kind(rs, "signal"))))
declare(Metric(name="upper_bound_clips_left_out", aggregate=lambda rs: sum(map(left_out_of_upper_bound, rs))))
declare(Metric(name="no_signal_clips", aggregate=lambda rs: len(of_kind(rs, "no_signal"))))
declare(Metric(name="trials", aggregate=lambda rs: len(trials(rs))))
declare(Metric(name="trial_mean_tries", aggregate=mean_tries))
declare(Metric(name="ttd_mean_s",
               aggregate=lambda rs: statistics.fmean(sorted(detection_times(rs))) if detection_times(rs) else None))
declare(Metric(name="ttd_s", aggregate=lambda rs: sorted(detection_times(rs))))  # left out of breakdowns
declare(Metric(name="false_alarms", aggregate=lambda rs: total("false_alarms", ok_runs(rs))))
declare(Metric(name="minutes", aggregate=ok_minutes))
declare(Metric(name="frame_tp", aggregate=lambda rs: total("frame_tp", rs)))
declare(Metric(name="frame_fp", aggregate=lambda rs: total("frame_fp", rs)))
declare(Metric(name="frame_fn", aggregate=lambda rs: total("frame_fn", rs)))
declare(Metric(name="stage_ms_per_frame", aggregate=stage_means))
declare(Metric(name="clips_shorter_than_window", aggregate=lambda rs: sum(window_note(r) is not None for r in rs)))

CLIP_RATES: dict[str, ClipRate] = {n: m for n, m in METRICS.items() if isinstance(m, ClipRate)}
IN_ROW = [m for m in METRICS.values() if m.in_row]  # the keys of a row's metrics
RESAMPLED: dict[str, ResampledMetric] = {n: m for n, m in METRICS.items() if isinstance(m, ResampledMetric)}
COLUMNS = [(m.label, m.cell) for m in METRICS.values() if m.cell]  # (header, cell) of the Markdown and HTML tables
BREAKDOWN_COLUMNS = [(m.label, m.cell) for m in METRICS.values() if m.cell and m.in_breakdown]
GATED = [m for m in METRICS.values() if m.tolerance is not None]  # what `regress` compares
PAIRED = tuple(name for name, m in CLIP_RATES.items() if m.paired)
TABLE3_RATES = {"walk": "fdr_walk", "run": "fdr_run", "walk_run": "fdr_walk_run"}  # Table III group: its rate


def rate(results: list[dict], name: str) -> dict:
    """{k, n, value, ci95} of one clip rate over `results`."""
    return CLIP_RATES[name].counts(results)


def table3(results: list[dict]) -> dict:
    """{group: {n, fdr}} of the Table III groups present (counts and interval: rates.fdr_<group>)."""
    out = {}
    for group, name in TABLE3_RATES.items():
        counts = rate(results, name)
        if counts["n"]:
            out[group] = {"n": counts["n"], "fdr": counts["value"]}
    return out


def bootstrap_intervals(results: list[dict]) -> dict:
    """Seeded bootstrap over clips for every resampled metric; None for a metric carried by
    fewer than BOOTSTRAP_MIN_CLIPS clips."""
    return {name: m.interval_over(results) for name, m in RESAMPLED.items()}
