"""The leaderboard page in a real headless chromium (Debian's), driven over the DevTools pipe."""
import json
import os
import select
import shutil
import subprocess

import pytest

from benchmark.cli import main as wavebench
from handmade_clips import Figure, write_clip

CHROMIUM = "/usr/bin/chromium"
REPLY_TIMEOUT_S = 30
PAGE_FACTS = """JSON.stringify({
  rows: [...document.querySelectorAll('#leaderboard tr')].map(r => [...r.cells].map(c => c.innerText.trim())),
  clips: [...document.querySelectorAll('#clips tr')].map(r => [...r.cells].map(c => c.innerText.trim())),
  links: [...document.querySelectorAll('#clips a')].map(a => a.getAttribute('href')),
  notes: [...document.querySelectorAll('#notes li')].map(li => li.innerText),
  paired: (document.querySelector('#paired') || {innerText: ''}).innerText,
  images: [...document.images].map(i => ({src: i.getAttribute('src'), complete: i.complete, width: i.naturalWidth})),
})"""


class DevToolsPipe:
    """Chromium with --remote-debugging-pipe: NUL-terminated JSON messages on fds 3 (in) and 4 (out)."""

    def __init__(self, profile_dir):
        to_chrome_r, self._to_chrome = os.pipe()
        self._from_chrome, from_chrome_w = os.pipe()

        def wire_fds():
            os.dup2(to_chrome_r, 3)
            os.dup2(from_chrome_w, 4)

        self.process = subprocess.Popen(
            [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
             "--disable-component-update", "--disable-sync", "--no-first-run", f"--user-data-dir={profile_dir}",
             "--remote-debugging-pipe", "about:blank"],
            preexec_fn=wire_fds, close_fds=False, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self._buffer, self._next_id = b"", 0

    def _read_message(self) -> dict:
        while b"\0" not in self._buffer:
            ready, _, _ = select.select([self._from_chrome], [], [], REPLY_TIMEOUT_S)
            if not ready:
                raise RuntimeError(f"chromium sent nothing for {REPLY_TIMEOUT_S} s")
            chunk = os.read(self._from_chrome, 65536)
            if not chunk:
                raise RuntimeError("chromium closed the DevTools pipe")
            self._buffer += chunk
        message, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(message)

    def call(self, method, session=None, **params) -> dict:
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params}
        if session:
            message["sessionId"] = session
        os.write(self._to_chrome, json.dumps(message).encode() + b"\0")
        while True:
            reply = self._read_message()
            if reply.get("id") == self._next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply["result"]

    def wait_event(self, name, session) -> dict:
        while True:
            message = self._read_message()
            if message.get("method") == name and message.get("sessionId") == session:
                return message

    def page_facts(self, url) -> dict:
        target = self.call("Target.createTarget", url="about:blank")["targetId"]
        session = self.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
        self.call("Page.enable", session)
        self.call("Page.navigate", session, url=url)
        self.wait_event("Page.loadEventFired", session)
        result = self.call("Runtime.evaluate", session, expression=PAGE_FACTS, returnByValue=True)
        self.call("Target.closeTarget", targetId=target)
        return json.loads(result["result"]["value"])

    def close(self):
        try:
            self.call("Browser.close")
        except RuntimeError:
            pass
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        os.close(self._to_chrome)
        os.close(self._from_chrome)


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    if not os.access(CHROMIUM, os.X_OK):
        pytest.fail(f"{CHROMIUM} is missing: scripts/setup.sh installs Debian's chromium")
    pipe = DevToolsPipe(tmp_path_factory.mktemp("chromium-profile"))
    yield pipe
    pipe.close()


def test_leaderboard_page_shows_the_table_and_every_image_loads(tmp_path, browser):
    clips = tmp_path / "page-suite"
    clips.mkdir()
    wave = write_clip(clips, "wave", [Figure(1, "wave_both", 80, 90)], num_frames=12, fps=15.0)
    (wave / "preview.mp4").write_bytes(b"not really a video")  # the clip folder's preview video
    write_clip(clips, "walk", [Figure(2, "walk", 20, 90, vx=2.0)], num_frames=12, fps=15.0,
               conditions={"altitude_m": 15.0, "light": "overcast", "shake": "high", "distractors": "walkers"})
    assert wavebench(["run", "--clips", str(clips), "--results", str(tmp_path / "results"), "--adapters", "oracle,null"]) == 0
    out = tmp_path / "results" / "page-suite"
    facts = browser.page_facts((out / "index.html").as_uri())
    header, *rows = facts["rows"]
    assert header[:4] == ["adapter", "DR", "FDR", "MR"]
    by_name = {row[0]: row for row in rows}
    assert set(by_name) == {"oracle upper bound", "null"}
    # each rate: value, 95 % Wilson interval, (hits/clips)
    assert by_name["oracle upper bound"][1:4] == ["100 % [21, 100] (1/1)", "0 % [0, 79] (0/1)", "0 % [0, 79] (0/1)"]
    assert by_name["null"][1] == "0 % [0, 79] (0/1)"
    assert any("Only 2 clips" in note for note in facts["notes"])
    assert "No difference between detectors is shown to be real" in facts["paired"]

    # the per-clip outcome table: one row per clip, an outcome per adapter, a warning for short clips
    clip_header, *clip_rows = facts["clips"]
    assert clip_header[:4] == ["clip", "preview", "conditions", "kind"] and "null" in clip_header
    clip_rows = {row[0]: dict(zip(clip_header, row)) for row in clip_rows}
    assert set(clip_rows) == {"wave", "walk"}
    assert clip_rows["wave"]["oracle (upper bound)"].startswith("correct 0.00 s") and clip_rows["wave"]["null"] == "miss"
    assert clip_rows["walk"]["kind"] == "no_signal short" and "periodicity window" in clip_rows["walk"]["notes"]
    assert "altitude_m 15" in clip_rows["walk"]["conditions"]
    assert "videos/wave.mp4" in facts["links"] and (out / "videos" / "wave.mp4").read_bytes() == b"not really a video"
    assert "no video" in clip_rows["walk"]["preview"]  # the walk clip folder has no preview.mp4
    sources = {image["src"] for image in facts["images"]}
    assert {"plots/detection_vs_altitude.png", "plots/time_to_detection.png", "plots/runtime.png",
            "previews/wave.jpg", "previews/walk.jpg"} <= sources
    assert all(image["complete"] and image["width"] > 0 for image in facts["images"]), facts["images"]

    # the check can fail: a copy of the page with one image gone shows it as not loaded
    broken = tmp_path / "broken"
    shutil.copytree(out, broken)
    (broken / "previews" / "walk.jpg").unlink()
    widths = {i["src"]: i["width"] for i in browser.page_facts((broken / "index.html").as_uri())["images"]}
    assert widths["previews/walk.jpg"] == 0 and widths["previews/wave.jpg"] > 0


