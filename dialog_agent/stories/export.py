"""A stored conversation as a dialog story: the YAML `dialog-agent test` replays.

Why: a conversation that went wrong (or right) in a chat becomes a regression test in one
command (`conversations export --stories ID`). Each utterance becomes a `user:` turn, each
gesture a `point:` turn, the clock times between them `after:` (so a gesture keeps its place
in or out of the pointing window), and each reply the turn's expectations. The scene and the
settings, and the domain when it is not the default one, come from the conversation's
`session` records (`dialog.held_in`).
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

import prompts
from dialog_agent.dialog.held_in import HeldIn, held_in
from dialog_agent.dialog.state import ConversationState, EventKind
from dialog_agent.stories.schema import MAX_AFTER_S


class ExportError(ValueError):
    """A conversation that cannot be written as a story; the message is one line."""


class _Flow(list):
    """A list of ids, written inline (`point: [3, 4]`)."""


class _Dumper(yaml.SafeDumper):
    pass


_Dumper.add_representer(
    _Flow, lambda dumper, data: dumper.represent_sequence("tag:yaml.org,2002:seq", data,
                                                          flow_style=True))


def story_of(conv: ConversationState, scene: str | None = None) -> dict[str, Any]:
    """The story (YAML-ready data) that replays `conv`; `scene` (a demo name or a scene file)
    stands in when the conversation kept no scene record. Raises ExportError."""
    records = held_in(conv)
    scenes = sorted({record.scene for record in records})
    if len(scenes) > 1:
        raise ExportError(f"conversation {conv.id} was held in several scenes "
                          f"({', '.join(scenes)}); a story plays in one")
    record = records[-1] if records else None
    scene = scene or (record.scene if record else None)
    if scene is None:
        raise ExportError(f"conversation {conv.id} keeps no scene; pass --scene NAME|FILE")
    initial, turns = _turns(conv)
    scene_doc: dict[str, Any] = {"file" if ("/" in scene or scene.endswith(".json")) else "name": scene}
    scene_doc["pointed"] = _Flow(initial[1]) if initial else _Flow()
    scene_doc["pointing"] = initial[0] if initial else False
    story: dict[str, Any] = {
        "name": f"conversation {conv.id}",
        "description": prompts.sentence("stories", "exported_description", cid=conv.id),
    }
    if record is not None and record.domain is not None:  # none: the default domain
        story["domain"] = record.domain
    story["scene"] = scene_doc
    if record is not None:
        story["config"] = _config(record)
    if not turns:
        raise ExportError(f"conversation {conv.id} holds no utterance or gesture to replay")
    story["turns"] = turns
    return story


def _config(record: HeldIn) -> dict[str, Any]:
    config: dict[str, Any] = {"max_rounds": record.max_rounds, "confirm": record.confirm,
                              "pointing_window_s": record.pointing_window_s}
    if record.clarifier in ("attribute", "clip"):
        config["clarifier"] = record.clarifier
    return config


def _turns(conv: ConversationState) -> tuple[tuple[bool, list[int]] | None, list[dict[str, Any]]]:
    """(the gesture the conversation started with, or None) and the turns."""
    initial: tuple[bool, list[int]] | None = None
    turns: list[dict[str, Any]] = []
    origin = conv.created_at
    previous = 0.0  # story time of the last turn
    open_turn: dict[str, Any] | None = None  # the turn a reply belongs to
    for event in conv.events:
        data = event.data
        if event.kind == EventKind.RESET:
            raise ExportError(f"conversation {conv.id} was reset at {event.at:.1f} s; "
                              "a story cannot replay a reset")
        if event.kind == EventKind.PERCEPTION and not turns and initial is None:
            initial = (bool(data.get("pointing")), [int(i) for i in data.get("ids") or []])
            origin = event.at
            continue
        if event.kind in (EventKind.USER_SAID, EventKind.PERCEPTION):
            at = min(max(round(event.at - origin, 2), previous), previous + MAX_AFTER_S)
            turn: dict[str, Any] = ({"user": str(data.get("text", ""))}
                                    if event.kind == EventKind.USER_SAID else _point(data))
            if at > previous:
                turn["after"] = round(at - previous, 2)
            previous = at
            _no_reply(open_turn)
            turns.append(turn)
            open_turn = turn
        elif event.kind == EventKind.SYSTEM_SAID and open_turn is not None:
            open_turn.update(_expectations(data.get("turn") or {}))
            open_turn = None
    _no_reply(open_turn)
    return initial, turns


def _no_reply(turn: dict[str, Any] | None) -> None:
    """A gesture still open when the next turn comes got no reply: expect none."""
    if turn is not None and "point" in turn:
        turn["expect_kind"] = "none"


def _point(data: dict[str, Any]) -> dict[str, Any]:
    if not data.get("pointing"):
        return {"point": None}
    return {"point": _Flow(int(i) for i in data.get("ids") or [])}


def _expectations(turn: dict[str, Any]) -> dict[str, Any]:
    """The expect_* keys that pin down this reply."""
    found: dict[str, Any] = {}
    if turn.get("kind") == "api_call" and turn.get("api_call"):
        found["expect_call"] = turn["api_call"]
        grounded = turn.get("grounded")
        found["expect_grounded"] = int(grounded["id"]) if grounded else "none"
    else:
        found["expect"] = str(turn.get("text", ""))
        found["expect_kind"] = str(turn.get("kind", ""))
    if turn.get("state"):
        found["expect_state"] = str(turn["state"])
    return found


def story_file_name(conversation_id: str) -> str:
    """`conversation-ID.yaml`, with characters a file name should not hold replaced."""
    return "conversation-" + re.sub(r"[^A-Za-z0-9_.-]", "_", conversation_id)[:100] + ".yaml"


def write_story(story: dict[str, Any], path: str | Path) -> Path:
    """Write the story as YAML; a file that exists is not replaced (ExportError)."""
    path = Path(path)
    if path.exists():
        raise ExportError(f"{path} exists; choose another --out folder")
    path.parent.mkdir(parents=True, exist_ok=True)
    text = yaml.dump(story, Dumper=_Dumper, sort_keys=False, allow_unicode=True, width=100)
    path.write_text(text, encoding="utf-8")
    return path
