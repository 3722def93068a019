"""Executors: render a list of clip jobs, one clip per task, a fresh process per clip.

- ``local`` (default): a process pool on this machine: at most ``workers`` processes,
  each started for one clip and ended after it, and the renderer itself starts a fresh
  Blender process per clip, so no Blender state survives from one clip to the next.
- ``ray``: one Ray task per clip on a cluster (``ray_address``) or on a local Ray
  instance; each task runs in a Ray worker that exits after it (``max_calls=1``). When the
  cluster's nodes see the driver's cache folder (a shared file system, or the local
  instance) clips are written there directly; otherwise each task sends its finished clip
  folder back as a tar archive and the driver installs it into the cache.

Every job renders into ``<cache>/<key>`` through the renderer's own ``<key>.partial``
folder, under a per-key file lock, so a clip that is complete is never rendered twice and
a half-written clip is never taken for a whole one (docs/dataset-format.md). Progress is
two tqdm bars: clips, and frames (counted from the PNGs in the ``.partial`` folders).
"""
from __future__ import annotations

import importlib
import io
import os
import resource
import shutil
import signal
import tarfile
import tempfile
import threading
import time
import traceback
import uuid
from contextlib import contextmanager
from dataclasses import dataclass
from multiprocessing import get_context
from multiprocessing.connection import wait as connection_wait
from pathlib import Path
from typing import Callable, Iterable

from tqdm import tqdm

from clipformat.check import is_complete
from clipformat.writer import partial_dir
from generator.clip import out_lock

DEFAULT_RENDERER = "generator.api:render_scene"
EXECUTORS = ("local", "ray")
POLL_SECONDS = 0.5


@dataclass(frozen=True)
class RenderJob:
    """One clip to render into `out_dir` (= <cache>/<key>) with the generator's render_scene."""

    key: str
    clip_id: str
    scene: str
    overrides: dict
    out_dir: str
    preset: str | None
    expected_frames: int | None
    renderer: str = DEFAULT_RENDERER


@dataclass
class RenderResult:
    key: str
    clip_id: str
    ok: bool
    rendered: bool  # False when the clip was already complete (another run finished it)
    seconds: float
    peak_rss_mb: float  # peak resident memory of the largest process that rendered the clip
    error: str = ""
    archive: bytes | None = None  # the clip folder as tar, when rendered off the driver's disk


def key_lock(out_dir: Path):
    """An exclusive lock on <out_dir>.lock: one renderer per clip key at a time. It is the
    generator's own lock on a clip folder being written, which the renderer takes again."""
    return out_lock(out_dir, wait=True)


def load_renderer(spec: str) -> Callable:
    module_name, _, attribute = spec.partition(":")
    return getattr(importlib.import_module(module_name), attribute)


def missing_prerequisites(renderer: str) -> list[str]:
    """What the renderer lacks before any clip can start, each problem in one line naming the
    file and how to get it; the Blender renderer needs the MakeHuman assets in the cache."""
    if renderer != DEFAULT_RENDERER:
        return []
    from generator.assets import cache_dir, mpfb2_dir
    marker = mpfb2_dir() / ".complete"
    if marker.is_file():
        return []
    return [f"the MakeHuman assets are not in the cache ({cache_dir()}): {marker} is missing; fetch them "
            f"with `python -m generator.assets fetch` (make setup does)"]


def one_line(detail: str) -> str:
    """A failure's first line and, when it goes on (a worker's traceback), its last line: the
    exception. The whole text stays in the clip's render.log."""
    lines = [line.strip() for line in detail.splitlines() if line.strip()]
    if len(lines) <= 1:
        return detail.strip()
    return f"{lines[0]}; last line: {lines[-1]}"


def render_job(job: RenderJob) -> RenderResult:
    """Render one clip into job.out_dir unless it is already complete. Runs in a worker process."""
    start = time.monotonic()
    out_dir = Path(job.out_dir)
    try:
        with key_lock(out_dir):
            if is_complete(out_dir):
                return RenderResult(job.key, job.clip_id, True, False, time.monotonic() - start, 0.0)
            _remove_leftovers(out_dir)
            render = load_renderer(job.renderer)
            written = Path(render(job.scene, out_dir, preset=job.preset, overrides=job.overrides or None))
            if written.resolve() != out_dir.resolve() or not is_complete(out_dir):
                raise RuntimeError(f"the renderer returned {written} without a complete clip at {out_dir}")
    except Exception as exc:  # one clip's failure is reported, never the run's end
        detail = one_line("".join(traceback.format_exception_only(type(exc), exc)))
        return RenderResult(job.key, job.clip_id, False, True, time.monotonic() - start, peak_rss_mb(), detail)
    return RenderResult(job.key, job.clip_id, True, True, time.monotonic() - start, peak_rss_mb())


