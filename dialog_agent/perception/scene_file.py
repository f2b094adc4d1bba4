"""A scene from a JSON file: the objects on the table and which ones the user points at.

The scene file is the contract between the demo scenes, the chat and the stories:

    {"image": "kitchen_table.png",              # optional, relative to the scene file
     "objects": [{"id": 1, "label": "apple", "bbox": [x1, y1, x2, y2],
                  "attributes": {"colour": "red"}, "score": 0.9}],   # the last two optional
     "pointing": true,                          # optional, default: len(pointed) > 0
     "pointed": [2, 3]}                         # ids pointed at, in cache order

Why so strict: a typo in a hand-written scene ("lable", a 3-number box, a pointed id that
does not exist) would otherwise show up much later as a puzzling dialog. Every error names
the file, the field and what was expected, in one line.
"""
from __future__ import annotations

import json
import math
from collections import deque
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Iterable, Sequence

from dialog_agent.cache import CacheEntry
from dialog_agent.labels import COCO_LABELS
from dialog_agent.perception.base import PointingUpdate

TOP_LEVEL_FIELDS = ("image", "objects", "pointing", "pointed", "name", "description",
                    "width", "height")
OBJECT_FIELDS = ("id", "label", "bbox", "attributes", "score")


class SceneFileError(ValueError):
    """A scene file that cannot be used; the message is one line: `FILE: FIELD: expected ...`."""


@dataclass(frozen=True)
class Scene:
    """A validated scene: objects as cache entries (image = absolute image path)."""

    path: Path
    image: Path | None
    objects: tuple[CacheEntry, ...]
    pointing: bool
    pointed: tuple[int, ...]
    name: str = ""
    extra: dict[str, Any] = field(default_factory=dict)

    def object(self, object_id: int) -> CacheEntry:
        for entry in self.objects:
            if entry.id == object_id:
                return entry
        raise KeyError(object_id)

    @property
    def ids(self) -> tuple[int, ...]:
        return tuple(entry.id for entry in self.objects)

    def candidates(self, ids: Iterable[int]) -> tuple[CacheEntry, ...]:
        """The entries for `ids`, in that order; ValueError naming the unknown ids."""
        ids = list(ids)
        unknown = [i for i in ids if i not in self.ids]
        if unknown:
            valid = ", ".join(str(i) for i in self.ids) or "none"
            raise ValueError(
                f"no object with id {', '.join(str(i) for i in unknown)} in scene "
                f"{self.path.name} (valid ids: {valid})"
            )
        return tuple(self.object(i) for i in ids)


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _parse_object(where: str, raw: Any, image: str | None) -> CacheEntry:
    def fail(field_name: str, expected: str) -> SceneFileError:
        return SceneFileError(f"{where}.{field_name}: {expected}")

    if not isinstance(raw, dict):
        raise SceneFileError(f"{where}: expected an object {{\"id\", \"label\", \"bbox\"}}, "
                             f"got {type(raw).__name__}")
    for key in raw:
        if key not in OBJECT_FIELDS:
            raise fail(key, f"unknown field (expected one of {', '.join(OBJECT_FIELDS)})")
    for key in ("id", "label", "bbox"):
        if key not in raw:
            raise fail(key, "missing (every object needs id, label and bbox)")
    if not _is_int(raw["id"]) or raw["id"] < 0:
        raise fail("id", f"expected a non-negative integer, got {raw['id']!r}")
    label = raw["label"]
    if not isinstance(label, str) or not label.strip():
        raise fail("label", f"expected a COCO label such as \"cup\", got {label!r}")
    label = " ".join(label.split()).lower()
    if label not in COCO_LABELS:
        raise fail("label", f"expected a COCO label (e.g. cup, bowl, apple), got {raw['label']!r}")
    bbox = raw["bbox"]
    if not isinstance(bbox, list) or len(bbox) != 4 or not all(_is_number(v) for v in bbox):
        raise fail("bbox", f"expected 4 numbers x1 y1 x2 y2, got {bbox!r}")
    x1, y1, x2, y2 = (float(v) for v in bbox)
    if not (x1 < x2 and y1 < y2):
        raise fail("bbox", f"expected x1 < x2 and y1 < y2, got {bbox!r}")
    if x1 < 0 or y1 < 0:
        raise fail("bbox", f"expected pixel coordinates >= 0, got {bbox!r}")
    attributes = raw.get("attributes", {})
    if not isinstance(attributes, dict):
        raise fail("attributes", f"expected an object such as {{\"colour\": \"red\"}}, "
                                 f"got {attributes!r}")
    score = raw.get("score", 1.0)
    if not _is_number(score) or not 0.0 <= score <= 1.0:
        raise fail("score", f"expected a number between 0 and 1, got {score!r}")
    return CacheEntry(id=raw["id"], label=label, bbox=(x1, y1, x2, y2), score=float(score),
                      image=image, attributes=dict(attributes))