def test_sweep_axes_are_conditions_with_their_own_plots(tmp_path):
    """A sweep's axes (sun elevation from the annotations, gimbal shake from scene.resolved.yaml)
    are breakdown conditions, and each that takes two values gets a DR plot; one that no clip
    states gets neither a plot nor a table."""
    clips = tmp_path / "sweep-suite"
    clips.mkdir()
    for sun, gimbal in ((15, 0.1), (45, 0.1), (75, 0.8)):
        clip = write_clip(clips, f"wave-sun{sun}", [Figure(1, "wave_both", 80, 90)], num_frames=12, fps=15.0,
                          conditions={"altitude_m": 12.0, "light": "sunny", "shake": "medium",
                                      "distractors": "none", "sun_elevation_deg": float(sun)})
        (clip / "scene.resolved.yaml").write_text(f"shake: {{level: medium, gimbal_deg: {gimbal}}}\n"
                                                  "world: {ground: {kind: stubble}}\n")
    assert wavebench(["run", "--clips", str(clips), "--results", str(tmp_path / "r"), "--adapters", "oracle,null"]) == 0
    out = tmp_path / "r" / "sweep-suite"
    oracle = next(r for r in json.loads((out / "leaderboard.json").read_text())["rows"] if r["adapter"] == "oracle")
    assert set(oracle["breakdown"]["sun_elevation_deg"]) == {"15", "45", "75"}
    assert oracle["breakdown"]["gimbal_shake_deg"]["0.1"]["dr"] == 1.0 and set(oracle["breakdown"]["ground"]) == {"stubble"}
    assert set(oracle["breakdown"]["wind_strength"]) == {"n/a"}
    plots = {p.name for p in (out / "plots").iterdir()}
    assert {"detection_vs_altitude.png", "detection_vs_sun_elevation_deg.png", "detection_vs_gimbal_shake_deg.png"} <= plots
    assert "detection_vs_wind_strength.png" not in plots
    page = (out / "index.html").read_text()
    assert "plots/detection_vs_sun_elevation_deg.png" in page and "sun elevation (degrees)" in page
    assert "wind_strength = n/a" not in page and "sun_elevation_deg = 45" in page
    assert "## By sun_elevation_deg" in (out / "leaderboard.md").read_text()


def test_distractor_people_are_counted_from_the_labels_and_plotted(tmp_path):
    """The number of people who never wave both arms is a condition counted from a clip's labelled
    people; a suite with wavers among 0, 1 and 2 walkers gets a DR plot against it, while a
    walker-only clip adds a value with no DR and so no second point."""
    clips = tmp_path / "walkers-suite"
    clips.mkdir()
    for count in (0, 1, 2):
        walkers = [Figure(2 + i, "walk", 20, 40 + 30 * i, vx=1.0) for i in range(count)]
        write_clip(clips, f"wave-walkers{count}", [Figure(1, "wave_both", 110, 90)] + walkers, num_frames=12)
    assert wavebench(["run", "--clips", str(clips), "--results", str(tmp_path / "r"), "--adapters", "oracle"]) == 0
    out = tmp_path / "r" / "walkers-suite"
    oracle = json.loads((out / "leaderboard.json").read_text())["rows"][0]
    assert {v: m["clips"] for v, m in oracle["breakdown"]["distractor_people"].items()} == {"0": 1, "1": 1, "2": 1}
    assert "detection_vs_distractor_people.png" in {p.name for p in (out / "plots").iterdir()}

    only_walkers = tmp_path / "kth-style"
    only_walkers.mkdir()
    write_clip(only_walkers, "wave", [Figure(1, "wave_both", 80, 90)], num_frames=12)
    write_clip(only_walkers, "walk", [Figure(1, "walk", 20, 90, vx=1.0)], num_frames=12)
    assert wavebench(["run", "--clips", str(only_walkers), "--results", str(tmp_path / "r2"), "--adapters", "oracle"]) == 0
    board = json.loads((tmp_path / "r2" / "kth-style" / "leaderboard.json").read_text())
    assert set(board["rows"][0]["breakdown"]["distractor_people"]) == {"0", "1"}
    assert "detection_vs_distractor_people.png" not in {p.name for p in (tmp_path / "r2" / "kth-style" / "plots").iterdir()}
