"""Run adapters over clips, score each clip, write per-clip results (one process per clip).

A failure of one adapter on one clip (crash, timeout, malformed output) is recorded in
that clip's result with its reason and scored as "error"; the run goes on. An adapter
whose `prepare` fails gets an error on every clip, and the other adapters still run.
"""
from __future__ import annotations

import hashlib
import sys
import threading
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from detector_adapters.base import Adapter

from .results import RESULT_SCHEMA, atomic_write_json, clip_result_path, write_detections
from .runner import NOT_STARTED, LiveProcesses, RunRecord, run_clip
from .scoring import error_score, score_clip
from .truth import ClipTruth, check_complete, load_clip

PREPARE_FAILED = "prepare_failed"


@dataclass(frozen=True)
class SuiteInfo:
    name: str
    hash: str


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
        "adapter": adapter.name, "adapter_version": str(adapter.version),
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


def run_adapters(clip_dirs: list[Path], adapters: list[Adapter], out_dir: Path, suite: SuiteInfo,
                 timeout_s: float | None = None, jobs: int = 1) -> list[dict]:
    """Run every adapter on every clip; returns (and writes) the per-clip results."""
    truths = [load_clip(path) for path in clip_dirs]
    results = []
    live, interrupted = LiveProcesses(), threading.Event()
    for adapter in adapters:
        failure = _prepare(adapter)

        def one(truth: ClipTruth, adapter=adapter, failure=failure) -> dict | None:
            if failure:
                record = RunRecord(PREPARE_FAILED, failure, None, 0.0, 0, "")
            else:
                record = run_clip(adapter, truth.path / "frames", truth.fps, truth.num_frames, timeout_s, live)
            if interrupted.is_set():  # killed by the interrupt, not by its own fault: write nothing
                return None
            if record.status != NOT_STARTED and record.raw_output:
                write_detections(out_dir, adapter.name, truth.clip_id, record.raw_output)
            result = clip_result(suite, truth, adapter, record)
            atomic_write_json(clip_result_path(out_dir, adapter.name, truth.clip_id), result)
            status = record.status if record.ok else f"{record.status}: {record.reason}"
            label = f"{adapter.name} (upper bound)" if adapter.uses_ground_truth else adapter.name
            _log(f"  {label:<30} {truth.clip_id:<28} {result['score']['outcome']:<16} {status}")
            return result

        pool = ThreadPoolExecutor(max_workers=max(1, jobs))
        try:
            results += list(pool.map(one, truths))
        except BaseException:
            interrupted.set()
            live.kill_all()
            raise
        finally:
            pool.shutdown(wait=True)
    return results


def describe_failures(results: list[dict]) -> list[str]:
    return [f"{r['adapter']} on {r['clip_id']}: {r['status']}: {r['reason']}" for r in results if r["status"] != "ok"]
