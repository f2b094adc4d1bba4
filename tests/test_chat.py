"""The terminal chat: slash commands, what it shows, and the loop, without a terminal.

A recording rich Console stands in for the screen and a fake NLU (meaning table + the real
DESIGN §3 decision) for the model, so these tests run the real session, manager, scene
provider and attribute clarifier in milliseconds.
"""
from __future__ import annotations


import pytest
from rich.console import Console

from cli.main import main
from dialog_agent.chat import render
from dialog_agent.chat.app import chat_loop
from dialog_agent.chat.commands import CommandError, parse_command
from dialog_agent.chat.session import ChatSession, LazyNLU
from dialog_agent.clarifiers import make_clarifier
from dialog_agent.nlu.base import MeaningNLU
from dialog_agent.perception.scene_file import load_scene
from dialog_agent.scenes import demo_scene_path

MEANINGS = {"bring me that": "carry #", "bring me that cup": "carry #cup",
            "open the fridge": "open fridge"}
IDS = range(1, 9)


class FakeNLU(MeaningNLU):
    def meaning(self, source) -> str:
        return MEANINGS[source.utterance]


class Clock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def make_session(scene="kitchen_table", nlu=None, **options):
    console = Console(record=True, width=120, color_system=None)
    clock = Clock()
    session = ChatSession(console, demo_scene_path(scene), nlu or FakeNLU(),
                          make_clarifier("attribute"), clock=clock, **options)
    return session, console, clock


def said(console: Console) -> str:
    return console.export_text(clear=True)


# ----------------------------------------------------------------- slash commands

@pytest.mark.parametrize("line, ids, pointing", [
    ("/point 2 5", (2, 5), True),
    ("/point 2,5", (2, 5), True),
    ("/point #3, #4 3", (3, 4), True),
    ("/POINT 7", (7,), True),
    ("/point none", (), False),
    ("/point nothing", (), True),
])
def test_point_commands(line, ids, pointing):
    command = parse_command(line, IDS)
    assert (command.name, command.ids, command.pointing) == ("/point", ids, pointing)


@pytest.mark.parametrize("line, message", [
    ("/point 9", "No object with id 9 in this scene. Valid ids: 1, 2, 3, 4, 5, 6, 7, 8."),
    ("/point", "Usage: /point ID [ID ...] | /point none | /point nothing. Valid ids: 1, 2, 3, 4, 5, 6, 7, 8."),
    ("/point two", "Usage: /point ID [ID ...] | /point none | /point nothing. Valid ids: 1, 2, 3, 4, 5, 6, 7, 8."),
    ("/dance", "Unknown command /dance. Valid commands: /point, /scene, /show, /state, /reset, /help, /quit."),
    ("/", "Unknown command /. Valid commands: /point, /scene, /show, /state, /reset, /help, /quit."),
    ("/state now", "/state takes no arguments."),
    ("/scene", "Usage: /scene FILE|NAME. Demo scenes: two_cups."),
])
def test_bad_commands_say_what_is_valid(line, message):
    with pytest.raises(CommandError) as caught:
        parse_command(line, IDS, ["two_cups"])
    assert str(caught.value) == message


def test_aliases_and_scene_argument():
    assert parse_command("/exit", IDS).name == "/quit"
    assert parse_command("/scene my_scene.json", IDS).argument == "my_scene.json"


# ----------------------------------------------------------------- rendering

def test_scene_table_lists_every_object_and_the_pointing():
    scene = load_scene(demo_scene_path("kitchen_table"))
    console = Console(record=True, width=120, color_system=None)
    console.print(render.scene_table(scene.name, scene.objects, True, (4, 3)))
    text = said(console)
    for entry in scene.objects:
        assert f"{entry.id} │ {entry.label}" in text
    assert "[410, 270, 490, 370] │ green  │ <- 1" in text
    assert "[310, 270, 390, 370] │ red    │ <- 2" in text
    assert "Pointing at: #4 cup (green), #3 cup (red)" in text


# ----------------------------------------------------------------- session

def test_two_turn_clarification_shows_question_call_and_grounded_box():
    session, console, _ = make_session()
    session.handle("/point 3 4")
    session.handle("bring me that")
    assert "robot> Which cup do you mean?" in said(console)
    session.handle("the green one")
    text = said(console)
    assert "carry #cup" in text
    assert "grounded object: #4 cup (green)  box [410, 270, 490, 370]" in text
    assert "[resolved, round 1/3]" in text


