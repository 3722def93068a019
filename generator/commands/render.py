"""`wavebench render SCENE.yaml --out DIR [--preset draft|final] [--frames A:B]`."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tqdm import tqdm


def frame_range(text: str) -> tuple[int, int]:
    """'A:B' -> (A, B): timeline frames A <= f < B."""
    try:
        first, end = (int(v) for v in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected A:B (e.g. 0:30), got {text!r}") from None
    return first, end


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scene", type=Path, help="scene YAML (docs/scene-format.md)")
    parser.add_argument("--out", type=Path, required=True, help="clip folder to write")
    parser.add_argument("--preset", choices=("draft", "final"), help="render preset (default: the scene's)")
    parser.add_argument("--frames", type=frame_range, metavar="A:B",
                        help="render timeline frames A <= f < B only (default: the whole duration)")


def run(args: argparse.Namespace) -> int:
    from generator.api import RenderError, render_scene

    bars: list = []

    def progress(done: int, total: int, *_seconds: float) -> None:
        if not bars:
            bars.append(tqdm(total=total, unit="frame", desc=f"render {args.scene.name}"))
        bars[0].n = done
        bars[0].refresh()

    try:
        clip = render_scene(args.scene, args.out, preset=args.preset, frames=args.frames, progress=progress)
    except RenderError as exc:
        print(f"wavebench render: {exc}", file=sys.stderr)
        return 1
    finally:
        for bar in bars:
            bar.close()
    print(f"clip: {clip}\n  frames: {clip / 'frames'}\n  ground truth: {clip / 'annotations.json'}"
          + (f"\n  preview: {clip / 'preview.mp4'}" if (clip / "preview.mp4").exists() else ""))
    return 0
