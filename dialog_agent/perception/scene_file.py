"""A scene from a JSON file: the objects on the table and which ones the user points at.

The scene file is the contract between the demo scenes, the chat and the stories:

    {"image": "kitchen_table.png",              # optional, relative to the scene file
     "objects": [{"id": 1, "label": "apple", "bbox": [x1, y1, x2, y2],
                  "attributes": {"colour": "red"}, "score": 0.9}],   # the last two optional
     "pointing": true,                          # optional, default: len(pointed) > 0
     "pointed": [2, 3]}                         # ids pointed at, in cache order

Why so strict: a typo in a hand-written scene ("lable", a 3-number box, a pointed id that
does not exist) would otherwise show up much later as a puzzling dialog. Every error names
the file, the field and what was expected, in one line. The fields are declared once, as a
pydantic schema (`SceneDoc`), whose descriptions are the messages; the file is read within
limits (`bounded_io`: size, UTF-8, nesting depth) and loads in time linear in its size.
A scene is also what the chat draws: its image must be an image inside the scene's folder,
every box must lie within it (or within the drawing bound when there is none), and the
counts of objects and pointed ids are bounded (scene_image.py).
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, ClassVar, Iterable, Sequence

from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field, ValidationError, ValidationInfo
from pydantic_core import PydanticCustomError

from dialog_agent.bounded_io import BoundedReadError, load_json, read_text
from dialog_agent.cache import SeenObject
from dialog_agent.perception.base import PointingUpdate
from dialog_agent.perception.scene_image import MAX_SIDE, SceneImageError, image_path, image_size
from dialog_agent.schema_errors import SCHEMA_MESSAGE, first_problem, quote

if TYPE_CHECKING:
    from dialog_agent.domains import Domain

MAX_SCENE_BYTES = 32 << 20
MAX_OBJECTS = 1000  # objects on one table; each is drawn and listed
MAX_POINTED = 100  # ids one gesture points at
MAX_ID = 2**31 - 1
MAX_ATTRIBUTES = 32
MAX_TEXT = 10_000

_STRICT = ConfigDict(strict=True, extra="forbid", frozen=True)
Scalar = str | bool | int | float


class SceneFileError(ValueError):
    """A scene file that cannot be used; the message is one line: `FILE: FIELD: expected ...`."""


def _domain_label(value: Any, info: ValidationInfo) -> str:
    """A label of the scene's domain (validation context `domain`; default the kitchen's
    COCO labels), lower case with single spaces ("Cup" is "cup")."""
    from dialog_agent.domains import load_domain

    domain = load_domain((info.context or {}).get("domain"))
    labels = frozenset(domain.labels)
    if isinstance(value, str) and value in labels:
        return value
    if isinstance(value, str) and len(value) <= 100:
        label = " ".join(value.split()).lower()
        if label in labels:
            return label
    if domain.name == "kitchen":
        expected = "a COCO label (e.g. cup, bowl, apple)"
    else:
        expected = f"a label of the {domain.name} domain (e.g. {', '.join(domain.labels[:3])})"
    raise PydanticCustomError(SCHEMA_MESSAGE, "expected {expected}, got {got}",
                              {"expected": expected, "got": quote(value)})


def _ordered_box(box: list[float]) -> tuple[float, float, float, float]:
    x1, y1, x2, y2 = box
    if not (x1 < x2 and y1 < y2):
        raise PydanticCustomError(SCHEMA_MESSAGE, "expected x1 < x2 and y1 < y2, got {got}",
                                  {"got": quote(box)})
    if x1 < 0 or y1 < 0:
        raise PydanticCustomError(SCHEMA_MESSAGE, "expected pixel coordinates >= 0, got {got}",
                                  {"got": quote(box)})
    return x1, y1, x2, y2


class ObjectDoc(BaseModel):
    """One object on the table."""

    EXPECTED: ClassVar[str] = 'an object {"id", "label", "bbox"}'
    model_config = _STRICT
    id: int = Field(ge=0, le=MAX_ID, description="a non-negative integer")
    label: Annotated[str, BeforeValidator(_domain_label)] = Field(description="a label of the domain such as \"cup\"")
    bbox: Annotated[list[Annotated[float, Field(allow_inf_nan=False)]], AfterValidator(_ordered_box)] = Field(
        min_length=4, max_length=4, description="4 numbers x1 y1 x2 y2")
    attributes: dict[str, Scalar] = Field(
        default_factory=dict, max_length=MAX_ATTRIBUTES,
        description='an object such as {"colour": "red"} (at most 32 names with a string, '
                    'number or true/false each)')
    score: float = Field(1.0, ge=0.0, le=1.0, allow_inf_nan=False,
                         description="a number between 0 and 1")


class SceneDoc(BaseModel):
    """A whole scene file."""

    model_config = _STRICT
    image: str | None = Field(None, min_length=1, max_length=1000, pattern=r"\S",
                              description="an image file name")
    objects: list[ObjectDoc] = Field(max_length=MAX_OBJECTS,
                                     description=f"a list of objects (at most {MAX_OBJECTS})")
    pointing: bool = Field(None, description="true or false")
    pointed: list[Annotated[int, Field(ge=0, le=MAX_ID)]] = Field(
        default_factory=list, max_length=MAX_POINTED,
        description=f"a list of object ids (at most {MAX_POINTED})")
    name: str = Field(None, max_length=1000, description="a string")
    description: str = Field(None, max_length=MAX_TEXT, description="a string")
    width: int = Field(None, gt=0, le=MAX_SIDE, description=f"a positive integer (at most {MAX_SIDE})")
    height: int = Field(None, gt=0, le=MAX_SIDE, description=f"a positive integer (at most {MAX_SIDE})")


SCENE_EXPECTED = 'a JSON object with "objects"'


@dataclass(frozen=True)
class Scene:
    """A validated scene: objects as SeenObjects (image = absolute image path)."""

    path: Path
    image: Path | None
    objects: tuple[SeenObject, ...]
    pointing: bool
    pointed: tuple[int, ...]
    name: str = ""
    extra: dict[str, Any] = field(default_factory=dict)

    @cached_property
    def _by_id(self) -> dict[int, SeenObject]:
        return {entry.id: entry for entry in self.objects}

    def object(self, object_id: int) -> SeenObject:
        return self._by_id[object_id]

    @cached_property
    def ids(self) -> tuple[int, ...]:
        return tuple(entry.id for entry in self.objects)

    def candidates(self, ids: Iterable[int]) -> tuple[SeenObject, ...]:
        """The entries for `ids`, in that order; ValueError naming the unknown ids."""
        ids = list(ids)
        unknown = [i for i in ids if i not in self._by_id]
        if unknown:
            valid = _id_list(self.ids)
            raise ValueError(
                f"no object with id {', '.join(str(i) for i in unknown[:10])} in scene "
                f"{self.path.name} (valid ids: {valid})"
            )
        return tuple(self._by_id[i] for i in ids)


def _id_list(ids: Iterable[int], limit: int = 20) -> str:
    """`1, 2, 3`, or the first `limit` ids and the count (a scene may hold thousands)."""
    ids = sorted(ids)
    shown = ", ".join(str(i) for i in ids[:limit]) or "none"
    return shown if len(ids) <= limit else f"{shown} ... ({len(ids)} ids)"


def _is_file(path: Path) -> bool:
    """`Path.is_file`, False for a name the OS cannot even look up (a NUL byte)."""
    try:
        return path.is_file()
    except (OSError, ValueError):
        return False


def load_scene(path: str | Path, domain: "Domain | None" = None) -> Scene:
    """Read and validate a scene file; SceneFileError (one line) on any problem. Its labels
    must be labels of `domain` (default: the kitchen's COCO labels)."""
    path = Path(path)
    name = str(path)
    if not _is_file(path):
        raise SceneFileError(f"{name}: no such scene file")
    try:
        raw = load_json(read_text(path, MAX_SCENE_BYTES, "scene file"))
    except BoundedReadError as error:
        raise SceneFileError(f"{name}: {error}") from None
    try:
        doc = SceneDoc.model_validate(raw, context={"domain": domain})
    except ValidationError as error:
        problem = first_problem(error, SceneDoc, "", SCENE_EXPECTED)
        place = f"{problem.field}: " if problem.field else ""
        raise SceneFileError(f"{name}: {place}{problem.message}") from None

    image, canvas = _image_and_canvas(path, doc)
    image_str = str(image) if image else None
    seen: set[int] = set()
    for i, item in enumerate(doc.objects):
        if item.id in seen:
            raise SceneFileError(f"{name}: objects[{i}].id: expected a unique id, "
                                 f"{item.id} is used twice")
        seen.add(item.id)
        if item.bbox[2] > canvas[0] or item.bbox[3] > canvas[1]:
            within = "the image" if image else "the drawing bound"
            raise SceneFileError(f"{name}: objects[{i}].bbox: expected a box within {within} "
                                 f"({canvas[0]}x{canvas[1]} pixels), got {quote(list(item.bbox))}")
    objects = tuple(
        SeenObject(id=item.id, label=item.label, bbox=item.bbox, score=item.score,
                   image=image_str, attributes=item.attributes)
        for item in doc.objects
    )
    listed: set[int] = set()
    for i, object_id in enumerate(doc.pointed):
        if object_id not in seen:
            raise SceneFileError(f"{name}: pointed[{i}]: expected the id of an object "
                                 f"(valid ids: {_id_list(seen)}), got {object_id}")
        if object_id in listed:
            raise SceneFileError(f"{name}: pointed[{i}]: id {object_id} is listed twice")
        listed.add(object_id)
    pointing = doc.pointing if doc.pointing is not None else len(doc.pointed) > 0
    extra = {key: getattr(doc, key) for key in ("description", "width", "height")
             if key in doc.model_fields_set}
    return Scene(path=path, image=image, objects=objects, pointing=pointing,
                 pointed=tuple(doc.pointed), name=doc.name or path.stem, extra=extra)


def _image_and_canvas(path: Path, doc: SceneDoc) -> tuple[Path | None, tuple[int, int]]:
    """The scene's image (checked) and the size its boxes must fit: the image's, else the
    scene's width/height, else the drawing bound."""
    if doc.image is None:
        return None, (doc.width or MAX_SIDE, doc.height or MAX_SIDE)
    try:
        image = image_path(path, doc.image)
        return image, image_size(image, doc.image)
    except SceneImageError as error:
        raise SceneFileError(f"{path}: image: {error}") from None


class SceneFileProvider:
    """Perception from a scene file: the scene's pointing is reported once, at the first
    poll; `point(ids, at)` simulates a new gesture (the chat's `/point 2 5`)."""

    def __init__(self, scene: Scene | str | Path) -> None:
        self.scene = scene if isinstance(scene, Scene) else load_scene(scene)
        self._queue: deque[PointingUpdate] = deque()
        self._initial_sent = False

    def objects(self) -> Sequence[SeenObject]:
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


def _seen(entry: SeenObject, at: float) -> SeenObject:
    return replace(entry, last_seen=at)
