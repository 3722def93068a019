"""`wavebench regress`: within tolerance passes, a drop beyond it fails with a non-zero exit."""
import json

import pytest

from benchmark.cli import main as wavebench
from benchmark.regression import TOLERANCES
from handmade_clips import Figure, write_clip


@pytest.fixture(scope="module")
def scored(tmp_path_factory):
    root = tmp_path_factory.mktemp("regress")
    clips = root / "tiny"
    clips.mkdir()
    write_clip(clips, "wave", [Figure(1, "wave_both", 80, 90)], num_frames=10, fps=15.0)
    write_clip(clips, "walk", [Figure(2, "walk", 20, 90, vx=2.0)], num_frames=10, fps=15.0)
    assert wavebench(["run", "--clips", str(clips), "--results", str(root / "results"), "--adapters", "oracle,null"]) == 0
    return clips, root / "results", json.loads((root / "results" / "tiny" / "leaderboard.json").read_text())


def write_baseline(path, board):
    path.write_text(json.dumps(board))
    return str(path)


def test_same_results_pass_and_a_drop_beyond_tolerance_fails(tmp_path, scored, capsys):
    clips, results, board = scored
    same = write_baseline(tmp_path / "same.json", board)
    assert wavebench(["regress", "--clips", str(clips), "--results", str(results), "--baseline", same, "--no-run"]) == 0
    better = json.loads(json.dumps(board))
    null = next(row for row in better["rows"] if row["adapter"] == "null")
    oracle = next(row for row in better["rows"] if row["adapter"] == "oracle")
    # the baseline's null found the wave (1/1): now it misses it, beyond the tolerance and the baseline's interval
    null["metrics"]["dr"], null["metrics"]["rates"]["dr"] = oracle["metrics"]["dr"], oracle["metrics"]["rates"]["dr"]
    assert wavebench(["regress", "--clips", str(clips), "--results", str(results),
                      "--baseline", write_baseline(tmp_path / "better.json", better), "--no-run"]) == 1
    out = capsys.readouterr().out
    assert "REGRESSED null" in out and " dr " in out and "1 regression(s)" in out
    within = json.loads(json.dumps(board))
    next(row for row in within["rows"] if row["adapter"] == "null")["metrics"]["dr"] = TOLERANCES["dr"][1]
    assert wavebench(["regress", "--clips", str(clips), "--results", str(results),
                      "--baseline", write_baseline(tmp_path / "within.json", within), "--no-run"]) == 0


def test_regress_runs_the_baseline_adapters_and_misses_none(tmp_path, scored, capsys):
    clips, _, board = scored
    baseline = write_baseline(tmp_path / "b.json", board)
    assert wavebench(["regress", "--clips", str(clips), "--results", str(tmp_path / "run"), "--baseline", baseline]) == 0
    assert (tmp_path / "run" / "tiny" / "leaderboard.json").exists()
    extra = json.loads(json.dumps(board))
    extra["rows"].append({**extra["rows"][0], "adapter": "mog2_periodic"})
    current = tmp_path / "run"
    assert wavebench(["regress", "--clips", str(clips), "--results", str(current), "--no-run",
                      "--baseline", write_baseline(tmp_path / "extra.json", extra)]) == 1
    assert "mog2_periodic" in capsys.readouterr().out


def test_bad_baseline_is_a_clear_error(tmp_path, scored, capsys):
    clips, results, _ = scored
    bad = tmp_path / "bad.json"
    bad.write_text("{\n  \"rows\": [\n")
    assert wavebench(["regress", "--clips", str(clips), "--results", str(results), "--baseline", str(bad), "--no-run"]) == 2
    assert "bad.json:3: not valid JSON" in capsys.readouterr().err


def test_leaderboard_is_rebuilt_from_stored_per_clip_results(tmp_path, scored, capsys):
    clips, results, board = scored
    (results / "tiny" / "leaderboard.json").unlink()
    (results / "tiny" / "leaderboard.md").unlink()
    assert wavebench(["leaderboard", "--clips", str(clips), "--results", str(results)]) == 0
    assert json.loads((results / "tiny" / "leaderboard.json").read_text()) == board
    assert "oracle (upper bound)" in capsys.readouterr().out
    assert wavebench(["leaderboard", "--clips", str(clips), "--results", str(tmp_path)]) == 2


def test_a_baseline_of_another_suite_is_refused_unless_allowed(tmp_path, scored, capsys):
    clips, results, board = scored
    other = write_baseline(tmp_path / "other.json", {**board, "suite_hash": "0" * 64})
    argv = ["regress", "--clips", str(clips), "--results", str(results), "--baseline", other, "--no-run"]
    capsys.readouterr()
    assert wavebench(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "other.json: key 'suite_hash'" in err[0] and "--allow-different-suite" in err[0]
    assert wavebench(argv + ["--allow-different-suite"]) == 0
    assert "note: suite hash" in capsys.readouterr().err
