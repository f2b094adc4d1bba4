"""`ChatOptions` is what `dialog-agent chat` can be asked to do: its defaults are the
command line's, and the picture/video checks give the same one-line errors whether the
options come from the command line or from another front end."""
from __future__ import annotations

import argparse
from dataclasses import fields

import pytest
from rich.console import Console

from cli.cmd_chat import register
from cli.main import main
from dialog_agent.chat.errors import ChatError
from dialog_agent.chat.media import open_live
from dialog_agent.chat.options import ChatOptions


def chat_args(*argv: str) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="dialog-agent")
    register(parser.add_subparsers(dest="command"))
    return parser.parse_args(["chat", *argv])


def test_the_defaults_are_the_command_lines():
    args = chat_args()
    assert {f.name: getattr(args, f.name) for f in fields(ChatOptions)} == \
        {f.name: f.default for f in fields(ChatOptions)}


WRONG = [
    ({"detections": "d.json"}, ["--detections", "d.json"],
     "--detections and --weights need --video FILE or --camera N"),
    ({"weights": "w.onnx"}, ["--weights", "w.onnx"],
     "--detections and --weights need --video FILE or --camera N"),
    ({"video": "v.mp4", "detections": "d.json", "weights": "w.onnx"},
     ["--video", "v.mp4", "--detections", "d.json", "--weights", "w.onnx"],
     "give --detections or --weights, not both"),
]


@pytest.mark.parametrize("given, argv, message", WRONG)
def test_video_option_errors_are_one_line(given, argv, message, capfd):
    with pytest.raises(ChatError) as error:
        open_live(Console(), ChatOptions(**given))
    assert str(error.value) == message and error.value.exit_code == 2
    assert main(["chat", *argv]) == 2
    assert capfd.readouterr().err.strip() == f"dialog-agent chat: error: {message}"


def test_a_negative_camera_is_refused_by_the_options_and_by_the_command_line(capfd):
    with pytest.raises(ChatError, match=r"^--camera -1: expected a camera index >= 0$"):
        open_live(Console(), ChatOptions(camera=-1))
    with pytest.raises(SystemExit) as stop:
        main(["chat", "--camera", "-1"])
    assert stop.value.code == 2
    assert "argument --camera: expected an integer in 0..255, got '-1'" in capfd.readouterr().err


def test_no_video_no_provider():
    assert open_live(Console(), ChatOptions()) is None
