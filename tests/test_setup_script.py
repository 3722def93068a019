"""scripts/setup.sh: one line per step, a failing step's log shown with its path; the licence field."""
import re
import subprocess
import tomllib
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def run_steps(tmp_path, body: str) -> subprocess.CompletedProcess:
    script = (REPO / "scripts" / "setup.sh").read_text()
    step = re.search(r"^step\(\) \{.*?^\}", script, re.S | re.M).group(0)
    text = f"set -euo pipefail\nLOGS={tmp_path}/logs\nLOG_TAIL=200\nmkdir -p $LOGS\n{step}\n{body}\n"
    return subprocess.run(["bash", "-c", text], capture_output=True, text=True)


def test_a_quiet_step_prints_one_line_and_logs_its_noise(tmp_path):
    done = run_steps(tmp_path, "step noisy 'a noisy step' bash -c 'seq 1 500'")
    assert done.returncode == 0 and done.stdout.strip().splitlines() == ["setup: a noisy step ... ok (0 s)"]
    assert (tmp_path / "logs" / "noisy.log").read_text().splitlines()[-1] == "500"


def test_a_failing_step_shows_its_error_in_full_and_names_the_log(tmp_path):
    done = run_steps(tmp_path, "step bad 'a bad step' bash -c 'seq 1 300; echo \"error: exactly this\" >&2; exit 3'\n"
                               "echo not reached")
    assert done.returncode == 3 and "FAILED (exit 3)" in done.stdout and "not reached" not in done.stdout
    assert "error: exactly this" in done.stderr and f"full log: {tmp_path}/logs/bad.log" in done.stderr
    assert "the last 200 of 301 lines" in done.stderr


def test_the_licence_is_an_spdx_string():
    project = tomllib.loads((REPO / "pyproject.toml").read_text())
    assert project["project"]["license"] == "Apache-2.0"
