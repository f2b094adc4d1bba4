"""The chat shows user, scene and file text literally, checks every command's arguments,
reports store trouble on the turn it happens, and logs a real bug instead of losing it."""
from __future__ import annotations

import json
import sqlite3

import pytest
from rich.console import Console

from dialog_agent.chat.app import build_session, chat_loop
from dialog_agent.chat.errors import ChatError
from dialog_agent.chat.options import ChatOptions
from dialog_agent.chat.safe_text import ChatConsole, clean
from dialog_agent.chat.session import ChatSession
from dialog_agent.clarifiers import make_clarifier
from dialog_agent.scenes import demo_scene_path
from dialog_agent.dialog.store import ConversationStore
from dialog_agent.dialog.state import ConversationState
from dialog_fakes import FakeNLU

ESC = "\x1b"


def session_on(scene_path=None, store=None, conversation_id=None, nlu=None):
    console = Console(record=True, width=200, color_system=None)  # markup ON: the strict case
    session = ChatSession(console, scene_path or demo_scene_path("kitchen_table"),
                          nlu or FakeNLU(), make_clarifier("attribute"), store=store,
                          conversation_id=conversation_id)
    return session, console


def reader(*lines: str):
    """input() for chat_loop: these lines, then end of input."""
    queue = list(lines)

    def read(prompt: str) -> str:
        if not queue:
            raise EOFError
        return queue.pop(0)
    return read


def shown(console: Console) -> str:
    return console.export_text(clear=True)


def weird_scene(tmp_path, name="[/]", colour="[red]"):
    path = tmp_path / "weird.json"
    path.write_text(json.dumps({"name": name, "pointing": True, "pointed": [1], "objects": [
        {"id": 1, "label": "cup", "bbox": [0, 0, 10, 10], "attributes": {"colour": colour}},
        {"id": 2, "label": "cup", "bbox": [20, 0, 30, 10], "attributes": {"colour": "green"}},
    ]}))
    return path


def test_markup_in_input_is_shown_as_typed():
    session, console = session_on()
    for line in ("/foo[/]", "/scene [/]x", "/point 3 4", "bring me [/] that [bold]", "/state"):
        assert session.handle(line) is True
    text = shown(console)
    assert "Unknown command /foo[/]." in text
    assert "Cannot load the scene: [/]x: no such file or demo scene" in text
    assert "bring me [/] that [bold]" in text  # the original query in /state


def test_a_scene_named_with_markup_and_escapes_is_shown_literally(tmp_path):
    from dialog_agent.chat import render

    path = weird_scene(tmp_path, name="[/]\x1b[2J", colour="[red]\x1b]0;owned\x07")
    session, console = session_on(path)
    session.show_scene()
    session.handle("/state")
    text = shown(console)
    assert ESC not in text and "\x07" not in text
    assert "Scene [/]\\x1b[2J" in text and "[red]\\x1b]0;owned\\x07" in text
    # The real chat console renders strings it is given directly the same way.
    chat = ChatConsole(record=True, width=200, color_system=None)
    chat.print(render.scene_table(session.scene.name, session.scene.objects, True, (1,)))
    chat.print("[/] plain string " + ESC + "[31m")
    out = chat.export_text()
    assert ESC not in out and "[/] plain string \\x1b[31m" in out


@pytest.mark.parametrize("line, message", [
    ("/point ²", "Usage: /point ID"),
    ("/point ٣", "Usage: /point ID"),
    ("/point 1" + "0" * 5000, "No object with id 10000000000000000000..."),
    ("/point 99999999999", "No object with id 99999999999"),
    ("/point 3,,#,4 x", "Usage: /point ID"),
    ("/scene ~no_such_user_zz/x.json", "Cannot load the scene: ~no_such_user_zz/x.json"),
    ("/scene " + "a" * 5000, "Cannot load the scene: aaaa"),
    ("/scene /etc", "Cannot load the scene: /etc: no such file"),
    ("/" + "x" * 1000, "Unknown command /xxxx"),
], ids=lambda value: value[:30] if isinstance(value, str) else None)
def test_bad_command_arguments_are_one_short_line(line, message):
    session, console = session_on()
    assert session.handle(line) is True
    text = shown(console).strip()
    assert message in text
    assert "Something went wrong" not in text and len(text) < 400


