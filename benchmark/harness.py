"""Run adapters over clips, score each clip, write per-clip results (one process per clip).

Before any adapter starts, every clip is checked (benchmark/clipcheck.py: COMPLETE,
annotations.json, frame count, recorded checksums) and clip ids must be distinct; a
problem is a ClipError naming the clip and why, and nothing is run. Each adapter run gets
a private checked copy of the frames (benchmark/sandbox.py) and its own temporary working
directory; a clip file that changed since the check is an error for that run
(`clip_changed`), never scored.

A failure of one adapter on one clip (crash, timeout, malformed output) is recorded in
that clip's result with its reason and scored as "error"; the run goes on. An adapter
whose `prepare` fails gets an error on every clip, and the other adapters still run.
SIGTERM stops the run like Ctrl-C: the running adapters are killed, nothing is written
for them.
"""
from __future__ import annotations

import gc
import hashlib
import sys
import threading
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from detector_adapters.base import PROTOCOL_VERSION, Adapter

from clipformat.check import checked_clip, compute_sums, paused_gc
from suites.executors import sigterm_as_interrupt
from .results import RESULT_SCHEMA, write_result
from .runner import NOT_STARTED, LiveProcesses, RunRecord, run_clip
from .sandbox import ClipChanged, private_view
from .scoring import error_score, score_clip
from .clip_truth import ClipError, ClipTruth, check_complete, truth_from_annotations

PREPARE_FAILED = "prepare_failed"
CLIP_CHANGED = "clip_changed"


@dataclass(frozen=True)
class SuiteInfo:
    name: str
    hash: str
    clip_ids: tuple[str, ...] = ()  # every clip of the suite (a run of a part scores fewer); () : unknown


def hash_of_clips(clip_dirs: list[Path]) -> str:
    """A suite hash for a bare folder of clips: clip names and their annotations' sha256."""
    digest = hashlib.sha256()
    for clip in sorted(clip_dirs, key=lambda p: p.name):
        complete = check_complete(clip)
        digest.update(f"{clip.name}\0{complete.get('annotations_sha256', '')}\n".encode())
    return digest.hexdigest()[:16]


def _runtime(truth: ClipTruth, record: RunRecord) -> dict:
    reported = [ms for ms in (record.detections.total_ms if record.detections else []) if ms is not None]
    stages = record.detections.stage_ms if record.detections else {}
    return {
        "wall_s": round(record.wall_s, 4),
        "ms_total_reported": round(sum(reported), 3), "frames_reported": len(reported),
        "stages_ms": {stage: [round(total, 3), count] for stage, (total, count) in sorted(stages.items())},
    }


def clip_result(suite: SuiteInfo, truth: ClipTruth, adapter: Adapter, record: RunRecord) -> dict:
    """The JSON-ready result of one adapter on one clip, stamped with every version."""
    score = score_clip(truth, record.detections) if record.ok else error_score(truth)
    return {
        "schema": RESULT_SCHEMA,
        "suite": suite.name, "suite_hash": suite.hash,
        "clip_id": truth.clip_id, "clip_dir": truth.path.name,
        "conditions": truth.conditions, "actions": sorted(truth.actions),
        "num_frames": truth.num_frames, "fps": truth.fps,
        "generator_version": truth.generator_version, "blender_version": truth.blender_version,
        "adapter": adapter.name, "adapter_version": str(adapter.version), "protocol": PROTOCOL_VERSION,
        "upper_bound": bool(adapter.uses_ground_truth),
        "status": record.status, "reason": record.reason,
        "warnings": record.detections.warnings if record.detections else {},
        "stderr_tail": record.stderr_tail if not record.ok else "",
        "runtime": _runtime(truth, record),
        "score": score,
    }


def _prepare(adapter: Adapter) -> str | None:
    try:
        adapter.prepare()
    except Exception as exc:  # any failure to get ready is reported per clip, not raised
        return f"prepare failed: {type(exc).__name__}: {exc}"
    return None


def _log(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def load_clips(clip_dirs: list[Path]) -> list[tuple[ClipTruth, dict]]:
    """(truth, checksums) of every clip, checked; raises ClipError naming the clip and why.
    The cycle collector is paused throughout (clipcheck.paused_gc): parsed annotations and
    truth hold no cycles, and each clip's annotations are freed by reference counting. The
    objects alive at the end (the truth) are then frozen out of the collector's walks: while
    adapter output is parsed, each full collection would walk millions of them again."""
    loaded = []
    first_folder: dict[str, Path] = {}
    with paused_gc():
        for folder in map(Path, clip_dirs):
            check = checked_clip(folder)
            if check.problem:
                raise ClipError(f"clip folder {folder}: {check.problem}")
            truth = truth_from_annotations(check.annotations, folder)
            if truth.clip_id in first_folder:
                raise ClipError(f"clip id '{truth.clip_id}' is used by two clip folders: "
                                f"{first_folder[truth.clip_id]} and {folder}")
            first_folder[truth.clip_id] = folder
            loaded.append((truth, check.sums if check.sums is not None else compute_sums(folder)))
    gc.freeze()  # the truth lives as long as the run: later collections need not walk its objects
    return loaded


def _run_in_view(adapter: Adapter, truth: ClipTruth, sums: dict, timeout_s, live) -> RunRecord:
    """One adapter on a private checked copy of one clip's frames."""
    try:
        with private_view(truth.path, sums, with_truth=adapter.uses_ground_truth) as frames:
            return run_clip(adapter, frames, truth.fps, truth.num_frames, timeout_s, live)
    except ClipChanged as exc:
        return RunRecord(CLIP_CHANGED, f"clip {truth.clip_id}: {exc}", None, 0.0, 0, "")


def run_adapters(clip_dirs: list[Path], adapters: list[Adapter], out_dir: Path, suite: SuiteInfo,
                 timeout_s: float | None = None, jobs: int = 1) -> list[dict]:
    """Run every adapter on every clip; returns (and writes) the per-clip results."""
    clips = load_clips(clip_dirs)
    results = []
    live, interrupted = LiveProcesses(), threading.Event()
    with sigterm_as_interrupt():
        for adapter in adapters:
            failure = _prepare(adapter)

            def one(clip: tuple, adapter=adapter, failure=failure) -> dict | None:
                truth, sums = clip
                if failure:
                    record = RunRecord(PREPARE_FAILED, failure, None, 0.0, 0, "")
                else:
                    record = _run_in_view(adapter, truth, sums, timeout_s, live)
                if interrupted.is_set():  # killed by the interrupt, not by its own fault: write nothing
                    return None
                result = clip_result(suite, truth, adapter, record)
                write_result(out_dir, result, record.raw_output if record.status != NOT_STARTED else None)
                status = record.status if record.ok else f"{record.status}: {record.reason}"
                label = f"{adapter.name} (upper bound)" if adapter.uses_ground_truth else adapter.name
                _log(f"  {label:<30} {truth.clip_id:<28} {result['score']['outcome']:<16} {status}")
                return result

            pool = ThreadPoolExecutor(max_workers=max(1, jobs))
            try:
                results += list(pool.map(one, clips))
            except BaseException:
                interrupted.set()
                live.kill_all()
                raise
            finally:
                pool.shutdown(wait=True)
    return results


def describe_failures(results: list[dict]) -> list[str]:
    return [f"{r['adapter']} on {r['clip_id']}: {r['status']}: {r['reason']}" for r in results if r["status"] != "ok"]
