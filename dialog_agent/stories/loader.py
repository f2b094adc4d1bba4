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
are written by hand and a traceback tells their author nothing.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Iterable

import yaml

from dialog_agent.nlu_io import ApiCall, TargetGrammarError, parse_target
from dialog_agent.stories.model import (
    CLARIFIERS,
    DIALOG_STATES,
    NO_OBJECT,
    TURN_KINDS,
    Expectation,
    PointEvent,
    SceneSpec,
    Story,
    StoryConfig,
    StoryTurn,
)

STORY_SUFFIXES = (".yaml", ".yml")
TOP_LEVEL_KEYS = ("name", "description", "scene", "config", "turns")
SCENE_KEYS = ("name", "file", "pointed", "pointing")
CONFIG_KEYS = ("max_rounds", "confirm", "clarifier", "pointing_window_s")
TURN_KEYS = (
    "user", "point", "after",
    "expect", "expect_call", "expect_grounded", "expect_state", "expect_kind",
)


class StoryError(ValueError):
    """A story file that cannot be used; the message is one line for the user."""


class _Where:
    """Formats `file:line: field: message` using the YAML node tree for line numbers."""

    def __init__(self, path: Path, root: yaml.Node | None) -> None:
        self.path = path
        self.root = root

    def line_of(self, *keys: str | int) -> int:
        node = self.root
        line = node.start_mark.line + 1 if node is not None else 0
        for key in keys:
            child = None
            if isinstance(node, yaml.MappingNode):
                for key_node, value_node in node.value:
                    if key_node.value == key:
                        child = value_node
                        line = key_node.start_mark.line + 1
                        break
            elif isinstance(node, yaml.SequenceNode) and isinstance(key, int):
                if 0 <= key < len(node.value):
                    child = node.value[key]
                    line = child.start_mark.line + 1
            if child is None:
                break
            node = child
        return line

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