def test_a_scene_file_that_is_not_text_is_one_line(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_bytes(b"\xff\xfe{\x00")
    session, console = session_on()
    session.handle(f"/scene {bad}")
    assert "Cannot load the scene:" in shown(console)
    assert session.scene.name == "kitchen_table"


def test_invalid_utf8_is_refused_and_nothing_happens():
    session, console = session_on()
    before = len(session.manager.state(session.cid).events)
    session.handle("bring me \udcff\udcfe that")
    assert "not valid UTF-8" in shown(console)
    assert len(session.manager.state(session.cid).events) == before


def test_a_real_bug_is_one_line_and_its_traceback_is_logged(tmp_path, monkeypatch):
    class Buggy(FakeNLU):
        def predict_detailed(self, sources, *, num_beams=4):
            raise ZeroDivisionError("a bug deep inside")

    monkeypatch.setenv("DIALOG_AGENT_LOG_DIR", str(tmp_path / "logs"))
    session, console = session_on(nlu=Buggy())
    assert chat_loop(session, reader("open the fridge", "/point 3")) == 0  # the chat went on to the end
    text = shown(console)
    log = tmp_path / "logs" / "chat-errors.log"
    assert "Something went wrong (ZeroDivisionError: a bug deep inside)" in text
    assert f"The traceback is in {log}" in text.replace("\n", "")
    assert "Traceback (most recent call last)" in log.read_text()
    assert "'open the fridge'" in log.read_text()
    assert "Pointing at: #3 cup (red)" in text


def test_ctrl_c_during_decoding_ends_the_chat_cleanly():
    class Slow(FakeNLU):
        def predict_detailed(self, sources, *, num_beams=4):
            raise KeyboardInterrupt  # what Ctrl-C raises in the middle of decoding

    session, console = session_on(nlu=Slow())
    assert chat_loop(session, reader("open the fridge", "never read")) == 130
    text = shown(console)
    assert "Interrupted: the last request was not finished." in text
    assert text.rstrip().endswith("Bye.")


def test_reset_starts_a_new_conversation_id(tmp_path):
    store = ConversationStore(tmp_path / "c.db")
    session, console = session_on(store=store, conversation_id="first")
    session.handle("open the fridge")
    session.handle("/reset")
    assert session.cid != "first"
    assert f"a new conversation {session.cid} starts" in shown(console)
    session.handle("open the door")
    assert [t.text for t in store.load("first").turns] == ["open fridge"]
    assert [t.text for t in store.load(session.cid).turns] == ["open door"]


# ----------------------------------------------------------------- the store in the chat

def test_a_locked_store_is_reported_on_the_turn_and_saved_when_it_frees(tmp_path):
    path = tmp_path / "c.db"
    session, console = session_on(store=ConversationStore(path, busy_timeout_s=0.05),
                                  conversation_id="c")
    session.handle("open the fridge")
    other = sqlite3.connect(str(path), isolation_level=None)
    other.execute("BEGIN EXCLUSIVE")
    session.handle("open the door")
    text = shown(console)
    assert "open door" in text  # the robot's reply is still shown
    assert "Not saved:" in text and "locked by another program" in text
    assert "1 turn(s) of conversation c are in memory only" in text
    other.execute("COMMIT")
    session.handle("open the window")
    assert "Saved again: conversation c is complete" in shown(console)
    assert [t.text for t in ConversationStore(path).load("c").turns] == [
        "open fridge", "open door", "open window"]
    assert session.finish() == 0


def test_quit_with_unsaved_turns_writes_them_to_a_file_and_fails(tmp_path):
    path = tmp_path / "c.db"
    session, console = session_on(store=ConversationStore(path), conversation_id="c")
    session.handle("open the fridge")
    path.unlink()  # the store disappears mid-chat
    (tmp_path / "c.db-wal").unlink(missing_ok=True)
    session.handle("open the door")
    assert "removed or replaced" in shown(console)
    assert chat_loop(session, reader("/quit")) == 1
    text = shown(console).replace("\n", "")
    rescue = tmp_path / "c.db.unsaved-c.json"
    assert "2 turn(s) of conversation c could not be saved" not in text
    assert f"1 turn(s) of conversation c could not be saved" in text and str(rescue) in text
    saved = json.loads(rescue.read_text())
    assert [t["text"] for t in saved["turns"]] == ["open fridge", "open door"]


def test_a_second_chat_on_the_same_conversation_is_refused_not_overwritten(tmp_path):
    path = tmp_path / "c.db"
    first, first_console = session_on(store=ConversationStore(path), conversation_id="c")
    first.handle("open the fridge")
    second, second_console = session_on(store=ConversationStore(path), conversation_id="c")
    second.handle("open the door")
    first.handle("open the window")
    text = first_console.export_text()
    assert "open window" in text and "changed by another chat" in text
    assert "Another chat is writing conversation c" in " ".join(text.split())
    first.handle("/reset")  # goes on in a new conversation, which saves again
    first.handle("open the oven")
    assert "Not saved" not in first_console.export_text()
    assert [t.text for t in ConversationStore(path).load(first.cid).turns] == ["open oven"]
    assert [t.text for t in ConversationStore(path).load("c").turns] == [
        "open fridge", "open door"]


def _no_model(monkeypatch):
    from dialog_agent.chat import app

    monkeypatch.setattr(app, "_load_nlu", lambda model_dir, threads=1, domain=None: FakeNLU())


def test_the_chat_prints_its_conversation_id_at_start(tmp_path, monkeypatch):
    _no_model(monkeypatch)
    console = Console(record=True, width=200, color_system=None)
    options = ChatOptions(store=str(tmp_path / "c.db"), conversation="kitchen-7")
    build_session(console, options, demo_scene_path("kitchen_table"), "fake")
    assert "Conversation kitchen-7, saved in" in console.export_text()


def test_store_trouble_at_start_is_one_line(tmp_path, monkeypatch):
    _no_model(monkeypatch)
    path = tmp_path / "c.db"
    ConversationStore(path).save(ConversationState(id="b"))
    with sqlite3.connect(str(path)) as db:
        db.execute("UPDATE conversations SET data = '{broken'")
    console = Console(record=True, width=200, color_system=None)

    def start(conversation):
        options = ChatOptions(store=str(path), conversation=conversation)
        with pytest.raises(ChatError) as caught:
            build_session(console, options, demo_scene_path("kitchen_table"), "fake")
        return str(caught.value)

    assert "conversation 'b' cannot be read" in start("b")
    other = sqlite3.connect(str(path), isolation_level=None)
    other.execute("BEGIN EXCLUSIVE")
    message = start("new")
    assert "locked by another program" in message and "not a conversation store" not in message


def test_clean_escapes_what_a_terminal_would_act_on():
    assert clean("a\x1b[31mb\u202ec\x00d\n") == "a\\x1b[31mb\\u202ec\\x00d\\n"
    assert clean("café 🍎 中文 [/]") == "café 🍎 中文 [/]"
    assert clean("x" * 100, limit=80) == "x" * 80 + "..."
