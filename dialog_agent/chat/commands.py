"""Slash commands of the chat: parse a line into a command or explain what is valid.

In the chat the user's hand is simulated: `/point 2 5` stands for a pointing gesture at
objects 2 and 5. Parsing is a pure function of the line and the scene's ids, so every
message a user can get is tested without a terminal.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

import prompts
from dialog_agent.chat.safe_text import quote

COMMANDS = ("/point", "/scene", "/show", "/state", "/reset", "/help", "/quit")
# Commands only some front ends offer (`dialog-agent interactive`: /correct); each takes the
# rest of the line as its argument.
CORRECT = "/correct"
ALIASES = {"/exit": "/quit", "/q": "/quit", "/?": "/help", "/h": "/help"}
MAX_ID_DIGITS = 9  # an object id is a plain decimal number of at most this many digits
NO_GESTURE_WORDS = ("none", "off", "no")
EMPTY_GESTURE_WORDS = ("nothing", "empty")


class CommandError(ValueError):
    """A slash command the chat cannot run; the message (one line) says what is valid."""


@dataclass(frozen=True)
class Command:
    """A parsed slash command. For /point: `pointing` False is "no gesture"; True with no
    ids is a gesture that hits nothing. For /scene: `argument` is the file or demo name."""

    name: str
    ids: tuple[int, ...] = ()
    pointing: bool = True
    argument: str = ""


def is_command(line: str) -> bool:
    return line.lstrip().startswith("/")


def _say(key: str, **fields: str) -> str:
    return prompts.sentence("chat", key, **fields)


def _id_list(ids: Iterable[int], shown: int = 20) -> str:
    ordered = sorted(ids)
    if len(ordered) > shown:  # a big scene: a message stays one readable line
        return ", ".join(map(str, ordered[:shown])) + f", ... ({len(ordered)} ids)"
    return ", ".join(map(str, ordered)) or "none (the scene is empty)"


def parse_command(line: str, valid_ids: Iterable[int], demo_scenes: Iterable[str] = (),
                  extra: tuple[str, ...] = ()) -> Command:
    """Parse one slash-command line (`extra`: the front end's own commands, e.g. CORRECT).
    Raises CommandError with a one-line message, which quotes at most about 80 characters
    of the line."""
    words = line.strip().split()
    name = ALIASES.get(words[0].lower(), words[0].lower()) if words else "/"
    args = words[1:]
    valid_ids = set(valid_ids)
    known = COMMANDS + tuple(extra)
    if name not in known:
        raise CommandError(_say("unknown_command", command=quote(words[0]) if words else "/",
                                valid=", ".join(known)))
    if name == CORRECT:
        if not args:
            raise CommandError(_say("correct_usage"))
        return Command(name=name, argument=line.strip().split(None, 1)[1])
    if name == "/point":
        return _parse_point(args, valid_ids)
    if name == "/scene":
        if not args:
            raise CommandError(_say("scene_usage", demo_scenes=", ".join(demo_scenes) or "none"))
        # The rest of the line, so a file name may hold spaces.
        return Command(name=name, argument=line.strip().split(None, 1)[1])
    if args:
        raise CommandError(_say("no_arguments", command=name))
    return Command(name=name)


def _parse_point(args: list[str], valid_ids: set[int]) -> Command:
    usage = _say("point_usage", valid_ids=_id_list(valid_ids))
    # Accept "2 5", "2,5", "2, 5" and "#2 #5": what people type.
    tokens = [token.strip("#") for arg in args for token in arg.split(",") if token.strip("#")]
    if not tokens:
        raise CommandError(usage)
    if len(tokens) == 1 and tokens[0].lower() in NO_GESTURE_WORDS:
        return Command(name="/point", pointing=False)
    if len(tokens) == 1 and tokens[0].lower() in EMPTY_GESTURE_WORDS:
        return Command(name="/point", pointing=True)
    ids: list[int] = []
    for token in tokens:
        # Only ASCII digits: "²".isdigit() is True, but int("²") fails.
        if not (token.isascii() and token.isdigit()):
            raise CommandError(usage)
        if len(token.lstrip("0")) > MAX_ID_DIGITS:
            raise CommandError(_say("bad_ids", bad=quote(token, 20), valid_ids=_id_list(valid_ids)))
        ids.append(int(token))
    unknown = [i for i in ids if i not in valid_ids]
    if unknown:
        raise CommandError(_say("bad_ids", bad=quote(", ".join(map(str, unknown))),
                                valid_ids=_id_list(valid_ids)))
    # Pointing at the same object twice means nothing more; keep the first position.
    return Command(name="/point", ids=tuple(dict.fromkeys(ids)), pointing=True)
