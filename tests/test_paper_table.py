"""The reproduction table's first-try comparison with Table IV (benchmark/paper_table.py)."""
from benchmark.paper_table import first_try_agreement, paper_first_try
from benchmark.results import RESULT_SCHEMA, write_result
from clipformat.yaml_loader import load_yaml
from suites.loader import suite_path


def test_the_paper_first_try_counts_found_in_try_one_and_clean_trials_without_a_subject():
    clips = [{"id": "a", "tags": {"paper_tries": 1, "paper_outcome": "Success"}},
             {"id": "b", "tags": {"paper_tries": 2, "paper_outcome": "Success"}},
             {"id": "c", "tags": {"paper_tries": None, "paper_outcome": "Success"}},
             {"id": "d", "tags": {"paper_tries": 4, "paper_outcome": "Failure"}},
             {"id": "e", "tags": {"row": 1}}]
    assert paper_first_try(clips) == {"a": True, "b": False, "c": True, "d": False}


def test_table_iv_has_twelve_first_try_successes_in_twenty_two():
    first_try = paper_first_try(load_yaml(suite_path("uav-trials")).data["clips"])
    # Table IV: 18 successes, 6 of them with 2 tries (the text says 5 took one more traversal)
    assert len(first_try) == 22 and sum(first_try.values()) == 12


def result(clip_id: str, success: bool, suite_hash: str = "h") -> dict:
    trial = {"outcome": "success" if success else "failure"}
    return {"schema": RESULT_SCHEMA, "adapter": "x", "clip_id": clip_id, "suite_hash": suite_hash,
            "score": {"trial": trial}, "status": "ok"}


def test_agreement_counts_the_trials_whose_outcome_is_the_papers_first_try(tmp_path):
    for clip_id, success in (("a", True), ("b", True), ("d", False)):
        write_result(tmp_path, result(clip_id, success), None)
    write_result(tmp_path, result("c", False, suite_hash="old"), None)  # another suite's result: not counted
    first_try = {"a": True, "b": False, "c": True, "d": False}
    assert first_try_agreement(tmp_path, "x", "h", first_try) == "2/3"
    assert first_try_agreement(tmp_path, "y", "h", first_try) == "n/a"


def test_a_partial_board_gives_the_papers_outcomes_on_its_scored_trials_only(tmp_path):
    import json
    from benchmark.paper_table import table_rows
    for clip_id, success in (("trial-01", True), ("trial-06", False)):
        write_result(tmp_path / "uav-trials", dict(result(clip_id, success), adapter="reference_cpp_paper"), None)
    board = {"suite_hash": "h", "clips": ["trial-01", "trial-06"],
             "missing_clips": [f"trial-{i:02d}" for i in range(1, 23) if i not in (1, 6)],
             "rows": [{"adapter": "reference_cpp_paper",
                       "metrics": {"dr": 0.5, "fdr": 0.0, "mr": 0.5, "trial_success": 0.5, "trial_mean_tries": None,
                                   "signal_clips": 2, "no_signal_clips": 0}}]}
    (tmp_path / "uav-trials" / "leaderboard.json").write_text(json.dumps(board))
    lines = table_rows("uav-trials", tmp_path, ["reference_cpp_paper"])
    assert all("uav-trials (partial: 2 of 22 clips)" in line for line in lines)
    # Table IV: trial 1 succeeded at the first try, trial 6 failed (4 tries)
    assert "Table IV on these 2 trials (one retry allowed) | | | | | 50.0 % (1/2)" in lines[0]
    assert "first try only, these trials | | | | | 50.0 % (1/2)" in lines[1]
    assert lines[2].endswith("| 50.0 % | n/a | 2/2 |") and "81.8" not in "".join(lines)