def load_scene(path: str | Path) -> Scene:
    """Read and validate a scene file; SceneFileError (one line) on any problem."""
    path = Path(path)
    name = str(path)
    if not path.is_file():
        raise SceneFileError(f"{name}: no such scene file")
    try:
        raw = json.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise SceneFileError(f"{name}: expected a UTF-8 JSON text file") from None
    except json.JSONDecodeError as error:
        raise SceneFileError(
            f"{name}: line {error.lineno} column {error.colno}: invalid JSON ({error.msg})"
        ) from None
    if not isinstance(raw, dict):
        raise SceneFileError(f"{name}: expected a JSON object with \"objects\", "
                             f"got {type(raw).__name__}")
    for key in raw:
        if key not in TOP_LEVEL_FIELDS:
            raise SceneFileError(
                f"{name}: {key}: unknown field (expected one of {', '.join(TOP_LEVEL_FIELDS)})"
            )

    image: Path | None = None
    if raw.get("image") is not None:
        if not isinstance(raw["image"], str) or not raw["image"].strip():
            raise SceneFileError(f"{name}: image: expected an image file name, "
                                 f"got {raw['image']!r}")
        image = (path.parent / raw["image"]).resolve()
        if not image.is_file():
            raise SceneFileError(f"{name}: image: file {raw['image']!r} does not exist "
                                 f"(looked in {path.parent})")

    if "objects" not in raw:
        raise SceneFileError(f"{name}: objects: missing (expected a list of objects)")
    if not isinstance(raw["objects"], list):
        raise SceneFileError(f"{name}: objects: expected a list of objects, "
                             f"got {type(raw['objects']).__name__}")
    image_str = str(image) if image else None
    objects = [
        _parse_object(f"{name}: objects[{i}]", item, image_str)
        for i, item in enumerate(raw["objects"])
    ]
    seen: set[int] = set()
    for i, entry in enumerate(objects):
        if entry.id in seen:
            raise SceneFileError(f"{name}: objects[{i}].id: expected a unique id, "
                                 f"{entry.id} is used twice")
        seen.add(entry.id)

    pointed_raw = raw.get("pointed", [])
    if not isinstance(pointed_raw, list) or not all(_is_int(v) for v in pointed_raw):
        raise SceneFileError(f"{name}: pointed: expected a list of object ids, got {pointed_raw!r}")
    for i, object_id in enumerate(pointed_raw):
        if object_id not in seen:
            valid = ", ".join(str(v) for v in sorted(seen)) or "none"
            raise SceneFileError(f"{name}: pointed[{i}]: expected the id of an object "
                                 f"(valid ids: {valid}), got {object_id}")
        if object_id in pointed_raw[:i]:
            raise SceneFileError(f"{name}: pointed[{i}]: id {object_id} is listed twice")
    pointing = raw.get("pointing", len(pointed_raw) > 0)
    if not isinstance(pointing, bool):
        raise SceneFileError(f"{name}: pointing: expected true or false, got {pointing!r}")
    for key in ("name", "description"):
        if key in raw and not isinstance(raw[key], str):
            raise SceneFileError(f"{name}: {key}: expected a string, got {raw[key]!r}")
    for key in ("width", "height"):
        if key in raw and not (_is_int(raw[key]) and raw[key] > 0):
            raise SceneFileError(f"{name}: {key}: expected a positive integer, got {raw[key]!r}")
    extra = {k: raw[k] for k in ("description", "width", "height") if k in raw}
    return Scene(path=path, image=image, objects=tuple(objects), pointing=pointing,
                 pointed=tuple(pointed_raw), name=raw.get("name") or path.stem, extra=extra)


class SceneFileProvider:
    """Perception from a scene file: the scene's pointing is reported once, at the first
    poll; `point(ids, at)` simulates a new gesture (the chat's `/point 2 5`)."""

    def __init__(self, scene: Scene | str | Path) -> None:
        self.scene = scene if isinstance(scene, Scene) else load_scene(scene)
        self._queue: deque[PointingUpdate] = deque()
        self._initial_sent = False

    @classmethod
    def from_file(cls, path: str | Path) -> "SceneFileProvider":
        return cls(load_scene(path))

    def objects(self) -> Sequence[CacheEntry]:
        return self.scene.objects

    def image_path(self) -> str | None:
        return str(self.scene.image) if self.scene.image else None

    def point(self, ids: Iterable[int], at: float, pointing: bool | None = None) -> PointingUpdate:
        """Queue a gesture at these objects (`pointing` defaults to "any ids given"; pass
        pointing=True with no ids for a gesture that hits nothing). ValueError on unknown ids."""
        ids = list(ids)
        candidates = tuple(
            _seen(entry, at) for entry in self.scene.candidates(ids)
        )
        update = PointingUpdate(at=at, pointing=bool(ids) if pointing is None else pointing,
                                candidates=candidates)
        self._initial_sent = True  # an explicit gesture supersedes the file's one
        self._queue.append(update)
        return update

    def poll(self, now: float) -> PointingUpdate | None:
        """The newest update at or before `now` not returned yet (older ones are superseded)."""
        if not self._initial_sent:
            self._initial_sent = True
            candidates = tuple(_seen(e, now) for e in self.scene.candidates(self.scene.pointed))
            return PointingUpdate(at=now, pointing=self.scene.pointing, candidates=candidates)
        newest = None
        while self._queue and self._queue[0].at <= now:
            newest = self._queue.popleft()
        return newest


def _seen(entry: CacheEntry, at: float) -> CacheEntry:
    return replace(entry, last_seen=at)
