"""What a user sees when `chat --clarifier clip` finds no CLIP weights: one notice, naming
a flag that `chat` accepts."""
from __future__ import annotations

import argparse
import logging

import pytest
from rich.console import Console

from cli.cmd_chat import register
from dialog_agent.chat.app import build_clarifier
from dialog_agent.clarifiers.attribute import AttributeClarifier
from dialog_agent.clarifiers.clip import ClipWeightsMissing, resolve_clip_source


def chat_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="dialog-agent")
    register(parser.add_subparsers(dest="command"))
    return parser


def test_missing_weights_name_a_flag_that_chat_accepts(tmp_path):
    with pytest.raises(ClipWeightsMissing) as missing:
        resolve_clip_source("ViT-B-32", "openai", cache_dir=str(tmp_path))
    flag = next(word for word in str(missing.value).split() if word.startswith("--"))
    args = chat_parser().parse_args(["chat", "--clarifier", "clip", flag, str(tmp_path / "w.safetensors")])
    assert args.clarifier == "clip"


def test_the_fallback_is_shown_once(caplog):
    console = Console(record=True, width=200, color_system=None)
    args = chat_parser().parse_args(["chat", "--clarifier", "clip", "--clip-pretrained", "no-such-tag"])
    with caplog.at_level(logging.INFO):
        clarifier = build_clarifier(console, args)
    assert isinstance(clarifier, AttributeClarifier)
    assert console.export_text().count("CLIP unavailable") == 1
    # the library only logs it below WARNING, so Python's last-resort handler does not print
    # it a second time when no logging is configured
    assert not [r for r in caplog.records if r.levelno >= logging.WARNING]
