"""Intervals, n/a where a rate cannot be measured, short-clip warnings, paired comparisons,
an interval-aware regression gate, and sim-vs-real rank correlations, on handmade results."""
import argparse
import json
from pathlib import Path

import pytest

from benchmark import leaderboard, sim_real, stats
from benchmark.cli import main as wavebench
from benchmark.commands.run import adapters_from
from benchmark.regression import compare

REPO = Path(__file__).resolve().parents[1]


def result(adapter, clip, kind="signal", outcome="miss", *, upper=False, boxless=False, fps=15.0, frames=150,
           trial=None, group="walk", hash_="h"):
    score = {"kind": kind, "outcome": outcome, "table3_group": group if kind == "no_signal" else None,
             "gesture_start_frame": 0 if kind == "signal" else None, "first_correct_frame": None,
             "time_to_detection_s": 1.0 if outcome == "correct" else None, "false_alarms": 0,
             "duration_s": frames / fps, "frame_tp": 0, "frame_fp": 0, "frame_fn": 0,
             "trial": {"outcome": trial, "reason": f"trial {trial}", "tries": 1} if trial else None}
    if boxless:
        score["box_metrics"] = False
    return {"suite": "s", "suite_hash": hash_, "clip_id": clip, "clip_dir": clip, "conditions": {},
            "num_frames": frames, "fps": fps, "generator_version": "g", "blender_version": "b",
            "adapter": adapter, "adapter_version": "1", "upper_bound": upper, "status": "ok", "reason": "",
            "warnings": {}, "runtime": {"wall_s": 1.0, "ms_total_reported": 0.0, "frames_reported": 0}, "score": score}


def board_of(outcomes: dict, kind="signal", **kw) -> dict:
    """outcomes: {adapter: [outcome per clip]} on clips c0, c1, ..."""
    results = [result(a, f"c{i}", kind, o, **kw) for a, os_ in outcomes.items() for i, o in enumerate(os_)]
    return leaderboard.build(results, "s", "h")


def row(board, adapter):
    return next(r for r in board["rows"] if r["adapter"] == adapter)


def test_wilson_mcnemar_and_holm_numbers():
    low, high = stats.wilson(3, 5)
    assert (round(100 * low, 1), round(100 * high, 1)) == (23.1, 88.2)
    assert stats.wilson(0, 0) is None and stats.wilson(0, 4)[0] == 0.0
    assert stats.exact_mcnemar(6, 0) == pytest.approx(2 / 64) and stats.exact_mcnemar(1, 1) == 1.0
    assert stats.holm([0.01, 0.04, 0.03]) == pytest.approx([0.03, 0.06, 0.06])


def test_every_rate_cell_shows_its_interval_and_clips():
    board = board_of({"a": ["correct"] * 3 + ["miss"] * 2})
    m = row(board, "a")["metrics"]
    assert leaderboard.rate_cell(m, "dr") == "60 % [23, 88] (3/5)"
    assert m["rates"]["dr"] == {"k": 3, "n": 5, "value": 0.6, "ci95": pytest.approx(list(stats.wilson(3, 5)))}
    assert "| 60 % [23, 88] (3/5) |" in leaderboard.markdown(board)
    assert "Only 5 clips" in leaderboard.markdown(board)  # a mini suite is never the paper's figure


def test_fdr_without_boxes_is_na_and_the_oracle_row_says_why():
    results = [result("det", "r0", outcome="detected", boxless=True), result("det", "r1", boxless=True),
               result("oracle", "r0", boxless=True, upper=True), result("oracle", "r1", boxless=True, upper=True)]
    board = leaderboard.build(results, "real", "h")
    det, oracle = row(board, "det")["metrics"], row(board, "oracle")["metrics"]
    assert det["dr"] == 0.5 and det["fdr"] is None and det["signal_clips_without_boxes"] == 2
    assert leaderboard.rate_cell(det, "fdr") == "n/a"  # never 0 %
    assert oracle["dr"] is None and oracle["mr"] is None and oracle["upper_bound_clips_left_out"] == 2
    md = leaderboard.markdown(board)
    assert "| oracle (upper bound) | 1 | n/a | n/a | n/a |" in md
    assert "signal_clips_without_boxes = 2" in md and "not a failure of the scorer" in md
    entry = board["clip_table"][0]
    assert leaderboard.outcome_text(entry["outcomes"]["oracle"]).startswith("n/a")
    assert "no boxes" in entry["notes"][0]


def test_a_clip_shorter_than_the_periodicity_window_is_flagged():
    short = result("det", "ps7", kind="no_signal", outcome="clean", fps=30.0, frames=72)
    board = leaderboard.build([short, result("det", "long", kind="no_signal", outcome="clean")], "s", "h")
    entry = {e["clip"]: e for e in board["clip_table"]}
    assert entry["ps7"]["short_for_window"] and not entry["long"]["short_for_window"]
    assert "2.4 s in all, shorter than the 4 s periodicity window" in entry["ps7"]["notes"][0]
    assert row(board, "det")["metrics"]["clips_shorter_than_window"] == 1
    md = leaderboard.markdown(board)
    assert "no_signal (short)" in md and "shorter than the 4 s periodicity window" in md


