"""Object detection behind one small interface, plus box identities across frames.

- `FileDetections`: boxes read from a per-frame JSON file (tests, the benchmark, offline
  detections made elsewhere). Format::

      {"width": 640, "height": 480,             # optional; checked against the video
       "frames": {"0": [{"label": "cup", "bbox": [x1, y1, x2, y2], "score": 0.9}], ...}}

  `frames` may also be a list (index = frame number). Frames not listed have no objects.
- `UltralyticsDetector`: a YOLO model, only when a weights file is given; ultralytics is
  imported when it is built, never at import time. Only ONNX weights are accepted: a
  `.pt` file is a pickle, and this project never unpickles (export it with
  `yolo export model=yolov8n.pt format=onnx` where you trust the file).
- `BoxTracker`: gives a box the id of the same-label box it overlaps most in the previous
  detections, so votes over the hold phase count the same object across frames.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol, Sequence

from dialog_agent.perception.video.geometry import Box


class DetectionsError(ValueError):
    """A detections file or detector that cannot be used; the message names file/frame/field."""


@dataclass(frozen=True)
class Detection:
    label: str
    bbox: Box
    confidence: float = 1.0
    id: int | None = None


class Detector(Protocol):
    """Finds the objects in one RGB frame (`frame_index` counts frames from 0)."""

    def __call__(self, rgb_frame: Any, frame_index: int) -> list[Detection]:
        ...


def _parse_box(value: Any, where: str) -> Box:
    if not isinstance(value, (list, tuple)) or len(value) != 4:
        raise DetectionsError(f"{where}: bbox must be [x1, y1, x2, y2], got {value!r}")
    try:
        x1, y1, x2, y2 = (float(v) for v in value)
    except (TypeError, ValueError):
        raise DetectionsError(f"{where}: bbox must hold 4 numbers, got {value!r}") from None
    if not (x1 <= x2 and y1 <= y2):
        raise DetectionsError(f"{where}: bbox needs x1 <= x2 and y1 <= y2, got {value!r}")
    return x1, y1, x2, y2


def _parse_detection(raw: Any, where: str) -> Detection:
    if not isinstance(raw, dict):
        raise DetectionsError(f"{where}: an object must be a mapping with label and bbox")
    label = raw.get("label")
    if not isinstance(label, str) or not label.strip():
        raise DetectionsError(f"{where}: missing or empty 'label'")
    score = raw.get("score", 1.0)
    if not isinstance(score, (int, float)) or not 0.0 <= float(score) <= 1.0:
        raise DetectionsError(f"{where}: 'score' must be a number in 0..1, got {score!r}")
    ident = raw.get("id")
    if ident is not None and not isinstance(ident, int):
        raise DetectionsError(f"{where}: 'id' must be an integer, got {ident!r}")
    return Detection(label.strip(), _parse_box(raw.get("bbox"), where), float(score), ident)


class FileDetections:
    """Per-frame boxes from a JSON file (see the module docstring for the format)."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        try:
            data = json.loads(self.path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise DetectionsError(f"detections file {self.path} does not exist") from None
        except (OSError, UnicodeDecodeError) as error:
            raise DetectionsError(f"detections file {self.path} cannot be read: {error}") from None
        except json.JSONDecodeError as error:
            raise DetectionsError(
                f"{self.path}:{error.lineno}: not valid JSON ({error.msg})"
            ) from None
        if not isinstance(data, dict) or "frames" not in data:
            raise DetectionsError(f"{self.path}: expected an object with a 'frames' field")
        self.width = data.get("width")
        self.height = data.get("height")
        for name in ("width", "height"):
            value = data.get(name)
            if value is not None and (not isinstance(value, int) or value <= 0):
                raise DetectionsError(f"{self.path}: '{name}' must be a positive integer")
        frames = data["frames"]
        if isinstance(frames, list):
            items = list(enumerate(frames))
        elif isinstance(frames, dict):
            items = []
            for key, value in frames.items():
                try:
                    items.append((int(key), value))
                except ValueError:
                    raise DetectionsError(
                        f"{self.path}: frame key {key!r} is not a frame number"
                    ) from None
        else:
            raise DetectionsError(f"{self.path}: 'frames' must be a list or a mapping")
        self.frames: dict[int, list[Detection]] = {}
        for index, objects in items:
            if index < 0:
                raise DetectionsError(f"{self.path}: frame {index} is negative")
            if not isinstance(objects, list):
                raise DetectionsError(f"{self.path}: frame {index} must list objects")
            self.frames[index] = [
                _parse_detection(raw, f"{self.path}: frame {index} object {i}")
                for i, raw in enumerate(objects)
            ]
        self.calls = 0

    @property
    def last_frame(self) -> int:
        return max(self.frames, default=-1)

    def check_video(self, frame_count: int | None, width: int, height: int) -> None:
        """Refuse a file made for another video: other size, frames past the end, boxes
        outside the image (a few pixels of slack for rounding)."""
        if self.width is not None and self.height is not None:
            if (self.width, self.height) != (width, height):
                raise DetectionsError(
                    f"{self.path} is for {self.width}x{self.height} frames, "
                    f"the video is {width}x{height}"
                )
        if frame_count is not None and frame_count > 0 and self.last_frame >= frame_count:
            raise DetectionsError(
                f"{self.path} lists frame {self.last_frame}, the video has only {frame_count} frames"
            )
        slack = 2.0
        for index, objects in self.frames.items():
            for i, det in enumerate(objects):
                x1, y1, x2, y2 = det.bbox
                if x1 < -slack or y1 < -slack or x2 > width + slack or y2 > height + slack:
                    raise DetectionsError(
                        f"{self.path}: frame {index} object {i} bbox {list(det.bbox)} lies outside "
                        f"the {width}x{height} video"
                    )

    def __call__(self, rgb_frame: Any, frame_index: int) -> list[Detection]:
        self.calls += 1
        return list(self.frames.get(frame_index, ()))


class UltralyticsDetector:
    """A YOLO detector from an ONNX weights file (ultralytics imported lazily)."""

    def __init__(self, weights: str | Path, min_confidence: float = 0.25) -> None:
        self.weights = Path(weights)
        if not self.weights.is_file():
            raise DetectionsError(f"weights file {self.weights} does not exist")
        if self.weights.suffix.lower() != ".onnx":
            raise DetectionsError(
                f"weights file {self.weights}: only .onnx weights are loaded (a .pt file is a "
                "pickle); export it with: yolo export model=FILE.pt format=onnx"
            )
        try:
            from ultralytics import YOLO
        except ImportError:
            raise DetectionsError(
                'ultralytics is not installed: pip install "dialog-agent[yolo]"'
            ) from None
        try:
            self.model = YOLO(str(self.weights), task="detect")
        except Exception as error:  # noqa: BLE001 - any loader failure is a bad weights file
            raise DetectionsError(f"weights file {self.weights} cannot be loaded: {error}") from None
        self.min_confidence = min_confidence
        self.calls = 0

    def __call__(self, rgb_frame: Any, frame_index: int) -> list[Detection]:
        self.calls += 1
        result = self.model(rgb_frame[..., ::-1], verbose=False)[0]  # ultralytics wants BGR
        names = result.names
        found = []
        for xyxy, cls, conf in zip(
            result.boxes.xyxy.tolist(), result.boxes.cls.tolist(), result.boxes.conf.tolist()
        ):
            if conf >= self.min_confidence:
                found.append(Detection(str(names[int(cls)]), tuple(xyxy), float(conf)))  # type: ignore[arg-type]
        return found


def iou(a: Box, b: Box) -> float:
    ix = max(0.0, min(a[2], b[2]) - max(a[0], b[0]))
    iy = max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    inter = ix * iy
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return inter / union if union > 0 else 0.0


class BoxTracker:
    """Stable ids for boxes across frames: same label and IoU >= `min_iou` with a box of
    the previous detections -> that box's id; otherwise a new id. Boxes that come with an
    id (from a file) keep it."""

    def __init__(self, min_iou: float = 0.3) -> None:
        self.min_iou = min_iou
        self._previous: list[Detection] = []
        self._next_id = 1

    def reset(self) -> None:
        self._previous = []

    def __call__(self, detections: Sequence[Detection]) -> list[Detection]:
        if all(d.id is not None for d in detections):
            self._previous = list(detections)
            return list(detections)
        free = list(self._previous)
        tracked = []
        for det in detections:
            ident = det.id
            if ident is None:
                best, best_iou = None, self.min_iou
                for prev in free:
                    if prev.label == det.label:
                        overlap = iou(prev.bbox, det.bbox)
                        if overlap >= best_iou:
                            best, best_iou = prev, overlap
                if best is not None:
                    free.remove(best)
                    ident = best.id
                else:
                    ident = self._next_id
                    self._next_id += 1
            self._next_id = max(self._next_id, (ident or 0) + 1)
            tracked.append(Detection(det.label, det.bbox, det.confidence, ident))
        self._previous = tracked
        return tracked
