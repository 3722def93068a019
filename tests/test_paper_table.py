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