def test_paired_comparison_says_which_difference_is_real():
    board = board_of({"a": ["correct"] * 8 + ["miss"] * 2, "b": ["miss"] * 8 + ["correct"] * 0 + ["miss"] * 2,
                      "c": ["correct"] * 7 + ["miss"] * 3})
    pairs = {(c["a"], c["b"]): c for c in board["paired"]["comparisons"]}
    ab = pairs[("a", "b")]
    assert (ab["a_only"], ab["b_only"], ab["better"]) == (8, 0, "a") and ab["p"] == pytest.approx(2 / 256)
    assert ab["real"] and not pairs[("a", "c")]["real"]
    md = leaderboard.markdown(board)
    assert "Real: a better than b on DR" in md and "Real: a better than c" not in md


def test_regress_flags_only_changes_outside_the_interval_and_is_deterministic():
    base = board_of({"det": ["correct", "correct", "miss"]})
    noise = board_of({"det": ["correct", "miss", "miss"]})  # 1/3 lies inside the baseline's [21, 94]
    loss = board_of({"det": ["miss", "miss", "miss"]})  # 0/3 lies outside it
    dr = lambda findings: next(f for f in findings if f.metric == "dr")  # noqa: E731
    within = dr(compare(base, noise))
    assert within.changed and not within.regressed and "within the interval" in within.note
    assert dr(compare(base, loss)).regressed
    assert [f.line() for f in compare(base, loss)] == [f.line() for f in compare(base, loss)]


def test_the_committed_ci_smoke_baseline_still_fails_on_a_real_regression():
    folder = REPO / "results" / "ci-smoke"
    baseline = json.loads((folder / "leaderboard.json").read_text())
    assert baseline["schema"] == leaderboard.LEADERBOARD_SCHEMA
    results = [json.loads(p.read_text()) for p in sorted((folder / "clips").glob("*/*.json"))]
    same = leaderboard.build(results, baseline["suite"], baseline["suite_hash"])
    assert not [f for f in compare(baseline, same) if f.regressed]
    for r in results:  # the paper's detector stops finding its waver
        if r["adapter"] == "reference_cpp_paper" and r["score"]["outcome"] == "correct":
            r["score"].update(outcome="miss", first_correct_frame=None, time_to_detection_s=None)
    worse = leaderboard.build(results, baseline["suite"], baseline["suite_hash"])
    flagged = {(f.adapter, f.metric) for f in compare(baseline, worse) if f.regressed}
    assert ("reference_cpp_paper", "dr") in flagged


def test_suite_folder_with_labels_and_all_plus_a_yaml(tmp_path, monkeypatch, capsys):
    import cv2
    import numpy as np

    footage = tmp_path / "field"
    footage.mkdir()
    writer = cv2.VideoWriter(str(footage / "wave.avi"), cv2.VideoWriter_fourcc(*"MJPG"), 15.0, (64, 48))
    for i in range(6):
        writer.write(np.full((48, 64, 3), 20 * i, np.uint8))
    writer.release()
    (footage / "labels.yaml").write_text("format: wavebench-real/1\nname: field\nclips:\n"
                                         "  - {id: wave-1, video: wave.avi, action: wave_both}\n")
    monkeypatch.setenv("WAVEBENCH_CACHE", str(tmp_path / "cache"))
    assert wavebench(["run", "--suite", str(footage), "--adapters", "null", "--results", str(tmp_path / "r")]) == 0
    board = json.loads((tmp_path / "r" / "field" / "leaderboard.json").read_text())
    assert board["rows"][0]["metrics"]["signal_clips_without_boxes"] == 1
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(SystemExit):
        wavebench(["run", "--suite", str(empty), "--adapters", "null"])
    assert "a folder without labels.yaml" in capsys.readouterr().err

    mine = tmp_path / "mine.yaml"
    mine.write_text('name: mine\nversion: "1"\ncommand: ["true"]\n')
    names = [a.name for a in adapters_from(argparse.Namespace(adapters=f"all,{mine}", register=[]))]
    assert "mine" in names and "null" in names and "oracle" in names and len(names) == len(set(names))


def write_board(folder: Path, outcomes: dict, kind="signal", upper=()):
    folder.mkdir(parents=True)
    results = [result(a, f"{folder.name}-{i}", kind, o, upper=a in upper)
               for a, os_ in outcomes.items() for i, o in enumerate(os_)]
    leaderboard.write(leaderboard.build(results, folder.name, "h"), folder)