def _remove_leftovers(out_dir: Path) -> None:
    """A clip folder without COMPLETE is never used: remove it. An interrupted render's
    <key>.partial stays: the renderer resumes it when it was started for the same spec.
    A symlink or a file in the clip's place is removed itself, never what a link points to."""
    if out_dir.is_symlink() or out_dir.is_file():
        out_dir.unlink()
    elif out_dir.exists():
        shutil.rmtree(out_dir)


def peak_rss_mb() -> float:
    """Peak RSS of this process and of its largest finished child (the Blender worker), in MB."""
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    children = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return max(own, children) / 1024.0


class Progress:
    """Two bars, clips and frames; frames are counted from the jobs' .partial folders."""

    def __init__(self, jobs: list[RenderJob], enabled: bool):
        self.jobs = {job.key: job for job in jobs}
        self.pending = set(self.jobs)
        total_frames = sum(job.expected_frames or 0 for job in jobs) or None
        self.clips = tqdm(total=len(jobs), desc="clips", unit="clip", disable=not enabled, position=0)
        self.frames = tqdm(total=total_frames, desc="frames", unit="frame", disable=not enabled, position=1)
        self.counted: dict[str, int] = {}

    def poll(self) -> None:
        for key in self.pending:
            frames = partial_dir(Path(self.jobs[key].out_dir)) / "frames"
            if frames.is_dir():
                self._set(key, sum(1 for name in os.listdir(frames) if name.endswith(".png")))

    def set_frames(self, key: str, count: int) -> None:
        if key in self.pending:
            self._set(key, count)

    def _set(self, key: str, count: int) -> None:
        previous = self.counted.get(key, 0)
        if count > previous:
            self.counted[key] = count
            self.frames.update(count - previous)

    def finish(self, result: RenderResult) -> None:
        self.pending.discard(result.key)
        job = self.jobs[result.key]
        if result.ok and job.expected_frames:
            self._set(result.key, job.expected_frames)
        self.clips.update(1)
        if not result.ok:
            self.clips.write(f"clip {result.clip_id}: render failed: {result.error}")

    def close(self) -> None:
        self.frames.close()
        self.clips.close()


def run_jobs(jobs: list[RenderJob], executor: str = "local", workers: int = 1,
             ray_address: str | None = None, progress: bool = True) -> list[RenderResult]:
    """Render every job; returns one result per job (in completion order)."""
    if executor not in EXECUTORS:
        raise ValueError(f"unknown executor '{executor}' (known: {', '.join(EXECUTORS)})")
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    if not jobs:
        return []
    bars = Progress(jobs, progress)
    try:
        with sigterm_as_interrupt():
            if executor == "local":
                return list(_run_local(jobs, workers, bars))
            return list(_run_ray(jobs, workers, ray_address, bars))
    finally:
        bars.close()


