"""`dialog-agent interactive`: after a robot reply `/correct REPLY` saves the conversation as
a story expecting the corrected reply and the corrected request as a training example in
the generator's JSONL format; the story replays green once the model reads it right.

The model is the keyword stand-in of tests/dialog_fakes.py: it reads "hand me that" as
`take #`, which the user corrects to `carry #apple`."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import yaml
from rich.console import Console

from cli import cmd_test
from cli.main import main
from dialog_fakes import FakeNLU
from dialog_agent.chat.interactive import InteractiveSession
from dialog_agent.chat.session import ChatSession
from dialog_agent.clarifiers import make_clarifier
from dialog_agent.scenes import demo_scene_path

CHILD = Path(__file__).resolve().parent / "chat_child.py"
ROOT = Path(__file__).resolve().parents[1]


def interactive(tmp_path: Path) -> tuple[InteractiveSession, Console]:
    console = Console(record=True, width=200, color_system=None)
    session = InteractiveSession(console, demo_scene_path("kitchen_table"), FakeNLU(),
                                 make_clarifier("attribute"), clock=lambda: 50.0,
                                 corrections_dir=tmp_path / "corrections")
    return session, console


def test_a_correction_saves_a_story_and_a_training_example(tmp_path, monkeypatch, capsys):
    session, console = interactive(tmp_path)
    session.handle("/point 1")
    session.handle("hand me that")
    assert "take #apple" in console.export_text(clear=True)
    first = session.cid
    session.handle("/correct carry #apple")
    shown = console.export_text(clear=True)
    story_path = tmp_path / "corrections" / f"corrected-{first}-1.yaml"
    assert f"Saved the corrected conversation as a story: {story_path}" in shown
    assert "yes | apple | hand me that -> carry #" in shown
    assert session.cid != first  # the chat goes on in a new conversation

    story = yaml.safe_load(story_path.read_text(encoding="utf-8"))
    last = story["turns"][-1]
    assert last == {"user": "hand me that", "expect_call": "carry #apple", "expect_grounded": 1}
    lines = (tmp_path / "corrections" / "corrections.jsonl").read_text(encoding="utf-8").splitlines()
    example = json.loads(lines[0])
    assert (example["source"], example["meaning"], example["target"], example["category"]) == (
        "yes | apple | hand me that", "carry #", "carry #apple", "api_one_point")
    from training.data import read_jsonl

    assert read_jsonl(tmp_path / "corrections" / "corrections.jsonl")[0].meaning == "carry #"

    # The story fails with the model that made the mistake and passes with one that learnt it.
    monkeypatch.setattr(cmd_test, "load_nlu_for", lambda model, threads, domain=None: FakeNLU())
    assert main(["test", str(story_path)]) != 0
    learnt = FakeNLU({"yes | apple | hand me that": "carry #"})
    monkeypatch.setattr(cmd_test, "load_nlu_for", lambda model, threads, domain=None: learnt)
    capsys.readouterr()
    assert main(["test", str(story_path)]) == 0


def test_a_corrected_question_and_a_second_correction(tmp_path):
    session, console = interactive(tmp_path)
    session.handle("/point 3 4")
    session.handle("bring me that cup")  # "I see multiple cups. Which cup do you mean?"
    first = session.cid
    session.handle("/correct Which cup do you mean?")
    session.handle("/point 3")
    session.handle("bring me that cup")
    second = session.cid
    session.handle("/correct carry #cup")  # the reply was right: still a story and an example
    folder = tmp_path / "corrections"
    assert sorted(p.name for p in folder.glob("*.yaml")) == sorted(
        [f"corrected-{first}-1.yaml", f"corrected-{second}-1.yaml"])
    examples = [json.loads(line) for line in (folder / "corrections.jsonl").read_text().splitlines()]
    assert [(e["target"], e["template"]) for e in examples] == [
        ("Which cup do you mean?", "which_one_class"), ("carry #cup", None)]
    story = yaml.safe_load((folder / f"corrected-{first}-1.yaml").read_text(encoding="utf-8"))
    assert story["turns"][-1]["expect"] == "Which cup do you mean?"


def test_correct_needs_a_reply_an_argument_and_the_interactive_command(tmp_path):
    session, console = interactive(tmp_path)
    session.handle("/correct carry #cup")
    assert "There is no robot reply to correct yet." in console.export_text(clear=True)
    session.handle("/correct")
    assert "Usage: /correct API_CALL | REPLY" in console.export_text(clear=True)
    session.handle("what a lovely day")
    session.handle("/correct You're welcome.")
    shown = console.export_text(clear=True)
    assert "No NLU reading in that turn to learn from: only the story is saved." in shown
    console = Console(record=True, width=200, color_system=None)
    chat = ChatSession(console, demo_scene_path("kitchen_table"), FakeNLU(),
                       make_clarifier("attribute"))
    chat.handle("/correct carry #cup")
    assert "Unknown command /correct" in console.export_text()


def test_interactive_on_the_command_line(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(ROOT), OMP_NUM_THREADS="1", COLUMNS="200")
    done = subprocess.run(
        [sys.executable, str(CHILD), "5", "interactive", "--out", "fixes", "--image-protocol",
         "none", "--picture-dir", str(tmp_path)],
        input="/point 1\nhand me that\n/correct carry #apple\n", capture_output=True,
        text=True, env=env, cwd=tmp_path, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "/correct API_CALL | REPLY says what it should have answered" in done.stdout
    assert "Added a training example to fixes/corrections.jsonl" in done.stdout
    assert len(list((tmp_path / "fixes").glob("corrected-*-1.yaml"))) == 1
