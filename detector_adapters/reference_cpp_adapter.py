"""Adapters for the reference C++ detector (docs/reference-detector.md).

The binary `build/reference_cpp/wavebench-refdet` is built by scripts/setup.sh; `prepare`
builds it there with CMake when it is missing. Each adapter is one preset plus, for the
ablations, one switch; the binary speaks docs/adapter-protocol.md itself.
"""
from __future__ import annotations

import subprocess
from pathlib import Path

from .base import Adapter

REPO = Path(__file__).resolve().parents[1]
SOURCE_DIR = REPO / "detector_adapters" / "reference_cpp"
BUILD_DIR = REPO / "build" / "reference_cpp"
BINARY = BUILD_DIR / "wavebench-refdet"
UNIT_TESTS = BUILD_DIR / "wavebench-refdet-unit-tests"


class BuildError(RuntimeError):
    """CMake could not configure or build the reference detector."""


def build(force: bool = False) -> Path:
    """Configure and build the C++ detector in build/reference_cpp; returns the binary path.

    Without `force`, does nothing when the binary exists; with it, an incremental build
    (configuring first only when the build folder has not been configured).
    """
    if BINARY.exists() and not force:
        return BINARY
    configure = ["cmake", "-S", str(SOURCE_DIR), "-B", str(BUILD_DIR), "-DCMAKE_BUILD_TYPE=Release"]
    compile_ = ["cmake", "--build", str(BUILD_DIR), "-j", "2"]
    steps = (compile_,) if (BUILD_DIR / "CMakeCache.txt").exists() else (configure, compile_)
    for argv in steps:
        try:
            done = subprocess.run(argv, capture_output=True, text=True)
        except FileNotFoundError as exc:
            raise BuildError(f"cannot run {argv[0]!r} ({exc}); run scripts/setup.sh first") from None
        if done.returncode != 0:
            tail = "\n".join((done.stdout + done.stderr).splitlines()[-30:])
            raise BuildError(f"{' '.join(argv)} failed (exit {done.returncode}):\n{tail}")
    if not BINARY.exists():
        raise BuildError(f"the build finished but {BINARY} is missing")
    return BINARY


class _ReferenceCpp(Adapter):
    """One preset of the C++ detector; subclasses set `preset` and `settings`."""

    version = "1"
    preset = "paper"
    settings: tuple[str, ...] = ()  # extra "key=value" overrides

    def prepare(self) -> None:
        build()

    def command(self, frames_dir: Path, fps: float) -> list[str]:
        argv = [str(BINARY), "--frames", str(frames_dir), "--fps", repr(float(fps)), "--preset", self.preset]
        for setting in self.settings:
            argv += ["--set", setting]
        return argv


class ReferenceCppPaper(_ReferenceCpp):
    name = "reference_cpp_paper"
    description = "the paper's pipeline as written (Sec. III), C++ on OpenCV 4.6"


class ReferenceCppOriginal(_ReferenceCpp):
    name = "reference_cpp_original"
    preset = "original"
    description = "the pipeline with the authors' library's behaviour (dt = 1/fps)"


class ReferenceCppNoEgomotion(_ReferenceCpp):
    name = "reference_cpp_no_egomotion"
    settings = ("ego_motion=false",)
    description = "paper pipeline, ablation: no ego-motion cancellation (T = identity)"


class ReferenceCppNoStationarity(_ReferenceCpp):
    name = "reference_cpp_no_stationarity"
    settings = ("stationarity_test=false",)
    description = "paper pipeline, ablation: no stationarity test (every track stationary)"
