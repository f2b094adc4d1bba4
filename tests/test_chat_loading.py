"""The NLU loads in the background while the user types, and the chat shows it (issue 13
item 9): a line at the start, a marked prompt, commands that do not wait, and a first request
that waits with a visible message and then uses the loaded model."""
from __future__ import annotations

import threading

from rich.console import Console

from test_chat import FakeNLU, make_session

from dialog_agent.chat.app import chat_loop
from dialog_agent.chat.loading import LoadingView
from dialog_agent.chat.session import LazyNLU


def slow_nlu(release: threading.Event) -> tuple[LazyNLU, list]:
    built = []

    def build():
        assert release.wait(10), "the test never released the loader"
        built.append(FakeNLU())
        return built[-1]

    return LazyNLU(build, "test model").start(), built


def test_commands_run_while_loading_and_the_first_request_waits_for_the_model():
    release = threading.Event()
    nlu, built = slow_nlu(release)
    session, console, _ = make_session("two_cups", nlu=nlu)
    lines = iter(["/point 1", "/state", "bring me that", "/quit"])
    ready_when_read = []

    def read(prompt: str) -> str:
        ready_when_read.append(nlu.ready)
        line = next(lines)
        if line == "bring me that":  # the user types the request; the load ends 0.3 s later
            threading.Timer(0.3, release.set).start()
        return line

    assert chat_loop(session, read=read) == 0
    text = console.export_text()
    assert ready_when_read[:3] == [False, False, False]  # the user typed while it loaded
    assert "Loading the NLU model in the background (test model)" in text
    assert text.index("Waiting for the NLU model (test model) to finish loading...") \
        < text.index("NLU model ready (loaded in") < text.index("carry #cup")
    assert built and nlu.wait() is built[0]  # the turn used the model loaded in the thread


def test_the_prompt_says_loading_until_the_model_is_ready_and_ready_is_said_once():
    release = threading.Event()
    nlu, _ = slow_nlu(release)
    console = Console(record=True, width=100, color_system=None)
    view = LoadingView(console, nlu)
    assert view.prompt("you> ") == "(model loading) you> "
    view.note_if_ready()
    assert "ready" not in console.export_text()
    release.set()
    nlu.wait()
    assert view.prompt("you> ") == "you> "
    view.note_if_ready()
    view.note_if_ready()
    view.wait()
    assert console.export_text().count("NLU model ready") == 1


def test_a_loaded_model_gets_no_loading_messages():
    session, console, _ = make_session("two_cups")
    assert chat_loop(session, read=lambda prompt, lines=iter(["bring me that", "/quit"]): next(lines)) == 0
    text = console.export_text()
    assert "Loading" not in text and "Waiting" not in text and "robot> Which cup do you mean?" in text


def test_a_failed_background_load_is_one_line_on_the_turn():
    def build():
        raise OSError("model.safetensors: no such file")

    nlu = LazyNLU(build, "broken model").start()
    session, console, _ = make_session("two_cups", nlu=nlu)
    assert chat_loop(session, read=lambda prompt, lines=iter(["bring me that", "/quit"]): next(lines)) == 0
    text = console.export_text()
    assert "The NLU model could not be loaded: model.safetensors: no such file" in text
    assert "NLU model ready" not in text
