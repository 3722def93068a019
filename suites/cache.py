"""The content-addressed cache of rendered clips.

A clip lives at ``<cache>/clips/<key>/`` where ``key`` hashes its resolved spec, the
render preset, the frame limit and the generator and Blender versions
(``SuiteClip.key``). So re-running a suite renders only the clips whose key changed, two
suites that share a clip share its folder, and a suite interrupted half-way resumes with
the clips it had not finished (a folder without ``COMPLETE`` is never used). Each run
also writes ``<cache>/suites/<name>/<suite hash>.json``, mapping the suite's clip ids to
their folders and keys.

A folder with ``COMPLETE`` is reused only after benchmark/clipcheck.py finds it whole: every
frame annotations.json counts, annotations.json matching COMPLETE, and every file matching
the checksums in ``<key>.sums.json`` (written when the clip is rendered, or when an older
clip is first checked), and its annotations naming the generator version the key was made
for (when they name one). A damaged or foreign clip is named on stderr and rendered again.
"""
from __future__ import annotations

import json
import os
import shutil
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from clipformat.check import checked_sums, clip_problem, is_complete, sums_path
from suites.executors import DEFAULT_RENDERER, RenderJob, RenderResult, key_lock, missing_prerequisites, run_jobs
from suites.loader import Suite, SuiteClip
from generator.api import RenderError


class SuiteRenderError(RenderError):
    """Some clips of a suite failed to render; the others are in the cache."""

    def __init__(self, failures: list[RenderResult]):
        self.failures = failures
        lines = "\n".join(f"  {f.clip_id}: {f.error}" for f in failures)
        super().__init__(f"{len(failures)} clip(s) failed to render:\n{lines}")


@dataclass
class RenderReport:
    """What one ensure_rendered call did (for benchmarks and the command line)."""

    folders: list[Path]
    rendered: list[RenderResult] = field(default_factory=list)
    reused: int = 0
    seconds: float = 0.0


def default_cache_dir() -> Path:
    from generator.assets import cache_dir
    return cache_dir()


def cache_root(cache_dir: Path | None = None) -> Path:
    """The cache folder as an absolute path (renderers and manifests never see a relative one)."""
    return Path(cache_dir or default_cache_dir()).absolute()


def clips_dir(cache_dir: Path | None = None) -> Path:
    return cache_root(cache_dir) / "clips"


def expected_frames(clip: SuiteClip) -> int | None:
    """Frames the clip will have, for the progress bar: the resolved spec's [first, end) range."""
    frames = clip.spec.get("frames")
    if isinstance(frames, list) and len(frames) == 2 and all(isinstance(v, int) for v in frames):
        return frames[1] - frames[0]
    return None


def ensure_rendered(suite: Suite, executor: str = "local", workers: int = 1, preset: str | None = None,
                    cache_dir: Path | None = None, ray_address: str | None = None,
                    progress: bool = True, renderer: str = DEFAULT_RENDERER) -> list[Path]:
    """Render what the cache lacks; return the suite's clip folders in suite order."""
    return render_suite(suite, executor, workers, preset, cache_dir, ray_address, progress, renderer).folders


