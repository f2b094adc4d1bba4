"""`dialog-agent chat --debug`: after each turn the NLU source line, the meaning, the ranked
beam hypotheses with scores and verdicts, how one was chosen, the clarifier's cache before
and after, and the state transition; read from the manager's turn events.

The session tests use the real ranking over a scripted beam (tests/beam_fakes.py); the last
test runs the real command line in a child process (tests/chat_child.py)."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from rich.console import Console

from beam_fakes import BeamNLU
from dialog_agent.chat.session import ChatSession
from dialog_agent.clarifiers import make_clarifier
from dialog_agent.nlu.base import Choice, Verdict
from dialog_agent.nlu.beam import ScoredText
from dialog_agent.scenes import demo_scene_path

CHILD = Path(__file__).resolve().parent / "chat_child.py"
ROOT = Path(__file__).resolve().parents[1]


def session(debug: bool = True) -> tuple[ChatSession, Console]:
    console = Console(record=True, width=140, color_system=None)
    chat = ChatSession(console, demo_scene_path("kitchen_table"), BeamNLU(),
                       make_clarifier("attribute"), clock=lambda: 100.0, debug=debug)
    return chat, console


def test_the_ranking_reports_every_hypothesis_and_how_one_was_chosen():
    nlu = BeamNLU()
    prediction = nlu.predict_detailed(["yes | cup, cup | bring me that"])[0]
    assert (prediction.rank, prediction.choice) == (2, Choice.FIRST_FIT)
    verdicts = [(h.rank, h.text, h.score, h.verdict) for h in prediction.hypotheses]
    assert verdicts == [(0, "carry that", -0.2, Verdict.MISFIT),
                        (1, "carry carry #", -0.9, Verdict.GRAMMAR),
                        (2, "carry #", -1.1, Verdict.FITS),
                        (3, "take #", -2.0, Verdict.UNCHECKED)]
    assert prediction.hypotheses[0].detail == "content"
    nothing_fits = nlu._render("yes | cup | bring me that", [ScoredText("carry that", -0.1)])
    assert (nothing_fits.choice, nothing_fits.misfit) == (Choice.BEST_PARSING, "content")
    none_parses = nlu._render("yes | cup | bring me that", [ScoredText("carry carry #", -0.1)])
    assert none_parses.choice is Choice.NONE_PARSES and not none_parses.ok


def test_debug_shows_source_meaning_hypotheses_choice_and_state():
    chat, console = session()
    chat.handle("/point 3 4")
    console.export_text(clear=True)
    chat.handle("bring me that")
    shown = console.export_text(clear=True)
    assert "Which cup do you mean?" in shown
    assert "NLU source: yes | cup, cup | bring me that" in shown
    assert "meaning: carry #" in shown
    lines = [line.strip() for line in shown.splitlines()]
    assert "0    -0.200  carry that  (breaks the fit rule 'content')" in lines
    assert any(line.startswith("1    -0.900  carry carry #  (outside the meaning grammar")
               for line in lines)
    assert "> 2    -1.100  carry #  (fits the words)" in lines
    assert "3    -2.000  take #  (not checked)" in lines
    assert "chosen: hypothesis 2, the best one that fits the words" in lines
    assert "state: idle -> awaiting_clarification" in lines


def test_debug_shows_the_cache_before_and_after_the_clarifier():
    chat, console = session()
    chat.handle("/point 3 4")
    chat.handle("bring me that")
    console.export_text(clear=True)
    chat.handle("the green one")
    lines = [line.strip() for line in console.export_text(clear=True).splitlines()]
    assert 'clarifier attribute on "the green one": #3 cup, #4 cup -> #4 cup' in lines
    assert "NLU source: yes | cup | bring me that" in lines  # the original query, re-run
    assert "cache: #3 cup, #4 cup -> #4 cup" in lines
    assert "state: awaiting_clarification -> resolved (round 1/3)" in lines


def test_without_debug_nothing_extra_is_shown_and_no_request_runs_no_nlu():
    chat, console = session(debug=False)
    chat.handle("bring me that")
    assert "NLU source" not in console.export_text(clear=True)
    chat, console = session()
    chat.handle("what a lovely day")
    shown = console.export_text(clear=True)
    assert "the NLU did not run" in shown and "NLU source" not in shown


def test_chat_debug_on_the_command_line(tmp_path):
    """The real `dialog-agent chat --debug` reading piped lines (a stand-in NLU that gives
    its meaning without a beam)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), OMP_NUM_THREADS="1", COLUMNS="200")
    done = subprocess.run(
        [sys.executable, str(CHILD), "5", "chat", "--debug", "--image-protocol", "none",
         "--picture-dir", str(tmp_path)],
        input="/point 3 4\nbring me that\nthe green one\n", capture_output=True, text=True,
        env=env, cwd=tmp_path, timeout=120)
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert "NLU source: yes | cup, cup | bring me that" in out
    assert "chosen: the meaning this stand-in NLU was given (no beam)" in out
    assert "state: idle -> awaiting_clarification" in out
    assert "cache: #3 cup, #4 cup -> #4 cup" in out
    assert "state: awaiting_clarification -> resolved (round 1/3)" in out