def test_pointing_within_the_window_answers_and_late_pointing_does_not():
    session, console, clock = make_session()
    session.handle("/point 3 4")
    session.handle("bring me that")
    clock.now += 1.0
    session.handle("/point 4")
    assert "grounded object: #4 cup (green)" in said(console)

    session.handle("/point 3 4")
    session.handle("bring me that")
    said(console)
    clock.now += 5.0
    session.handle("/point 3")
    text = said(console)
    assert "That gesture came 5.0 s after the question, after the 3 s window" in text
    assert "carry" not in text


def test_a_repeated_gesture_within_the_window_is_not_called_late():
    """The same gesture again 1 s after the question answers nothing, and the chat says so
    without claiming it came too late."""
    session, console, clock = make_session()
    session.handle("/point 3 4")
    session.handle("bring me that")
    said(console)
    clock.now += 1.0
    session.handle("/point 3 4")
    text = said(console)
    assert "You still point at the same objects" in text
    assert "after the question" not in text


def test_no_gesture_gives_a_plain_call():
    session, console, _ = make_session()
    session.handle("/point none")
    session.handle("open the fridge")
    text = said(console)
    assert "open fridge" in text and "no grounded object" in text


def test_bad_input_never_ends_the_chat():
    session, console, _ = make_session()
    assert session.handle("/point 42") is True
    assert session.handle("/scene /no/such/file.json") is True
    assert session.handle("") is True
    text = said(console)
    assert "No object with id 42 in this scene." in text
    assert "Cannot load the scene: /no/such/file.json: no such file or demo scene" in text
    assert "Say something, or type /help." in text
    assert session.scene.name == "kitchen_table"  # the old scene stays


def test_scene_switch_state_reset_help_quit():
    session, console, _ = make_session()
    session.handle("/scene two_cups")
    assert session.scene.name == "two_cups"
    assert "Scene two_cups: 2 objects." in said(console)
    session.handle("bring me that")  # two_cups points at both cups by itself
    session.handle("/state")
    text = said(console)
    assert "awaiting_clarification" in text and "bring me that" in text
    assert "#1 cup (red), #2 cup (green)" in text
    session.handle("/reset")
    assert session.manager.state(session.cid).state.value == "idle"
    session.handle("/help")
    assert "/point ID [ID ...]" in said(console)
    assert session.handle("/quit") is False


def test_a_model_that_fails_to_load_is_one_line_and_the_chat_goes_on():
    def broken():
        raise ValueError("/models/x: no model_card.json\nsecond line")

    session, console, _ = make_session(nlu=LazyNLU(broken, "/models/x").start())
    assert session.handle("bring me that") is True
    text = said(console)
    assert "The NLU model could not be loaded: /models/x: no model_card.json" in text
    assert "second line" not in text
    assert session.handle("/point 3") is True


def test_loop_ends_cleanly_on_end_of_input_and_ctrl_c():
    for stop in (EOFError, KeyboardInterrupt):
        session, console, _ = make_session()
        lines = iter(["/point 3 4", "bring me that"])

        def read(prompt, lines=lines, stop=stop):
            try:
                return next(lines)
            except StopIteration:
                raise stop

        assert chat_loop(session, read) == 0
        text = said(console)
        assert "you> bring me that" in text and "Which cup do you mean?" in text
        assert text.rstrip().endswith("Bye.")


# ----------------------------------------------------------------- command line

@pytest.mark.parametrize("argv, message", [
    (["chat", "--scene", "moon_base"], "--scene moon_base: no such file or demo scene"),
    (["chat", "--model", "/no/such/model"], "--model /no/such/model: no such directory"),
])
def test_chat_option_errors_are_one_line(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("dialog-agent chat: error: ") and message in err
    assert "\n" not in err


def test_chat_max_rounds_outside_its_range_is_refused_by_argparse(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["chat", "--max-rounds", "0"])
    assert stop.value.code == 2
    assert "argument --max-rounds: expected an integer in 1..100, got '0'" in capsys.readouterr().err


def test_chat_scene_file_error_names_the_field(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text('{"objects": [{"id": 1, "label": "cup", "bbox": [1, 2, 3]}]}')
    assert main(["chat", "--scene", str(bad)]) == 2
    assert "objects[0].bbox: expected 4 numbers" in capsys.readouterr().err


def test_a_stored_conversation_continues_in_a_new_chat(tmp_path):
    from dialog_agent.dialog.store import ConversationStore

    store_path = tmp_path / "chats.db"
    first, console, _ = make_session(store=ConversationStore(store_path), conversation_id="c1")
    first.handle("/point 3 4")
    first.handle("bring me that")
    second, console, _ = make_session(store=ConversationStore(store_path), conversation_id="c1")
    assert second.cid == "c1"
    second.handle("the green one")
    assert "grounded object: #4 cup (green)" in said(console)
