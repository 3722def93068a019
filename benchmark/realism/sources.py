"""What the realism report reads: a rendered clip folder, a folder of images, one image, or a
video; each frame scaled to the common width, with its regions."""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from clipformat.yaml_loader import SpecError, load_yaml

from ..clip_truth import ClipError, checked_annotations
from . import regions as rg
from .regions_file import RegionsFile, load_regions

COMMON_WIDTH = 640
IMAGE_EXTS = {".jpg", ".jpeg", ".png", ".bmp", ".tif", ".tiff", ".webp"}


class SourceError(ValueError):
    """A source that cannot be read: names the path at fault."""


def to_common(image: np.ndarray, interpolation=cv2.INTER_AREA) -> tuple[np.ndarray, float]:
    """`image` resized to COMMON_WIDTH px wide (height rounded), and the scale factor."""
    height, width = image.shape[:2]
    scale = COMMON_WIDTH / width
    if width == COMMON_WIDTH:
        return image, 1.0
    size = (COMMON_WIDTH, max(1, round(height * scale)))
    return cv2.resize(image, size, interpolation=interpolation), scale


class Source:
    kind = "?"
    consecutive = False  # frame i + 1 follows frame i in time (temporal noise is measured)

    def __init__(self, path: Path, regions_file: RegionsFile | None):
        self.path, self.regions_file = path, regions_file
        self.name = path.name
        self.frame_names: list = []
        self.notes: list = []

    def setup(self) -> None:
        if self.regions_file is not None:
            self.regions_file.resolve(self.frame_names, str(self.path))

    @property
    def num_frames(self) -> int:
        return len(self.frame_names)

    def candidates(self) -> list:
        """Frames that may be sampled: those the regions file lists under `frames:`, if any."""
        if self.regions_file is not None and self.regions_file.by_index:
            return sorted(self.regions_file.by_index)
        return list(range(self.num_frames))

    def sample(self, count: int) -> list:
        frames = self.candidates()
        if count >= len(frames):
            return frames
        picks = np.round(np.linspace(0, len(frames) - 1, count)).astype(int)
        return [frames[i] for i in sorted(set(picks.tolist()))]

    def read(self, index: int) -> np.ndarray:
        raise NotImplementedError

    def file_named(self, index: int, bgr: np.ndarray, native_shape: tuple) -> tuple[dict, list]:
        if self.regions_file is None:
            return {}, []
        size = self.regions_file.image_size or (native_shape[1], native_shape[0])
        scale = (bgr.shape[1] / size[0], bgr.shape[0] / size[1])
        return rg.file_regions(self.regions_file.for_frame(index), bgr, scale)

    def regions(self, index: int, bgr: np.ndarray, native_shape: tuple) -> rg.FrameRegions:
        """Real footage: named regions from the file; open ground is everything else."""
        named, people = self.file_named(index, bgr, native_shape)
        return rg.compose(bgr.shape[:2], named, np.ones(bgr.shape[:2], bool), people)


class ImageSource(Source):
    kind = "images"

    def __init__(self, path: Path, regions_file):
        super().__init__(path, regions_file)
        if path.is_dir():
            self.files = sorted(p for p in path.iterdir() if p.suffix.lower() in IMAGE_EXTS and p.is_file())
            if not self.files:
                raise SourceError(f"{path}: holds no images ({', '.join(sorted(IMAGE_EXTS))}) "
                                  "and is not a clip folder (no annotations.json)")
        else:
            self.files, self.kind = [path], "image"
        self.frame_names = [p.name for p in self.files]

    def read(self, index: int) -> np.ndarray:
        image = cv2.imread(str(self.files[index]), cv2.IMREAD_COLOR)
        if image is None:
            raise SourceError(f"{self.files[index]}: OpenCV cannot read this image")
        return image


