"""`wavebench preview CLIP [--out DIR] [--video]`: draw a clip's ground truth on its frames.

Reads only the clip folder (docs/dataset-format.md). Drawn per person: the visible box (solid,
the person's colour), the amodal box (thin grey), the upper-body box (thin yellow), both hands
(filled dot: visible; ring: hidden), and a label "id action [rate Hz]" (rate in red while a
gesture is under way). Writes PNG stills (default: 6 evenly spaced frames) or preview_gt.mp4.
"""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from clipformat.check import ClipFolderError, read_annotations
from clipformat.yaml_loader import SpecError

GREY, YELLOW, RED, WHITE = (160, 160, 160), (0, 220, 255), (40, 40, 255), (255, 255, 255)
UPSCALE_BELOW = 480       # frames smaller than this are enlarged (nearest) so labels stay legible


def add_arguments(parser) -> None:
    parser.add_argument("clip", type=Path, help="a clip folder (with COMPLETE)")
    parser.add_argument("--out", type=Path, default=None, help="output folder (default: CLIP/preview)")
    parser.add_argument("--video", action="store_true", help="write preview_gt.mp4 of every frame instead of stills")
    parser.add_argument("--stills", type=int, default=6, help="number of evenly spaced stills (default 6)")
    parser.add_argument("--frames", type=int, nargs="*", default=None, help="exact frame indices to draw")


def person_colour(pid: int) -> tuple[int, int, int]:
    hue = (pid * 47) % 180
    bgr = cv2.cvtColor(np.uint8([[[hue, 220, 255]]]), cv2.COLOR_HSV2BGR)[0, 0]
    return int(bgr[0]), int(bgr[1]), int(bgr[2])


def _box(img, box, colour, thickness, scale):
    if box is None:
        return
    x0, y0, x1, y1 = (int(round(v * scale)) for v in box)
    cv2.rectangle(img, (x0, y0), (x1 - 1, y1 - 1), colour, thickness)


def draw_frame(img: np.ndarray, frame: dict, scale: float) -> np.ndarray:
    out = img.copy()
    for p in frame.get("persons", []):
        colour = person_colour(p["id"])
        _box(out, p.get("box_amodal"), GREY, 1, scale)
        _box(out, p.get("box_upper"), YELLOW, 1, scale)
        _box(out, p.get("box_visible"), colour, 2, scale)
        for hand in p.get("hands", []):
            centre = tuple(int(round(v * scale)) for v in hand["xy"])
            cv2.circle(out, centre, 3, colour if hand["visible"] else GREY, -1 if hand["visible"] else 1)
        anchor = p.get("box_visible") or p.get("box_amodal")
        if anchor is None:
            continue
        label = f"{p['id']} {p['action']}"
        if p.get("gesture_active"):
            label += f" {p['gesture_rate_hz']:.2f} Hz"
        org = (int(anchor[0] * scale), max(10, int(anchor[1] * scale) - 4))
        cv2.putText(out, label, org, cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 0, 0), 3, cv2.LINE_AA)
        cv2.putText(out, label, org, cv2.FONT_HERSHEY_SIMPLEX, 0.4,
                    RED if p.get("gesture_active") else WHITE, 1, cv2.LINE_AA)
    cv2.putText(out, f"frame {frame['index']}  t={frame.get('time_s', 0):.2f}s", (6, out.shape[0] - 8),
                cv2.FONT_HERSHEY_SIMPLEX, 0.45, WHITE, 1, cv2.LINE_AA)
    return out


def load_clip(clip: Path) -> dict:
    try:
        return read_annotations(clip)
    except ClipFolderError as exc:
        raise SpecError(str(clip), None, "CLIP", exc.problem) from None


def run(args) -> int:
    ann = load_clip(args.clip)
    out_dir = args.out or args.clip / "preview"
    out_dir.mkdir(parents=True, exist_ok=True)
    frames = ann["frames"]
    scale = max(1, int(np.ceil(UPSCALE_BELOW / ann["height"])))
    if args.video:
        picks = range(len(frames))
    elif args.frames:
        picks = [i for i in args.frames if 0 <= i < len(frames)]
    else:
        picks = sorted(set(np.linspace(0, len(frames) - 1, max(1, args.stills)).round().astype(int).tolist()))
    writer = None
    for i in picks:
        frame = frames[i]
        img = cv2.imread(str(args.clip / "frames" / f"{frame['index']:06d}.png"))
        if img is None:
            raise SpecError(str(args.clip), None, "frames", f"cannot read frame {frame['index']}")
        if scale > 1:
            img = cv2.resize(img, None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST)
        drawn = draw_frame(img, frame, scale)
        if args.video:
            if writer is None:
                path = out_dir / "preview_gt.mp4"
                writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), ann["fps"],
                                         (drawn.shape[1], drawn.shape[0]))
            writer.write(drawn)
        else:
            cv2.imwrite(str(out_dir / f"gt_{frame['index']:06d}.png"), drawn)
    if writer is not None:
        writer.release()
        print(f"preview: {out_dir / 'preview_gt.mp4'} ({len(picks)} frames)")
    else:
        print(f"preview: {len(picks)} stills in {out_dir}")
    return 0
