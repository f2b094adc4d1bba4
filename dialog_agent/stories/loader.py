"""Read dialog stories from YAML and check every field.

A story file looks like this (see `stories/` for real ones):

    name: which cup, answered with a colour         # optional, default: the file name
    scene: kitchen_table                            # demo scene name, or a JSON path
    config: {max_rounds: 3, confirm: false, clarifier: attribute}   # optional
    turns:
      - point: [3, 4]                               # or `point: none`, or `point: []`
      - user: "bring me that cup"
        expect: "Which cup do you mean?"
      - user: "the green one"
        expect_call: "carry #cup"
        expect_grounded: 4
        expect_state: resolved

Every error names the file, the line, the field and what was expected, because story files
are written by hand and a traceback tells their author nothing. The fields, their bounds and
their messages are declared once, in `stories.schema`; this module reads the file within
limits (`bounded_io`: size, UTF-8, no YAML aliases, nesting depth), validates it against the
schema, checks the object ids against the scene, and builds the `stories.model` objects.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Iterable

import yaml
from pydantic import ValidationError

from dialog_agent.bounded_io import BoundedReadError, load_yaml, read_text
from dialog_agent.schema_errors import first_problem
from dialog_agent.yaml_lines import line_of
from dialog_agent.stories.model import (
    Expectation,
    PointEvent,
    SceneSpec,
    Story,
    StoryConfig,
    StoryTurn,
)
from dialog_agent.stories.schema import STORY_EXPECTED, SceneDoc, StoryDoc, TurnDoc

STORY_SUFFIXES = (".yaml", ".yml")
# A story is written by hand (the shipped ones are under 2 KB). Pure-Python YAML reads
# about 80 KB a second, so a 1 MB story took 12-22 s just to be refused: the size and the
# value count are bounded before anything is built.
MAX_STORY_BYTES = 64 << 10
MAX_STORY_NODES = 20_000


class StoryError(ValueError):
    """A story file that cannot be used; the message is one line for the user."""


class _Where:
    """Formats `file:line: field: message` using the YAML node tree for line numbers."""

    def __init__(self, path: Path, root: yaml.Node | None) -> None:
        self.path = path
        self.root = root

    def line_of(self, *keys: str | int) -> int:
        return line_of(self.root, *keys)

    def error(self, field: str, message: str, *keys: str | int) -> StoryError:
        line = self.line_of(*keys) if keys else 0
        place = f"{self.path}:{line}" if line else str(self.path)
        return StoryError(f"{place}: {field}: {message}")


def find_story_files(paths: Iterable[str | Path]) -> list[Path]:
    """Story files named directly, plus every *.yaml / *.yml under named directories
    (sorted, so reports come in a stable order)."""
    found: list[Path] = []
    for raw in paths:
        path = Path(raw)
        if path.is_dir():
            found.extend(
                sorted(p for p in path.rglob("*") if p.suffix in STORY_SUFFIXES and p.is_file())
            )
        elif path.is_file():
            found.append(path)
        else:
            raise StoryError(f"{path}: no such story file or directory")
    return found


def load_story(path: str | Path, default_domain: Any = None) -> Story:
    """Parse and check one story file (StoryError, one line, for anything wrong with it).
    A story without a `domain:` key is read on `default_domain` (None: the kitchen): the
    domain of the model it is run on, so its calls and labels are checked against that."""
    path = Path(path)
    try:
        root, data = load_yaml(read_text(path, MAX_STORY_BYTES, "story file"), MAX_STORY_NODES)
    except BoundedReadError as error:
        message = str(error)
        if message.startswith("line "):  # `line N: problem` -> `file:N: problem`
            number, _, message = message[len("line "):].partition(": ")
            raise StoryError(f"{path}:{number}: {message}") from None
        raise StoryError(f"{path}: {message}") from None
    return story_from_data(data, path, root, default_domain)


def story_from_data(data: Any, path: Path, root: yaml.Node | None = None,
                    default_domain: Any = None) -> Story:
    """Build a Story from already-parsed YAML data (`root` only gives line numbers; a story
    without `domain:` is read on `default_domain`)."""
    where = _Where(path, root)
    domain = _domain(data, path, where) or default_domain
    try:
        doc = StoryDoc.model_validate(data, context={"domain": domain})
    except ValidationError as error:
        problem = first_problem(error, StoryDoc, "story", STORY_EXPECTED)
        raise where.error(problem.field, problem.message, *problem.loc) from None
    name = doc.name.strip() if doc.name is not None else path.stem
    scene = _scene(doc.scene, path, where, domain)
    ids = _scene_ids(scene, where, domain)
    turns = tuple(_turn(turn, index, ids, where) for index, turn in enumerate(doc.turns))
    return Story(
        name=name, path=path, scene=scene, config=StoryConfig(**_given(doc.config)),
        turns=turns, description=doc.description.strip(), domain=domain,
    )


def _domain(data: Any, path: Path, where: _Where) -> Any:
    """The Domain a story's `domain:` names (a shipped name, or a file relative to the
    story), read before the rest: its verbs check the expected calls, its labels the scene."""
    value = data.get("domain") if isinstance(data, dict) else None
    if not isinstance(value, str) or not value.strip():
        return None  # absent, or the schema reports what is wrong with it
    from dialog_agent.domains import DomainError, load_domain, shipped_domains

    value = value.strip()
    target = value if value in shipped_domains() else path.parent / value
    try:
        return load_domain(target)
    except DomainError as error:
        raise where.error("domain", str(error), "domain") from None


def _given(doc) -> dict[str, Any]:
    """The fields a document sets (the rest keep the defaults of the model dataclass)."""
    return {key: getattr(doc, key) for key in doc.model_fields_set}


def _resolve_scene_path(value: str, story_path: Path, where: _Where, *keys: str,
                        domain: Any = None) -> tuple[Path, str]:
    """A demo scene name ("kitchen_table"; the story's domain's own scenes first) or a JSON
    path relative to the story file."""
    if value.endswith(".json") or "/" in value or "\\" in value:
        try:
            scene_path = (story_path.parent / value).resolve()
            exists = scene_path.is_file()
        except (OSError, ValueError) as error:  # a NUL byte, a name too long
            raise where.error("scene", f"unusable scene path ({error})", *keys) from None
        if not exists:
            raise where.error("scene", f"scene file {scene_path} does not exist", *keys)
        return scene_path, scene_path.stem
    from dialog_agent.scenes import demo_scene_path, domain_scene_path, list_demo_scenes

    own = domain_scene_path(domain, value) if domain is not None else None
    if own is not None:
        return own, value
    names = list_demo_scenes(domain)
    if value not in names:
        raise where.error(
            "scene", f"unknown demo scene {value[:80]!r}; expected one of {', '.join(names)} "
            "or a path to a scene .json file", *keys,
        )
    return Path(demo_scene_path(value, domain)), value


def _scene(doc: SceneDoc, story_path: Path, where: _Where, domain: Any = None) -> SceneSpec:
    source = doc.name if doc.name is not None else doc.file
    path, name = _resolve_scene_path(source.strip(), story_path, where, "scene", domain=domain)
    return SceneSpec(path=path, name=name, pointed=doc.pointed, pointing=doc.pointing)


def _scene_ids(scene: SceneSpec, where: _Where, domain: Any = None) -> frozenset[int]:
    """Validate the scene file now (its errors name its own field) and return its object
    ids, so point events can be checked at load time."""
    from dialog_agent.perception.scene_file import SceneFileError, load_scene

    try:
        ids = frozenset(load_scene(scene.path, domain).ids)
    except SceneFileError as error:
        raise where.error("scene", str(error), "scene")
    if scene.pointed is not None:
        _check_ids(scene.pointed, ids, where, "scene.pointed", "scene", "pointed")
    return ids


def _check_ids(given: tuple[int, ...], ids: frozenset[int], where: _Where, field: str,
               *keys: str | int) -> None:
    """Every id in `given` is an object of the scene, and none is listed twice."""
    unknown = [i for i in given if i not in ids]
    if unknown:
        raise where.error(field, _unknown_ids_message(unknown, ids), *keys)
    seen: set[int] = set()
    for i in given:
        if i in seen:
            raise where.error(field, f"id {i} is listed twice", *keys)
        seen.add(i)


def _unknown_ids_message(unknown: list[int], ids: frozenset[int]) -> str:
    shown = sorted(ids)
    listed = ", ".join(map(str, shown[:20])) + (f" ... ({len(shown)} ids)" if len(shown) > 20 else "")
    return (f"no object with id {', '.join(map(str, unknown[:10]))} in the scene; "
            f"expected ids among {listed}")


def _turn(doc: TurnDoc, index: int, scene_ids: frozenset[int], where: _Where) -> StoryTurn:
    keys = ("turns", index)
    point = None
    if "point" in doc.model_fields_set:
        if doc.point is None:
            point = PointEvent(pointing=False)
        else:
            _check_ids(doc.point, scene_ids, where, f"turns[{index}].point", *keys, "point")
            point = PointEvent(pointing=True, ids=doc.point)
    grounded = doc.expect_grounded
    if isinstance(grounded, int) and grounded not in scene_ids:
        raise where.error(f"turns[{index}].expect_grounded",
                          _unknown_ids_message([grounded], scene_ids), *keys, "expect_grounded")
    expect = Expectation(text=doc.expect, call=doc.expect_call, grounded=doc.expect_grounded,
                         state=doc.expect_state, kind=doc.expect_kind, note=doc.expect_note,
                         calls=doc.expect_calls)
    return StoryTurn(index=index, line=where.line_of(*keys), after=float(doc.after),
                     user=doc.user, point=point, expect=expect)
