"""Seeded fuzzing of the chat's input: slash commands with hostile arguments and
utterances with markup, escapes, odd digits and undecodable bytes, run through the real
session (manager, scene provider, attribute clarifier, rendering) with a stand-in model.

A finding is an exception out of `ChatSession.handle`, a "Something went wrong", a
CommandError message that is not one short line, or a control character in what the chat
printed. Used by tests/test_chat_fuzz.py (seconds) and `python -m tools.fuzz chat` (long runs).
"""
from __future__ import annotations

import io
import json
import random
import traceback
from dataclasses import dataclass, field
from pathlib import Path

from rich.console import Console

from dialog_agent.chat.commands import CommandError, parse_command
from dialog_agent.chat.session import ChatSession
from dialog_agent.clarifiers import make_clarifier
from dialog_agent.nlu.base import MeaningNLU
from dialog_agent.scenes import demo_scene_path, list_demo_scenes

COMMAND_WORDS = ["/point", "/POINT", "/scene", "/state", "/reset", "/help", "/quit", "/exit",
                 "/q", "/?", "/h", "/", "//", "/pointt", "/sc", "/ point"]
WORDS = ["bring", "me", "that", "this", "cup", "the", "red", "green", "one", "left", "no",
         "other", "put", "in", "bowl", "open", "fridge", "yes", "never", "mind", "second",
         "big", "apple", "please", "wash", "knife", "it"]
HOSTILE = ["[/]", "[bold]", "[/bold]", "[red]x[/]", ":smile:", "[link=x]", "\\[", "]", "[",
           "\x1b[31m", "\x1b[2J", "\x1b]0;title\x07", "\x00", "\x07", "\x08", "\r", "\t",
           "\x7f", "\u202e", "\u200b", "\ufeff", "\u2028", "\udcff", "\udc80\udc81", "²", "٣",
           "１", "Ⅷ", "-1", "+2", "0", "007", "1e3", "3.0", "#", "##", "#3", ",", ",,", "|",
           "||", "yes |", "{x}", "{}", "%s", "%(x)s", "'", '"', "\\", "~", "~nouser_zz",
           "/etc", "/dev/null", "/proc/self/status", ".", "..", "*", "🍎", "🍎🍎", "中文",
           "é", "none", "nothing", "off", "NONE", "all"]


class FuzzNLU(MeaningNLU):
    """A stand-in model whose meaning is made from the utterance's own words, so user text
    reaches the robot's replies; a meaning outside the grammar is a malformed prediction,
    as a bad model output would be, and the manager must handle it."""

    MEANINGS = ("carry #", "carry #{w}", "take {w}", "put #, {w}", "open {w}", "wash #")

    def meaning(self, source) -> str:
        words = source.utterance.split() or [""]
        template = self.MEANINGS[len(source.utterance) % len(self.MEANINGS)]
        return template.format(w=words[len(words) // 2].lower())


def random_piece(rng: random.Random) -> str:
    roll = rng.random()
    if roll < 0.35:
        return rng.choice(WORDS)
    if roll < 0.65:
        return rng.choice(HOSTILE)
    if roll < 0.8:
        return rng.choice([str(rng.randint(0, 12)), str(rng.randint(0, 10**12)),
                           "1" + "0" * rng.randint(10, 5000)])
    if roll < 0.9:
        return "".join(chr(rng.randint(0, 0x2FFF)) for _ in range(rng.randint(1, 8)))
    return rng.choice(WORDS) * rng.randint(50, 600)  # long input


def random_line(rng: random.Random, scene_files: list[str]) -> str:
    pieces = [random_piece(rng) for _ in range(rng.randint(0, 6))]
    roll = rng.random()
    if roll < 0.55:
        command = rng.choice(COMMAND_WORDS)
        if command.lower() == "/scene" and rng.random() < 0.5:
            pieces = [rng.choice(scene_files + list(list_demo_scenes()))] + pieces[:1]
        separator = rng.choice([" ", ",", "", "  ", "\t"])
        return command + separator + rng.choice([" ", ","]).join(pieces)
    line = " ".join(pieces)
    return rng.choice([line, " " + line, line + " ", line.upper()])


def scene_files(folder: Path) -> list[str]:
    """Scene files a user might load: odd names, and files that are no scene at all."""
    objects = [{"id": 1, "label": "cup", "bbox": [0, 0, 10, 10], "attributes": {"colour": "[red]"}},
               {"id": 2, "label": "cup", "bbox": [20, 0, 30, 10],
                "attributes": {"colour": "gr\x1b[31meen"}}]
    files = {"markup.json": json.dumps({"name": "[/]", "objects": objects, "pointing": True,
                                        "pointed": [1, 2]}),
             "escape.json": json.dumps({"name": "\x1b[2Jscene\u202e", "objects": objects}),
             "broken.json": "{\"name\": [/]",
             "binary.json": "\udcff"}
    paths = []
    for name, text in files.items():
        path = folder / name
        path.write_bytes(text.encode("utf-8", "surrogateescape"))
        paths.append(str(path))
    return paths


@dataclass
class FuzzReport:
    inputs: int = 0
    commands: int = 0
    utterances: int = 0
    findings: list[str] = field(default_factory=list)


def _control_chars(text: str) -> list[str]:
    return sorted({c for c in text if (ord(c) < 32 and c != "\n") or 0x7F <= ord(c) < 0xA0})


def fuzz(count: int, seed: int, folder: Path, *, nlu=None) -> FuzzReport:
    """Run `count` random lines through one chat session (a fresh one after /quit or every
    500 lines); every finding is kept with its line."""
    rng = random.Random(seed)
    files = scene_files(folder)
    report = FuzzReport()
    session = console = None
    for n in range(count):
        if session is None or n % 500 == 0:
            console = Console(record=True, width=100, color_system=None,  # markup ON
                              file=io.StringIO())
            session = ChatSession(console, demo_scene_path(rng.choice(list_demo_scenes())),
                                  nlu or FuzzNLU(), make_clarifier("attribute"))
        line = random_line(rng, files)
        report.inputs += 1
        if line.lstrip().startswith("/"):
            report.commands += 1
            try:
                parse_command(line, session.scene.ids, list_demo_scenes())
            except CommandError as error:
                message = str(error)
                if "\n" in message or len(message) > 400:
                    report.findings.append(f"long command message for {line[:60]!r}: "
                                           f"{len(message)} chars")
            except Exception:  # noqa: BLE001 - any other exception is the finding
                report.findings.append(f"parse_command({line[:60]!r}): "
                                       + traceback.format_exc(limit=3))
        else:
            report.utterances += 1
        try:
            go_on = session.handle(line)
        except Exception:  # noqa: BLE001
            report.findings.append(f"handle({line[:60]!r}): " + traceback.format_exc())
            session = None
            continue
        text = console.export_text(clear=True)
        if "Something went wrong" in text or "Traceback" in text:
            report.findings.append(f"{line[:60]!r} printed: {text[:300]!r}")
        bad = _control_chars(text)
        if bad:
            report.findings.append(f"{line[:60]!r} printed control characters {bad!r}")
        if not go_on:
            session = None
    return report
