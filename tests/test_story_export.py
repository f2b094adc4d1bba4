"""`dialog-agent conversations export --stories`: a stored chat becomes a story file that
`dialog-agent test` replays green, gestures and times included (a late gesture stays late).

The chat is the real session, manager and store on a clock the test moves; the model is the
keyword stand-in of tests/dialog_fakes.py, which also replays the story."""
from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from rich.console import Console

from cli import cmd_test
from cli.main import main
from dialog_fakes import FakeNLU
from one_thread_nlu import load_one_thread_nlu
from dialog_agent.chat.session import ChatSession
from dialog_agent.clarifiers import make_clarifier
from dialog_agent.dialog.store import ConversationStore
from dialog_agent.scenes import demo_scene_path


class Clock:
    def __init__(self) -> None:
        self.now = 1000.0

    def __call__(self) -> float:
        return self.now


def chat(store_path: Path, cid: str, scene: str = "kitchen_table", **options):
    console = Console(record=True, width=140, color_system=None)
    clock = Clock()
    session = ChatSession(console, demo_scene_path(scene), FakeNLU(), make_clarifier("attribute"),
                          clock=clock, store=ConversationStore(store_path), conversation_id=cid,
                          **options)
    return session, clock, console


def held_conversation(tmp_path: Path) -> Path:
    """A question answered by a gesture 1 s later, a gesture 4.5 s after a question (too
    late: no answer), a colour answer, and a new request after a new gesture."""
    store_path = tmp_path / "chats.db"
    session, clock, _ = chat(store_path, "c1", max_rounds=4)
    for wait, line in [(0.0, "/point 3 4"), (0.5, "bring me that"), (1.0, "/point 4"),
                       (2.0, "/point 5 6"), (0.3, "wash this"), (4.5, "/point 6"),
                       (1.0, "the blue one"), (6.0, "/point 1"), (0.7, "bring me that")]:
        clock.now += wait
        session.handle(line)
    return store_path


def test_an_exported_conversation_replays_green(tmp_path, monkeypatch, capsys):
    store_path = held_conversation(tmp_path)
    out = tmp_path / "exported"
    assert main(["conversations", "export", "--store", str(store_path), "--stories", "c1",
                 "--out", str(out)]) == 0
    path = out / "conversation-c1.yaml"
    assert f"wrote {path}" in capsys.readouterr().out
    story = yaml.safe_load(path.read_text(encoding="utf-8"))
    assert story["scene"] == {"name": "kitchen_table", "pointed": [3, 4], "pointing": True}
    assert story["config"]["max_rounds"] == 4
    turns = story["turns"]
    assert turns[0] == {"user": "bring me that", "after": 0.5, "expect": "Which cup do you mean?",
                        "expect_kind": "question", "expect_state": "awaiting_clarification"}
    assert turns[1] == {"point": [4], "after": 1.0, "expect_call": "carry #cup",
                        "expect_grounded": 4, "expect_state": "resolved"}
    late = turns[4]
    assert (late["point"], late["after"], late["expect_kind"]) == ([6], 4.5, "none")
    assert turns[5]["expect_call"] == "wash #bowl" and turns[5]["expect_grounded"] == 6
    assert turns[-1]["expect_grounded"] == 1
    monkeypatch.setattr(cmd_test, "load_nlu_for", lambda model, threads, domain=None: FakeNLU())
    assert main(["test", str(path)]) == 0
    assert "1 passed" in capsys.readouterr().out


def test_export_errors_are_one_line(tmp_path, capsys):
    store_path = held_conversation(tmp_path)
    args = ["conversations", "export", "--store", str(store_path), "--out", str(tmp_path)]
    assert main(args + ["--stories", "nope"]) != 0
    assert "no conversation 'nope'" in capsys.readouterr().err
    assert main(args + ["--stories", "c1"]) == 0
    assert main(args + ["--stories", "c1"]) != 0  # the file is there now
    err = capsys.readouterr().err.strip()
    assert "conversation-c1.yaml exists" in err and len(err.splitlines()) == 1
    assert main(args + ["--stories", "c1", "--scene", "no_such_scene"]) != 0
    assert "no such file or demo scene" in capsys.readouterr().err


def test_a_conversation_resumed_in_another_scene_warns_and_cannot_be_one_story(tmp_path, capsys):
    store_path = held_conversation(tmp_path)
    again, _, console = chat(store_path, "c1", scene="two_cups")
    shown = console.export_text()
    assert "Warning: conversation c1 was held in scene kitchen_table, and continues in two_cups" in shown
    same, _, console = chat(store_path, "c1", scene="two_cups")
    assert "Warning" not in console.export_text()
    assert main(["conversations", "export", "--store", str(store_path), "--stories", "c1",
                 "--out", str(tmp_path)]) != 0
    assert "held in several scenes (kitchen_table, two_cups)" in capsys.readouterr().err