def render_suite(suite: Suite, executor: str = "local", workers: int = 1, preset: str | None = None,
                 cache_dir: Path | None = None, ray_address: str | None = None,
                 progress: bool = True, renderer: str = DEFAULT_RENDERER) -> RenderReport:
    """ensure_rendered, returning what was rendered and reused and how long it took."""
    start = time.monotonic()
    if suite.kind == "real":
        from suites.real_footage import ensure_converted
        folders = ensure_converted(suite, cache_dir)
        return RenderReport(folders=folders, seconds=time.monotonic() - start)
    root = clips_dir(cache_dir)
    effective_preset = preset if preset is not None else suite.preset
    keys = suite.clip_keys(effective_preset)
    folders = [root / key for key in keys]
    jobs: dict[str, RenderJob] = {}
    for clip, key, folder in zip(suite.clips, keys, folders):
        if key not in jobs and not _reusable(clip, folder, suite.versions.generator):
            jobs[key] = RenderJob(key=key, clip_id=clip.id, scene=str(clip.scene), overrides=clip.overrides,
                                  out_dir=str(folder), preset=effective_preset,
                                  expected_frames=expected_frames(clip), renderer=renderer)
    if jobs and not (executor == "ray" and ray_address):  # a remote ray worker's cache is its own machine's
        for problem in missing_prerequisites(renderer):
            raise RenderError(f"cannot render {len(jobs)} clip(s) of suite {suite.name}: {problem}")
    results = run_jobs(list(jobs.values()), executor, workers, ray_address, progress)
    failures = [r for r in results if not r.ok]
    if failures:
        raise SuiteRenderError(sorted(failures, key=lambda r: keys.index(r.key)))
    rendered_keys = {r.key for r in results if r.rendered}
    broken = [(clip.id, _problem_after_render(folder, key in rendered_keys, suite.versions.generator))
              for clip, key, folder in zip(suite.clips, keys, folders)]
    broken = [(cid, why) for cid, why in broken if why]
    if broken:
        raise SuiteRenderError([RenderResult("", cid, False, False, 0.0, 0.0, why) for cid, why in broken])
    write_manifest(suite, keys, folders, effective_preset, cache_root(cache_dir))
    rendered = [r for r in results if r.rendered]
    return RenderReport(folders=folders, rendered=rendered, reused=len(suite.clips) - len(rendered),
                        seconds=time.monotonic() - start)


def _other_generator(folder: Path, generator: str) -> str | None:
    """Why a complete clip was not made by the generator its cache key names, or None. A
    worker reads the generator's source when it starts, so an edit while a suite renders
    could otherwise leave a clip made by other code under the key. Renderers that write no
    generator_version are not checked."""
    with open(folder / "annotations.json", encoding="utf-8") as handle:
        found = json.load(handle).get("generator_version")
    if found is None or found == generator:
        return None
    return (f"its annotations name generator {found}, not {generator} (the generator's source "
            "changed while it rendered)")


def _reusable(clip: SuiteClip, folder: Path, generator: str) -> bool:
    """Whether a cached clip can be used as it is (benchmark/clipcheck.py, and made by this
    generator); a damaged or foreign one is named, removed and so rendered again."""
    if not is_complete(folder):
        return False
    problem = clip_problem(folder) or _other_generator(folder, generator)
    if problem is None:
        return True
    print(f"wavebench: cached clip {clip.id} ({folder}): {problem}; rendering it again", file=sys.stderr, flush=True)
    with key_lock(folder):
        if folder.is_symlink():
            folder.unlink()
        else:
            shutil.rmtree(folder, ignore_errors=True)
        sums_path(folder).unlink(missing_ok=True)
    return False


def _problem_after_render(folder: Path, rendered_now: bool, generator: str) -> str | None:
    """Why a clip is unusable after rendering, or None; its checksums are recorded (anew
    when it was just rendered, on first check for an older clip)."""
    if not is_complete(folder):
        return "no complete clip after rendering"
    if rendered_now:
        sums_path(folder).unlink(missing_ok=True)
    problem = clip_problem(folder)
    if problem:
        return f"the clip is not whole after rendering: {problem}"
    problem = _other_generator(folder, generator)
    if problem:
        return f"the clip was rendered by other code: {problem}"
    checked_sums(folder, record=True)
    return None


def write_manifest(suite: Suite, keys: list[str], folders: list[Path], preset: str | None,
                   cache_dir: Path) -> Path:
    """<cache>/suites/<name>/<hash>.json: which folder holds each clip of this suite."""
    suite_hash = suite.hash_for(preset)
    path = cache_dir / "suites" / suite.name / f"{suite_hash}.json"
    manifest = {
        "suite": suite.name, "suite_hash": suite_hash, "preset": preset,
        "generator_version": suite.versions.generator, "blender_version": suite.versions.blender,
        "clips": [{"id": clip.id, "key": key, "folder": str(folder), "tags": clip.tags}
                  for clip, key, folder in zip(suite.clips, keys, folders)],
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + f".tmp-{os.getpid()}")
    tmp.write_text(json.dumps(manifest, indent=1, default=str) + "\n")
    tmp.replace(path)
    return path