@contextmanager
def sigterm_as_interrupt():
    """While rendering, SIGTERM stops the run like Ctrl-C (workers stopped, nothing left running)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, interrupt)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _run_local(jobs: list[RenderJob], workers: int, bars: Progress) -> Iterable[RenderResult]:
    """At most `workers` clips at once, each in a new process that renders one clip and exits."""
    context = get_context("spawn")
    queued = list(jobs)
    running: dict = {}  # receiving end of the result pipe -> (process, job)
    try:
        while queued or running:
            while queued and len(running) < workers:
                job = queued.pop(0)
                receiver, sender = context.Pipe(duplex=False)
                process = context.Process(target=_render_into_pipe, args=(job, sender), name=f"render-{job.clip_id}")
                process.start()
                sender.close()
                running[receiver] = (process, job)
            for receiver in connection_wait(list(running), timeout=POLL_SECONDS):
                process, job = running.pop(receiver)
                result = _receive(receiver, process, job)
                bars.finish(result)
                yield result
            bars.poll()
    except BaseException:
        _interrupt([process for process, _ in running.values()])
        raise


def _render_into_pipe(job: RenderJob, sender) -> None:
    """Body of a local worker process: one clip, its result sent back through the pipe."""
    # A run started with SIGINT ignored (a background job of a shell, nohup) passes that on to
    # its workers; _interrupt's SIGINT must still stop this one and its Blender process.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        sender.send(render_job(job))
    except KeyboardInterrupt:  # the run was interrupted; the renderer has stopped Blender
        pass
    finally:
        sender.close()


def _receive(receiver, process, job: RenderJob) -> RenderResult:
    try:
        result = receiver.recv()
    except EOFError:  # the worker died before sending a result (killed, out of memory)
        process.join()
        result = RenderResult(job.key, job.clip_id, False, True, 0.0, 0.0,
                              f"worker process ended without a result (exit code {process.exitcode})")
    receiver.close()
    process.join()
    return result


def _interrupt(processes: list) -> None:
    """Stop an interrupted run: interrupt the running clips (each worker's KeyboardInterrupt
    stops its Blender process; the .partial stays, to resume); queued clips never start."""
    for process in processes:
        if process.is_alive():
            os.kill(process.pid, signal.SIGINT)
    for process in processes:
        process.join(timeout=30)
        if process.is_alive():
            process.kill()
            process.join()


# --- Ray -------------------------------------------------------------------------------

PROBE_NAME = ".shared-probe-{}"


def _ray_render(job: RenderJob, probe: str, progress_actor) -> RenderResult:
    """Body of the Ray task: render into the shared cache if this node sees it, else into a
    temporary folder whose contents travel back as a tar archive."""
    if Path(probe).is_file():
        return _with_frame_reports(job, progress_actor, render_job)
    with tempfile.TemporaryDirectory(prefix="wavebench-ray-") as tmp:
        local_job = RenderJob(**{**job.__dict__, "out_dir": str(Path(tmp) / Path(job.out_dir).name)})
        result = _with_frame_reports(local_job, progress_actor, render_job)
        if result.ok:
            result.archive = _tar_folder(Path(local_job.out_dir))
        result.key = job.key
        return result


def _with_frame_reports(job: RenderJob, progress_actor, body: Callable) -> RenderResult:
    stop = threading.Event()

    def report() -> None:
        frames = partial_dir(Path(job.out_dir)) / "frames"
        while not stop.wait(POLL_SECONDS):
            if frames.is_dir():
                progress_actor.set_frames.remote(job.key, sum(1 for n in os.listdir(frames) if n.endswith(".png")))

    reporter = threading.Thread(target=report, daemon=True)
    reporter.start()
    try:
        return body(job)
    finally:
        stop.set()
        reporter.join()


def _tar_folder(folder: Path) -> bytes:
    buffer = io.BytesIO()
    with tarfile.open(fileobj=buffer, mode="w") as tar:
        tar.add(folder, arcname=folder.name)
    return buffer.getvalue()


def install_archive(archive: bytes, out_dir: Path) -> None:
    """Unpack a clip archive next to out_dir and rename it into place (atomic on one disk)."""
    staging = out_dir.with_name(f"{out_dir.name}.partial-{uuid.uuid4().hex[:8]}")
    staging.mkdir(parents=True)
    try:
        with tarfile.open(fileobj=io.BytesIO(archive), mode="r") as tar:
            tar.extractall(staging, filter="data")
        unpacked = staging / out_dir.name
        if not is_complete(unpacked):
            raise RuntimeError(f"the archive for {out_dir.name} holds no complete clip")
        with key_lock(out_dir):
            if not is_complete(out_dir):
                _remove_leftovers(out_dir)
                unpacked.rename(out_dir)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def _run_ray(jobs: list[RenderJob], workers: int, ray_address: str | None,
             bars: Progress) -> Iterable[RenderResult]:
    import ray

    started_here = not ray.is_initialized()
    if started_here:
        if ray_address:
            ray.init(address=ray_address, include_dashboard=False, log_to_driver=False)
        else:
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
    cache_root = Path(jobs[0].out_dir).parent
    cache_root.mkdir(parents=True, exist_ok=True)
    probe = cache_root / PROBE_NAME.format(uuid.uuid4().hex)
    probe.write_text("wavebench: a Ray task that sees this file shares the driver's cache folder\n")
    try:
        progress_actor = ray.remote(num_cpus=0)(_FrameCounts).remote()
        task = ray.remote(num_cpus=1, max_calls=1, max_retries=0)(_ray_render)
        refs = {task.remote(job, str(probe), progress_actor): job for job in jobs}
        pending = list(refs)
        while pending:
            done, pending = ray.wait(pending, num_returns=1, timeout=POLL_SECONDS)
            for key, count in ray.get(progress_actor.snapshot.remote()).items():
                bars.set_frames(key, count)
            for ref in done:
                result = _ray_result(ray, ref, refs[ref])
                bars.finish(result)
                yield result
    finally:
        probe.unlink(missing_ok=True)
        if started_here:
            ray.shutdown()


def _ray_result(ray, ref, job: RenderJob) -> RenderResult:
    try:
        result = ray.get(ref)
    except Exception as exc:  # the task's worker died
        return RenderResult(job.key, job.clip_id, False, True, 0.0, 0.0, f"ray task failed: {exc}")
    if result.ok and result.archive is not None:
        try:
            install_archive(result.archive, Path(job.out_dir))
        except Exception as exc:
            result.ok, result.error = False, f"could not install the clip sent back by ray: {exc}"
        result.archive = None
    return result


class _FrameCounts:
    """A Ray actor that collects per-clip frame counts from the tasks for the driver's bar."""

    def __init__(self):
        self.counts: dict[str, int] = {}

    def set_frames(self, key: str, count: int) -> None:
        self.counts[key] = max(count, self.counts.get(key, 0))

    def snapshot(self) -> dict[str, int]:
        return dict(self.counts)
