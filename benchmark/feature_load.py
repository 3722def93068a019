"""Does a clip load the paper's feature stage as the paper's own drone footage did (Table V)?

    .venv/bin/python -m benchmark.feature_load --kth KTH_SOURCE SOURCE [SOURCE ...] [--repeats R]

A source is a clip folder (frames/ and annotations.json) or a video file. Table V of the paper
gives the "feature detection & tracking" time per frame on one machine: 0.529 ms on KTH
(160x120, the kth config's 100 features) and 13.69 ms on the UAV trials (640x480, at most 500
features): 25.9 times as much. Either figure depends on the machine; their ratio depends on
how many corners the frames give FAST at threshold 30, which LK then tracks. This command
runs the KTH source through the `kth` preset and every other source through `paper`
(`wavebench-refdet --threads 1 --clock cpu`, `--repeats` rounds interleaved) and prints per
source the FAST-30 corners per frame the preset keeps (median over frames, capped at its
`max_features`), the features stage's mean CPU ms per frame, and that time as a multiple of
the KTH source's: the figure to hold against Table V's 25.9. With them, the salient stage's
clustering on the same runs (`--set report_clusters=true`): DBSCAN clusters per processed
frame (median) and cluster boxes kept per frame (mean), to compare a render with real
footage stage by stage.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

import cv2
import numpy as np

from detector_adapters.reference_cpp.bench import corner_budget, load, preset_config, run_detector, stage_times
from detector_adapters.reference_cpp_adapter import build

from .bench_cpp_clips import clip_source
from .clip_truth import ClipError

TABLE_V_FEATURES_MS = {"KTH": 0.529, "UAV": 13.69}  # paper, Table V, ms per frame
TABLE_V_RATIO = TABLE_V_FEATURES_MS["UAV"] / TABLE_V_FEATURES_MS["KTH"]


def grey_frames(source: Path):
    """The source's frames in grey, in order (a video's decoded frames or a clip's PNGs)."""
    if source.is_dir():
        for path in sorted((source / "frames").glob("*.png")):
            yield cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
        return
    capture = cv2.VideoCapture(str(source))
    while True:
        ok, frame = capture.read()
        if not ok:
            break
        yield cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY)
    capture.release()


def kept_corners(binary: Path, source: Path, preset: str) -> tuple[float, tuple[int, int]]:
    """Median corners per frame at the preset's FAST threshold (30 in `kth` and `paper`), at most
    its budget, and the frame size (w, h)."""
    fast = cv2.FastFeatureDetector_create(int(preset_config(binary, preset)["fast_threshold"]))
    counts, size = [], None
    for grey in grey_frames(source):
        if grey is not None:
            size = (grey.shape[1], grey.shape[0])
            counts.append(len(fast.detect(grey)))
    if not counts:
        raise ClipError(f"{source}: no readable frames")
    budget = corner_budget(binary, preset, (), size)
    return float(np.median(np.minimum(counts, budget))), size


def detector_source(source: Path, scratch: Path) -> tuple[str, list[str]]:
    """A label for the source (a clip's id, a video's file name) and the binary's input arguments."""
    if source.is_dir():
        return clip_source(source, scratch)
    if not source.is_file():
        raise ClipError(f"{source}: no such clip folder or video file")
    return source.name, ["--video", str(source)]


def timed_runs(binary: Path, sources: dict, repeats: int) -> tuple[dict, dict]:
    """Per source: the median over interleaved rounds of the features stage's mean CPU
    ms/frame, and (median clusters per frame, mean boxes kept per frame) of its runs (the
    same every round: same frames, same detections)."""
    means, clustering = {name: [] for name in sources}, {}
    for _ in range(repeats):
        for name, (argv, preset) in sources.items():
            records = run_detector(binary, argv, preset, ("--set", "report_clusters=true"))
            means[name].append(float(stage_times(records)["features"].mean()))
            clustering[name] = (float(np.median([r["clusters"] for r in records])),
                                float(np.mean([r["boxes_kept"] for r in records])))
    return {name: statistics.median(values) for name, values in means.items()}, clustering


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sources", type=Path, nargs="+", help="clip folders or video files, through `paper`")
    parser.add_argument("--kth", type=Path, required=True, help="a KTH clip (video or clip folder), through `kth`")
    parser.add_argument("--repeats", type=int, default=3, help="interleaved rounds (default 3)")
    args = parser.parse_args(argv)
    binary = build()
    runs = [(args.kth, "kth")] + [(source, "paper") for source in args.sources]
    print(f"wavebench-refdet: {binary} (--threads 1, --clock cpu); before: {load()}")
    with tempfile.TemporaryDirectory(prefix="wavebench-feature-load-") as tmp:
        try:
            labelled = {str(path): detector_source(path, Path(tmp)) for path, _ in runs}
            sources = {str(path): (labelled[str(path)][1], preset) for path, preset in runs}
            corners = {str(path): kept_corners(binary, path, preset) for path, preset in runs}
        except ClipError as exc:
            print(f"feature_load: {exc}", file=sys.stderr)
            return 2
        medians, clustering = timed_runs(binary, sources, args.repeats)
    reference = medians[str(args.kth)]
    print(f"median of {args.repeats} interleaved rounds; after: {load()}")
    print(f"{'source':<40}{'preset':>8}{'size':>10}{'corners':>9}{'ms/frame':>10}{'/ KTH':>8}"
          f"{'clusters':>10}{'kept/frame':>12}")
    for path, preset in runs:
        name = str(path)
        count, (w, h) = corners[name]
        clusters, kept = clustering[name]
        print(f"{labelled[name][0][:40]:<40}{preset:>8}{f'{w}x{h}':>10}{count:>9.0f}{medians[name]:>10.3f}"
              f"{medians[name] / reference:>8.1f}{clusters:>10.1f}{kept:>12.2f}")
    print(f"paper, Table V: UAV {TABLE_V_FEATURES_MS['UAV']} ms / KTH {TABLE_V_FEATURES_MS['KTH']} ms "
          f"= {TABLE_V_RATIO:.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
