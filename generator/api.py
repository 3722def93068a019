"""The generator's public API: resolve a scene, render it into a clip folder.

    resolve_scene(scene_path, overrides=None) -> dict      (plain Python, no Blender)
    render_scene(scene_path, out_dir, preset=None, frames=None, overrides=None) -> Path

`overrides` is a dict deep-merged into the scene before validation, e.g.
{"camera": {"resolution": [160, 120]}, "duration": 0.5}. Rendering runs in a worker
process (`python -m generator.blender.worker`), one per clip, so no Blender state
leaks from one clip into the next.
"""
from __future__ import annotations

import os
import subprocess
import sys
from collections import deque
from pathlib import Path

from clipformat.check import is_complete
from generator import clip
from generator.spec import merge, resolve_scene as _resolve
from clipformat.yaml_loader import SpecError

REPO = Path(__file__).resolve().parent.parent


class RenderError(RuntimeError):
    """The render worker failed; the message carries the end of its log."""


def resolve_scene(scene_path: str | Path, overrides: dict | None = None) -> dict:
    return _resolve(scene_path, overrides)


def _cli_overrides(preset: str | None, frames: tuple | None, overrides: dict | None) -> dict:
    extra: dict = {}
    if preset is not None:
        extra["render"] = {"preset": preset}
    if frames is not None:
        extra["frames"] = list(frames)
    return merge(overrides or {}, extra)


def _check_out_dir(out_dir: Path) -> None:
    if out_dir.exists() and not (is_complete(out_dir) or (out_dir.is_dir() and not any(out_dir.iterdir()))):
        raise SpecError(str(out_dir), None, "--out", "exists and is not a clip folder (no COMPLETE); "
                        "refusing to replace it")


def run_worker(partial: Path, progress=None) -> None:
    """Run the Blender worker on `partial`; `progress(done, total[, seconds])` is called as
    frames finish (seconds: the time that frame took; absent for the initial count)."""
    log_path = partial / "render.log"
    tail: deque = deque(maxlen=30)
    cmd = [sys.executable, "-m", "generator.blender.worker", str(partial)]
    with open(log_path, "a") as log, subprocess.Popen(cmd, cwd=REPO, stdout=subprocess.PIPE,
                                                       stderr=subprocess.STDOUT, text=True) as proc:
        try:
            for line in proc.stdout:
                if line.startswith("@@wavebench frame "):
                    fields = line.split()[2:]
                    if progress is not None:
                        progress(int(fields[0]), int(fields[1]), *map(float, fields[2:]))
                else:
                    log.write(line)
                    tail.append(line.rstrip())
        except BaseException:
            proc.kill()
            raise
    if proc.returncode != 0:
        raise RenderError(f"the render worker failed (exit {proc.returncode}); log: {log_path}\n" + "\n".join(tail))


def out_path(out_dir: str | Path) -> Path:
    """The clip folder to write, absolute and with symbolic links resolved: the render worker
    runs in the repository, and a finished clip replaces the folder a link points to."""
    out_dir = Path(out_dir)
    if out_dir.is_symlink() and not out_dir.exists():
        raise SpecError(str(out_dir), None, "--out", f"is a symbolic link to nothing ({os.readlink(out_dir)})")
    try:
        return out_dir.resolve()
    except (OSError, RuntimeError) as exc:
        raise SpecError(str(out_dir), None, "--out", f"cannot resolve the path: {exc}") from None


def render_spec(spec: dict, out_dir: str | Path, progress=None) -> Path:
    """Render `spec` into `out_dir` while holding its lock; another render writing the same
    folder is refused at once (a SpecError), before anything is written."""
    out_dir = out_path(out_dir)
    try:
        with clip.out_lock(out_dir, wait=False):
            return _render_locked(spec, out_dir, progress)
    except clip.FolderBusy as exc:
        raise SpecError(str(out_dir), None, "--out", f"{exc}; wait for it, or choose another --out") from None


def _render_locked(spec: dict, out_dir: Path, progress) -> Path:
    if clip.same_clip(out_dir, spec):
        return out_dir
    _check_out_dir(out_dir)
    partial = clip.prepare_partial(out_dir, spec)
    run_worker(partial, progress)
    return clip.finish_clip(partial, out_dir, spec)


def render_scene(scene_path: str | Path, out_dir: str | Path, preset: str | None = None,
                 frames: tuple | None = None, overrides: dict | None = None, progress=None) -> Path:
    """Render a scene file into the clip folder `out_dir` (returned). Re-running resumes an
    interrupted render of the same resolved spec; a complete identical clip is kept as is."""
    spec = resolve_scene(scene_path, _cli_overrides(preset, frames, overrides))
    return render_spec(spec, out_dir, progress)