class VideoSource(Source):
    kind = "video"
    consecutive = True

    def __init__(self, path: Path, regions_file):
        super().__init__(path, regions_file)
        capture = cv2.VideoCapture(str(path))
        if not capture.isOpened():
            raise SourceError(f"{path}: neither an image, a folder nor a video OpenCV can open")
        count = 0
        while capture.grab():  # count by decoding: CAP_PROP_FRAME_COUNT is only a hint
            count += 1
        capture.release()
        if count == 0:
            raise SourceError(f"{path}: the video has no frames OpenCV can decode")
        self.frame_names = [str(i) for i in range(count)]
        self._capture, self._next = None, 0

    def read(self, index: int) -> np.ndarray:
        if self._capture is None or index < self._next:
            self._capture, self._next = cv2.VideoCapture(str(self.path)), 0
        while self._next < index:
            self._capture.grab()
            self._next += 1
        ok, image = self._capture.read()
        self._next += 1
        if not ok:
            raise SourceError(f"{self.path}: cannot decode frame {index}")
        return image


class ClipSource(Source):
    """A rendered clip (docs/dataset-format.md): regions from the instance ids in exr/."""
    kind = "clip"
    consecutive = True

    def __init__(self, path: Path, regions_file):
        super().__init__(path, regions_file)
        self.ann = checked_annotations(path)
        self.name = str(self.ann.get("clip_id") or path.name)
        self.records = self.ann.get("frames") or []
        if not self.records:
            raise ClipError(f"{ann_path}: key 'frames': no frames")
        self.frame_names = [f"{r['index']:06d}" for r in self.records]
        self.bases = (self.ann.get("world") or {}).get("instance_ids") or {}
        self.id_channel = (self.ann.get("exr_layers") or {}).get("instance_id", "IndexOB.V")
        self.meta = {m.get("id"): m for m in self.ann.get("persons_meta") or []}
        self.has_exr = (path / "exr").is_dir()
        if not self.has_exr:
            self.notes.append("no exr/: regions from the boxes only (open ground = all but people and shadows)")
        self.sun = self._sun()

    def _sun(self):
        spec_path = self.path / "scene.resolved.yaml"
        if not spec_path.is_file():
            self.notes.append("no scene.resolved.yaml: no sun, no shadow region")
            return None
        try:
            spec = load_yaml(spec_path).data
        except SpecError as exc:
            raise ClipError(str(exc)) from None
        light = (spec.get("light") if isinstance(spec, dict) else None) or {}
        el, az = light.get("sun_elevation_deg"), light.get("sun_azimuth_deg")
        if el is None or az is None:
            self.notes.append(f"{spec_path.name} names no sun elevation/azimuth: no shadow region")
            return None
        return rg.sun_direction(float(el), float(az))

    def read(self, index: int) -> np.ndarray:
        png = self.path / "frames" / f"{self.frame_names[index]}.png"
        image = cv2.imread(str(png), cv2.IMREAD_COLOR)
        if image is None:
            raise ClipError(f"{png}: missing or unreadable")
        return image

    def regions(self, index: int, bgr: np.ndarray, native_shape: tuple) -> rg.FrameRegions:
        ids = None
        if self.has_exr:
            exr = self.path / "exr" / f"{self.frame_names[index]}.exr"
            try:
                native = rg.read_instance_ids(exr, self.id_channel)
            except (OSError, RuntimeError, KeyError) as exc:
                raise ClipError(f"{exr}: cannot read instance ids ({exc})") from None
            ids = cv2.resize(native.astype(np.float32), (bgr.shape[1], bgr.shape[0]),
                             interpolation=cv2.INTER_NEAREST).astype(np.int64)
        record = self.records[index]
        named, people = self.file_named(index, bgr, native_shape)
        return rg.clip_regions(ids, self.bases, record.get("persons") or [], self.meta, record["camera"],
                               self.sun, bgr.shape[1] / native_shape[1], bgr.shape[:2], named, people)


def open_source(path: str | Path, regions_path: str | Path | None = None) -> Source:
    """The source at `path` (a clip folder, an image folder, an image or a video), with the
    regions file at `regions_path` if given; raises SourceError, ClipError or SpecError."""
    path = Path(path)
    if not path.exists():
        raise SourceError(f"{path}: no such file or folder")
    regions_file = load_regions(regions_path) if regions_path is not None else None
    if path.is_dir() and (path / "annotations.json").exists():
        source = ClipSource(path, regions_file)
    elif path.is_dir() or path.suffix.lower() in IMAGE_EXTS:
        source = ImageSource(path, regions_file)
    else:
        source = VideoSource(path, regions_file)
    source.setup()
    if regions_file is None and source.kind != "clip":
        source.notes.append("no regions file: the whole frame is open ground")
    return source