def test_compare_suites_writes_rank_correlations_with_a_seeded_interval(tmp_path, capsys):
    c, m = "correct", "miss"
    write_board(tmp_path / "syn", {"a": [c, c, c, c, m], "b": [c, c, m, m, m], "d": [m, m, m, m, m],
                                   "oracle": [c] * 5}, upper=("oracle",))
    write_board(tmp_path / "real", {"a": [c, c, c, m], "b": [c, m, m, m], "d": [m, m, m, m], "oracle": [m] * 4},
                upper=("oracle",))
    argv = ["compare-suites", "syn", "real", "--results", str(tmp_path), "--resamples", "300"]
    assert wavebench(argv) == 0
    out = json.loads((tmp_path / "syn" / "sim-vs-real-real.json").read_text())
    assert out["correlated"] == ["a", "b", "d"]  # the upper bound is left out
    assert out["spearman"] == pytest.approx(1.0) and out["kendall"] == pytest.approx(1.0)
    low, high = out["ci95"]["spearman"]
    assert -1.0 <= low <= high <= 1.0 and low < 1.0  # resampled clips can break the order
    assert wavebench(argv) == 0 and json.loads((tmp_path / "syn" / "sim-vs-real-real.json").read_text()) == out
    page = (tmp_path / "syn" / "index.html").read_text()
    assert "Sim vs real: syn vs real" in page and "Spearman rho +1.00" in page
    assert "Spearman rho +1.00" in capsys.readouterr().out
    assert wavebench([*argv, "--metric", "mr"]) == 0  # a second metric: its own files, the first kept
    assert json.loads((tmp_path / "syn" / "sim-vs-real-real-mr.json").read_text())["metric"] == "mr"
    assert json.loads((tmp_path / "syn" / "sim-vs-real-real.json").read_text()) == out
    assert "MR synthetic" in (tmp_path / "syn" / "index.html").read_text()
    assert wavebench(["compare-suites", "syn", "nowhere", "--results", str(tmp_path)]) == 2


def test_compare_suites_needs_two_adapters(tmp_path):
    write_board(tmp_path / "syn", {"a": ["correct"]})
    write_board(tmp_path / "real", {"a": ["miss"]})
    with pytest.raises(sim_real.CompareError, match="at least 2"):
        sim_real.compare(tmp_path / "syn", tmp_path / "real")


def test_a_suite_scored_in_two_parts_adds_up_to_one_board(tmp_path, monkeypatch, capsys):
    import cv2
    import numpy as np

    footage = tmp_path / "field"
    footage.mkdir()
    lines = ["format: wavebench-real/1", "name: field", "clips:"]
    for name in ("wave-1", "wave-2", "walk-1"):
        writer = cv2.VideoWriter(str(footage / f"{name}.avi"), cv2.VideoWriter_fourcc(*"MJPG"), 15.0, (64, 48))
        for i in range(6):
            writer.write(np.full((48, 64, 3), 20 * i, np.uint8))
        writer.release()
        lines.append(f"  - {{id: {name}, video: {name}.avi, action: {name.split('-')[0].replace('wave', 'wave_both')}}}")
    (footage / "labels.yaml").write_text("\n".join(lines) + "\n")
    monkeypatch.setenv("WAVEBENCH_CACHE", str(tmp_path / "cache"))
    run = ["run", "--suite", str(footage), "--adapters", "null", "--results", str(tmp_path / "r")]
    assert wavebench(run + ["--only", "wave-*"]) == 0
    board = json.loads((tmp_path / "r" / "field" / "leaderboard.json").read_text())
    assert board["clips"] == ["wave-1", "wave-2"] and board["missing_clips"] == ["walk-1"]
    md = (tmp_path / "r" / "field" / "leaderboard.md").read_text()
    assert "2 of 3 clips (partial)" in md and "not yet scored: walk-1" in md
    assert wavebench(run + ["--only", "walk-1"]) == 0
    whole = json.loads((tmp_path / "r" / "field" / "leaderboard.json").read_text())
    assert whole["clips"] == ["walk-1", "wave-1", "wave-2"] and whole["missing_clips"] == []
    assert whole["suite_hash"] == board["suite_hash"] and "partial" not in (tmp_path / "r" / "field" / "leaderboard.md").read_text()
    assert wavebench(run + ["--only", "run-*"]) == 2
    assert "--only: 'run-*' matches no clip of suite field (its clips: wave-1, wave-2, walk-1)" in capsys.readouterr().err
    assert wavebench(["run", "--clips", str(tmp_path), "--only", "wave-1", "--adapters", "null"]) == 2
    assert "--only picks clips of a suite (--suite)" in capsys.readouterr().err


def test_a_row_scored_by_two_adapter_versions_is_named():
    first, second = result("det", "c0"), result("det", "c1")
    second["adapter_version"] = "2"
    md = leaderboard.markdown(leaderboard.build([first, second], "s", "h", ("c0", "c1")))
    assert "more than one version of the same adapter" in md and "det (1, 2)" in md
    assert "more than one version" not in leaderboard.markdown(leaderboard.build([first], "s", "h", ("c0",)))
