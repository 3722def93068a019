"""How closely a preset's ego-motion estimate follows a rendered clip's true camera motion.

    .venv/bin/python -m benchmark.ego_motion_check CLIP_DIR [CLIP_DIR ...] [--presets paper,wavebench]

Each clip's frames go through `wavebench-refdet --set report_homography=true` with the
platform facts its adapter would be given. Each processed frame's estimate T_t^{t-1} is held
against the truth's `H_to_prev` (both map a ground point's pixel in this frame to its pixel
in the previous one) on a 16 x 12 grid of image points:
- frame error: the median distance, in px, between the two mappings of the grid;
- window drift: both chained over the last N = 4 s x fps frames (the stationarity test's
  window, Eqs. 2-3), the median distance between the chains' mappings of the grid. A static
  ground point appears to move this far over the window; the paper's threshold is 30 px.
Windows holding a skipped frame (no estimate) are left out and counted (`broken`). Rendered clips only:
real footage has no true homographies.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from detector_adapters.reference_cpp_adapter import build

from .bench_cpp_clips import detector_input
from .clip_truth import ClipError, checked_annotations

WINDOW_SECONDS = 4.0  # the detectors' window N = 4 x fps (paper Sec. III-D)
GRID = (16, 12)


def image_grid(width: int, height: int) -> np.ndarray:
    """GRID points (homogeneous, 3 x n) spread over the image, 5 % in from its edges."""
    xs = np.linspace(0.05 * width, 0.95 * width, GRID[0])
    ys = np.linspace(0.05 * height, 0.95 * height, GRID[1])
    x, y = np.meshgrid(xs, ys)
    return np.stack([x.ravel(), y.ravel(), np.ones(x.size)])


def grid_distance(a: np.ndarray, b: np.ndarray, grid: np.ndarray) -> float:
    """Median distance (px) between the grid mapped by homography a and by homography b."""
    pa, pb = a @ grid, b @ grid
    return float(np.median(np.linalg.norm(pa[:2] / pa[2] - pb[:2] / pb[2], axis=0)))


def preset_argv(variant: str) -> list[str]:
    """A preset, optionally with settings over it: "wavebench+homography_method=lmeds+..."."""
    preset, *settings = variant.split("+")
    return ["--preset", preset, *(arg for setting in settings for arg in ("--set", setting))]


def estimates(binary: Path, source: list[str], preset: str) -> dict[int, np.ndarray]:
    """Frame index -> the preset's T_t^{t-1}, for every processed frame but the first;
    `preset` may carry settings (preset_argv)."""
    argv = [str(binary), *source, *preset_argv(preset), "--set", "report_homography=true", "--no-timings"]
    done = subprocess.run(argv, capture_output=True, text=True, check=True)
    records = (json.loads(line) for line in done.stdout.splitlines())
    return {r["frame"]: np.array(r["t_to_prev"], float).reshape(3, 3) for r in records if "t_to_prev" in r}


def compare(estimated: dict[int, np.ndarray], annotations: dict) -> dict:
    """Frame errors and window drifts of the estimates against the truth."""
    frames = annotations["frames"]
    width, height = int(annotations["width"]), int(annotations["height"])
    grid = image_grid(width, height)
    window = int(round(WINDOW_SECONDS * float(annotations["fps"])))
    truth = {i: np.array(f["H_to_prev"], float) for i, f in enumerate(frames) if f.get("H_to_prev") is not None}
    frame_errors = [grid_distance(estimated[i], truth[i], grid) for i in sorted(estimated) if i in truth]
    drifts, broken = [], 0
    for end in range(window, len(frames)):
        steps = range(end - window + 2, end + 1)  # T of frames end-N+2 .. end: frame end -> end-N+1
        if not all(i in estimated and i in truth for i in steps):
            broken += 1
            continue
        chained_estimate, chained_truth = np.eye(3), np.eye(3)
        for i in steps:
            chained_estimate, chained_truth = chained_estimate @ estimated[i], chained_truth @ truth[i]
        drifts.append(grid_distance(chained_estimate, chained_truth, grid))
    return {"frame_errors": np.array(frame_errors), "drifts": np.array(drifts), "broken_windows": broken}


def summary_line(preset: str, result: dict) -> str:
    errors, drifts = result["frame_errors"], result["drifts"]
    if not len(errors):
        return f"  {preset:<12}no processed frame with a truth homography"
    drift = (f"{np.median(drifts):>11.1f}{np.percentile(drifts, 90):>11.1f}"
             f"{f'{int((drifts >= 30).sum())}/{len(drifts)}':>11}" if len(drifts) else f"{'-':>11}" * 3)
    return (f"  {preset:<12}{len(errors):>7}{np.median(errors):>9.3f}{np.percentile(errors, 90):>9.3f}"
            f"{int((errors > 1).sum()):>8}{drift}{result['broken_windows']:>8}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("clips", type=Path, nargs="+", help="rendered clip folders (frames/ and annotations.json)")
    parser.add_argument("--presets", default="paper,wavebench",
                        help="comma-separated presets, each optionally with settings over it "
                             "(wavebench+homography_method=lmeds); default paper,wavebench")
    args = parser.parse_args(argv)
    binary = build()
    print(f"frame error and {WINDOW_SECONDS:g} s window drift, px: median of the grid distances "
          f"between estimate and truth ({GRID[0]}x{GRID[1]} points)")
    with tempfile.TemporaryDirectory(prefix="wavebench-ego-motion-") as tmp:
        for clip in args.clips:
            try:
                annotations = checked_annotations(clip)
                source = detector_input(clip, annotations, Path(tmp))
            except ClipError as exc:
                print(f"ego_motion_check: {exc}", file=sys.stderr)
                return 2
            print(f"\n{annotations.get('clip_id', clip.name)} ({clip})")
            print(f"  {'preset':<12}{'frames':>7}{'err med':>9}{'err p90':>9}{'> 1 px':>8}"
                  f"{'drift med':>11}{'drift p90':>11}{'>= 30 px':>11}{'broken':>8}")
            for preset in filter(None, args.presets.split(",")):
                print(summary_line(preset, compare(estimates(binary, source, preset), annotations)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