def test_a_story_keeps_a_scene_file_by_its_path(tmp_path):
    import json

    scene = tmp_path / "my_scene.json"
    data = json.loads(demo_scene_path("kitchen_table").read_text(encoding="utf-8"))
    data["image"] = None
    scene.write_text(json.dumps(data), encoding="utf-8")
    console = Console(record=True, width=140, color_system=None)
    session = ChatSession(console, scene, FakeNLU(), make_clarifier("attribute"),
                          clock=Clock(), store=ConversationStore(tmp_path / "s.db"),
                          conversation_id="f1")
    session.handle("/point 3 4")
    session.handle("bring me that")
    out = tmp_path / "stories"
    assert main(["conversations", "export", "--store", str(tmp_path / "s.db"), "--stories", "f1",
                 "--out", str(out)]) == 0
    story = yaml.safe_load((out / "conversation-f1.yaml").read_text(encoding="utf-8"))
    assert story["scene"]["file"] == str(scene.resolve())


def test_a_conversation_with_the_embedded_model_replays_green_with_it(tmp_path, monkeypatch, capsys):
    """The default model end to end: a chat, its export, and `dialog-agent test` on it."""
    from dialog_agent.nlu.errors import CheckpointError

    try:
        nlu = load_one_thread_nlu()
    except CheckpointError as error:
        pytest.skip(f"embedded NLU model not usable: {error}")
    console = Console(record=True, width=140, color_system=None)
    clock = Clock()
    session = ChatSession(console, demo_scene_path("kitchen_table"), nlu,
                          make_clarifier("attribute"), clock=clock,
                          store=ConversationStore(tmp_path / "chats.db"), conversation_id="m1")
    for wait, line in [(0.0, "/point 3 4"), (1.0, "robot, bring me that"),
                       (1.5, "the green one")]:
        clock.now += wait
        session.handle(line)
    assert "grounded object: #4 cup (green)" in console.export_text()
    assert main(["conversations", "export", "--store", str(tmp_path / "chats.db"),
                 "--stories", "m1", "--out", str(tmp_path)]) == 0
    monkeypatch.setattr(cmd_test, "load_nlu_for", lambda model, threads, domain=None: nlu)
    assert main(["test", str(tmp_path / "conversation-m1.yaml")]) == 0
    assert "1 passed" in capsys.readouterr().out


def test_a_workbench_conversation_exports_with_its_domain_and_replays_green(tmp_path, capsys):
    """A chat on the workbench (its model, its scene) becomes a story that says `domain:
    workbench` and names the scene as the workbench's own, so it replays on any machine."""
    from dialog_agent.nlu.errors import CheckpointError

    try:
        nlu = load_one_thread_nlu(domain="workbench")
    except CheckpointError as error:
        pytest.skip(f"workbench NLU model not usable: {error}")
    console = Console(record=True, width=140, color_system=None)
    clock = Clock()
    session = ChatSession(console, demo_scene_path("drill_and_screwdrivers", nlu.domain), nlu,
                          make_clarifier("attribute", domain=nlu.domain), clock=clock,
                          store=ConversationStore(tmp_path / "chats.db"), conversation_id="w1")
    for wait, line in [(0.0, "/point 1 2"), (1.0, "hand me that screwdriver"), (1.5, "the red one")]:
        clock.now += wait
        session.handle(line)
    assert "carry #screwdriver" in console.export_text()
    assert main(["conversations", "export", "--store", str(tmp_path / "chats.db"),
                 "--stories", "w1", "--out", str(tmp_path)]) == 0
    story = yaml.safe_load((tmp_path / "conversation-w1.yaml").read_text(encoding="utf-8"))
    assert story["domain"] == "workbench" and story["scene"]["name"] == "drill_and_screwdrivers"
    capsys.readouterr()
    assert main(["test", str(tmp_path / "conversation-w1.yaml")]) == 0
    assert "1 passed" in capsys.readouterr().out


def test_a_kitchen_conversation_exports_without_a_domain(tmp_path):
    store_path = held_conversation(tmp_path)
    assert main(["conversations", "export", "--store", str(store_path), "--stories", "c1",
                 "--out", str(tmp_path / "out")]) == 0
    story = yaml.safe_load((tmp_path / "out" / "conversation-c1.yaml").read_text(encoding="utf-8"))
    assert "domain" not in story and story["scene"]["name"] == "kitchen_table"