def load_story(path: str | Path) -> Story:
    """Parse and check one story file."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise StoryError(f"{path}: cannot read the story file ({error.strerror or error})")
    try:
        root = yaml.compose(text)
        data = yaml.safe_load(text)
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        line = f":{mark.line + 1}" if mark is not None else ""
        problem = getattr(error, "problem", None) or str(error).splitlines()[0]
        raise StoryError(f"{path}{line}: not valid YAML ({problem})")
    return story_from_data(data, path, root)


def story_from_data(data: Any, path: Path, root: yaml.Node | None = None) -> Story:
    """Build a Story from already-parsed YAML data (`root` only gives line numbers)."""
    where = _Where(path, root)
    if not isinstance(data, dict):
        raise where.error("story", "expected a mapping with the keys scene and turns")
    _check_keys(data, TOP_LEVEL_KEYS, "story", where)
    if "scene" not in data:
        raise where.error("scene", "missing: expected a demo scene name or a scene JSON path")
    if "turns" not in data:
        raise where.error("turns", "missing: expected a list of turns")
    name = data.get("name", path.stem)
    if not isinstance(name, str) or not name.strip():
        raise where.error("name", "expected a non-empty string", "name")
    description = data.get("description", "")
    if not isinstance(description, str):
        raise where.error("description", "expected a string", "description")
    scene = _scene(data["scene"], path, where)
    config = _config(data.get("config") or {}, where)
    turns = _turns(data["turns"], _scene_ids(scene, where), where)
    return Story(
        name=name.strip(), path=path, scene=scene, config=config, turns=turns,
        description=description.strip(),
    )


def _check_keys(mapping: dict, allowed: tuple[str, ...], field: str, where: _Where,
                *keys: str | int) -> None:
    for key in mapping:
        if key not in allowed:
            raise where.error(
                f"{field}.{key}" if field != "story" else str(key),
                f"unknown field; expected one of {', '.join(allowed)}",
                *keys, str(key),
            )


def _resolve_scene_path(value: str, story_path: Path, where: _Where, *keys: str) -> tuple[Path, str]:
    """A demo scene name ("kitchen_table") or a JSON path relative to the story file."""
    if value.endswith(".json") or "/" in value or "\\" in value:
        scene_path = (story_path.parent / value).resolve()
        if not scene_path.is_file():
            raise where.error("scene", f"scene file {scene_path} does not exist", *keys)
        return scene_path, scene_path.stem
    from dialog_agent.scenes import demo_scene_path, list_demo_scenes

    names = list_demo_scenes()
    if value not in names:
        raise where.error(
            "scene", f"unknown demo scene {value!r}; expected one of {', '.join(names)} "
            "or a path to a scene .json file", *keys,
        )
    return Path(demo_scene_path(value)), value


def _scene(value: Any, story_path: Path, where: _Where) -> SceneSpec:
    if isinstance(value, str) and value.strip():
        path, name = _resolve_scene_path(value.strip(), story_path, where, "scene")
        return SceneSpec(path=path, name=name)
    if not isinstance(value, dict):
        raise where.error(
            "scene", "expected a demo scene name, a scene JSON path, or a mapping with "
            "name|file and optional pointed/pointing", "scene",
        )
    _check_keys(value, SCENE_KEYS, "scene", where, "scene")
    source = value.get("name", value.get("file"))
    if ("name" in value) == ("file" in value) or not isinstance(source, str):
        raise where.error("scene", "expected exactly one of name (demo scene) or file (JSON path)",
                          "scene")
    path, name = _resolve_scene_path(source.strip(), story_path, where, "scene")
    pointed = None
    if "pointed" in value:
        pointed = _ids(value["pointed"], "scene.pointed", where, "scene", "pointed")
    pointing = value.get("pointing")
    if pointing is not None and not isinstance(pointing, bool):
        raise where.error("scene.pointing", "expected true or false", "scene", "pointing")
    return SceneSpec(path=path, name=name, pointed=pointed, pointing=pointing)


def _scene_ids(scene: SceneSpec, where: _Where) -> frozenset[int]:
    """Validate the scene file now (its errors name its own field) and return its object
    ids, so point events can be checked at load time."""
    from dialog_agent.perception.scene_file import SceneFileError, load_scene

    try:
        ids = frozenset(load_scene(scene.path).ids)
    except SceneFileError as error:
        raise where.error("scene", str(error), "scene")
    if scene.pointed is not None:
        unknown = [i for i in scene.pointed if i not in ids]
        if unknown:
            raise where.error("scene.pointed", _unknown_ids_message(unknown, ids),
                              "scene", "pointed")
    return ids


def _unknown_ids_message(unknown: list[int], ids: frozenset[int]) -> str:
    return (f"no object with id {', '.join(map(str, unknown))} in the scene; "
            f"expected ids among {', '.join(map(str, sorted(ids)))}")


def _ids(value: Any, field: str, where: _Where, *keys: str | int) -> tuple[int, ...]:
    if not isinstance(value, list) or not all(
        isinstance(v, int) and not isinstance(v, bool) for v in value
    ):
        raise where.error(field, "expected a list of object ids like [2, 5]", *keys)
    return tuple(value)


def _config(value: Any, where: _Where) -> StoryConfig:
    if not isinstance(value, dict):
        raise where.error("config", f"expected a mapping with {', '.join(CONFIG_KEYS)}", "config")
    _check_keys(value, CONFIG_KEYS, "config", where, "config")
    config = StoryConfig()
    max_rounds = value.get("max_rounds", config.max_rounds)
    if not isinstance(max_rounds, int) or isinstance(max_rounds, bool) or max_rounds < 1:
        raise where.error("config.max_rounds", "expected a whole number >= 1",
                          "config", "max_rounds")
    confirm = value.get("confirm", config.confirm)
    if not isinstance(confirm, bool):
        raise where.error("config.confirm", "expected true or false", "config", "confirm")
    clarifier = value.get("clarifier", config.clarifier)
    if clarifier not in CLARIFIERS:
        raise where.error("config.clarifier", f"expected one of {', '.join(CLARIFIERS)}",
                          "config", "clarifier")
    window = value.get("pointing_window_s", config.pointing_window_s)
    if not isinstance(window, (int, float)) or isinstance(window, bool) or window <= 0:
        raise where.error("config.pointing_window_s", "expected a number of seconds > 0",
                          "config", "pointing_window_s")
    return StoryConfig(max_rounds=max_rounds, confirm=confirm, clarifier=clarifier,
                       pointing_window_s=float(window))


def _turns(value: Any, scene_ids: frozenset[int], where: _Where) -> tuple[StoryTurn, ...]:
    if not isinstance(value, list) or not value:
        raise where.error("turns", "expected a non-empty list of turns", "turns")
    return tuple(_turn(item, index, scene_ids, where) for index, item in enumerate(value))


def _turn(item: Any, index: int, scene_ids: frozenset[int], where: _Where) -> StoryTurn:
    field = f"turns[{index}]"
    keys = ("turns", index)
    if not isinstance(item, dict):
        raise where.error(field, "expected a mapping with user: or point: and expectations", *keys)
    _check_keys(item, TURN_KEYS, field, where, *keys)
    if ("user" in item) == ("point" in item):
        raise where.error(field, "expected exactly one of user: (an utterance) or point: "
                          "(a perception event)", *keys)
    user = None
    point = None
    if "user" in item:
        user = item["user"]
        if not isinstance(user, str):
            raise where.error(f"{field}.user", "expected the utterance as a string",
                              *keys, "user")
    else:
        point = _point(item["point"], f"{field}.point", scene_ids, where, *keys, "point")
    after = item.get("after", 0.0)
    if not isinstance(after, (int, float)) or isinstance(after, bool) or after < 0:
        raise where.error(f"{field}.after", "expected a number of seconds >= 0", *keys, "after")
    return StoryTurn(
        index=index, line=where.line_of(*keys), after=float(after), user=user, point=point,
        expect=_expectation(item, field, where, keys),
    )


def _point(value: Any, field: str, scene_ids: frozenset[int], where: _Where,
           *keys: str | int) -> PointEvent:
    if value is None or (isinstance(value, str) and value.strip().lower() == "none") or value is False:
        return PointEvent(pointing=False)
    if isinstance(value, int) and not isinstance(value, bool):
        value = [value]
    if not isinstance(value, list):
        raise where.error(field, "expected a list of object ids like [2, 5], [] (a gesture "
                          "that hits nothing) or none (no gesture)", *keys)
    ids = _ids(value, field, where, *keys)
    unknown = [i for i in ids if i not in scene_ids]
    if unknown:
        raise where.error(field, _unknown_ids_message(unknown, scene_ids), *keys)
    return PointEvent(pointing=True, ids=ids)


def _expectation(item: dict, field: str, where: _Where, keys: tuple[str | int, ...]) -> Expectation:
    text = item.get("expect")
    if text is not None and not isinstance(text, str):
        raise where.error(f"{field}.expect", "expected the exact reply as a string",
                          *keys, "expect")
    call = item.get("expect_call")
    if call is not None:
        if not isinstance(call, str):
            raise where.error(f"{field}.expect_call", "expected an API call like 'carry #cup'",
                              *keys, "expect_call")
        try:
            parsed = parse_target(call)
        except TargetGrammarError as error:
            raise where.error(f"{field}.expect_call", f"expected an API call like 'carry #cup' "
                              f"({error})", *keys, "expect_call")
        if not isinstance(parsed, ApiCall):
            raise where.error(f"{field}.expect_call", "expected an API call, got one of the "
                              "responses (use expect: for replies)", *keys, "expect_call")
        call = parsed.format()
    grounded: int | str | None = None
    if "expect_grounded" in item:
        raw = item["expect_grounded"]
        if raw is None or (isinstance(raw, str) and raw.strip().lower() == NO_OBJECT):
            grounded = NO_OBJECT
        elif isinstance(raw, int) and not isinstance(raw, bool):
            grounded = raw
        else:
            raise where.error(f"{field}.expect_grounded", "expected an object id or none",
                              *keys, "expect_grounded")
    state = item.get("expect_state")
    if state is not None:
        state = str(state).strip().lower()
        if state not in DIALOG_STATES:
            raise where.error(f"{field}.expect_state", f"expected one of {', '.join(DIALOG_STATES)}",
                              *keys, "expect_state")
    kind = None
    if "expect_kind" in item:  # a YAML null (`expect_kind: ~`) also means "no reply"
        raw_kind = item["expect_kind"]
        kind = "none" if raw_kind is None else str(raw_kind).strip().lower()
        if kind not in TURN_KINDS:
            raise where.error(f"{field}.expect_kind", f"expected one of {', '.join(TURN_KINDS)}",
                              *keys, "expect_kind")
    return Expectation(text=text, call=call, grounded=grounded, state=state, kind=kind)
