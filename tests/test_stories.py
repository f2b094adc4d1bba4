"""Every shipped story in stories/, under pytest: one test id per story file.

Two runs of each story:
- with the embedded NLU model (the product: what a user of `dialog-agent chat` gets);
- with an oracle NLU that writes the correct *meaning* of each utterance (listed below,
  by hand, the way the dataset generator would label it) and the real DESIGN §3 decision.
  That run checks that the story's expectations are what DESIGN §3/§5 prescribe for the
  real manager and clarifier, so a failure of the first run points at the model, not at
  the story.
"""
from __future__ import annotations

from pathlib import Path

import pytest

from one_thread_nlu import load_one_thread_nlu
from dialog_agent.nlu.base import MeaningNLU
from dialog_agent.nlu_io import parse_response
from dialog_agent.paths import EMBEDDED_NLU_DIR
from dialog_agent.stories.loader import load_story
from dialog_agent.stories.runner import run_story

STORIES_DIR = Path(__file__).resolve().parents[1] / "stories"
STORY_FILES = sorted(STORIES_DIR.glob("*.yaml"))

# The meaning (DESIGN §3 model output) of every query in the shipped stories.
MEANINGS = {
    "could you hand me that?": "carry #",
    "please bring me the banana": "carry #banana",
    "can you pass me that apple?": "carry #apple",
    "give me that": "carry #",
    "could you give me this apple?": "carry #apple",
    "bring me that cup please": "carry #cup",
    "hand me that cup": "carry #cup",
    "robot, bring me that": "carry #",
    "give me this": "carry #",
    "could you pass me that fruit?": "carry #",
    "can you bring me that?": "carry #",
    "bring me that one": "carry #",
    "please open the fridge": "open fridge",
    "could you wash the knife?": "wash knife",
    "put the apple in the bowl": "insert apple, bowl",
    "please put this in the bowl": "insert #, bowl",
    "could you pour the milk into that?": "pour milk, #",
    "put the apple in that bowl": "insert apple, #bowl",
    "could you fetch me that mug?": "carry #mug",
    "hand me that mug please": "carry #mug",
    "please wash that bowl": "wash #bowl",
    "hand me that knife": "carry #knife",
    "and now bring me that bottle": "carry #bottle",
    "can you pass me my phone?": "carry #phone",
    "get me that": "carry #",
    "bring me the cup": "carry #cup",
    "could you cut this orange for me?": "cut #orange",
    "please bring me that": "carry #",
    "bring me that": "carry #",
    "can you bring me that bottle?": "carry #bottle",
    "give me the banana": "carry #banana",
    "could you bring me that?": "carry #",
    "could you pass me the green cup?": "carry #green cup",
    "hand me the one on the right": "carry #",
    "please give me the largest bowl": "carry #largest bowl",
    "get me the first bowl": "carry #first bowl",
    "wash the white bowl": "wash #white bowl",
    "fetch me the red cup": "carry #red cup",
    "put the banana in the white bowl": "insert banana, #white bowl",
    "bring me the left cup": "carry #left cup",
    "place this in the bowl": "insert #, bowl",
    "put this apple in the bowl": "insert #apple, bowl",
    "could you put this into the bowl?": "insert #, bowl",
    "put this in the bowl": "insert #, bowl",
    # issue 22: new requests mid-question, pointing words without a gesture, reasons and
    # coordinated requests (each part is a query of its own).
    "please open the fridge": "open fridge",
    "chuck that apple in the bin": "throw #apple, bin",
    "toss this": "throw #",
    "clean this thing": "wash #",
    "pass me the scissors": "carry #scissors",
    "can you hand me the scissors?": "carry #scissors",
    "give me the fork": "carry fork",
    "give me the knife": "carry knife",
    "put the banana in the bowl": "insert banana, bowl",
    "put the apple in the bowl": "insert apple, bowl",
    "wash that knife": "wash #knife",
    "put the knife away": "put #knife",
    "bring me those cups": "carry #cups",
    "give me the green one": "carry #green",
    "wash the green cup": "wash #green cup",
    "put the cup in the sink": "insert #cup, sink",
    "hand me the scissors": "carry #scissors",
}


class OracleNLU(MeaningNLU):
    """The right meaning for every known query, decided by the real decision."""

    def meaning(self, source) -> str:
        return MEANINGS[source.utterance]  # KeyError: add the new story's query above


def embedded_model_built() -> bool:
    return (EMBEDDED_NLU_DIR / "model.safetensors").is_file()


@pytest.fixture(scope="module")
def embedded_nlu():
    if not embedded_model_built():
        pytest.skip("embedded NLU model not built yet")
    return load_one_thread_nlu()


@pytest.fixture(scope="module")
def clarifier_factory():
    from dialog_agent.stories.runner import default_clarifier_factory

    return default_clarifier_factory()


@pytest.mark.parametrize("path", STORY_FILES, ids=lambda p: p.stem)
def test_story_with_the_embedded_nlu(path, embedded_nlu, clarifier_factory):
    result = run_story(load_story(path), embedded_nlu, clarifier_factory)
    assert result.passed, f"{result.message()}\n{result.transcript()}"


@pytest.mark.parametrize("path", STORY_FILES, ids=lambda p: p.stem)
def test_story_expectations_follow_the_design(path, clarifier_factory):
    result = run_story(load_story(path), OracleNLU(), clarifier_factory)
    assert result.passed, f"{result.message()}\n{result.transcript()}"


def test_the_shipped_stories_cover_the_dialog():
    """At least 20 stories; every DESIGN §3 response, both clarification routes, a late
    gesture, the round limit, p = no, both two-entity slots and confirmation yes/no."""
    stories = [load_story(path) for path in STORY_FILES]
    assert len(stories) >= 20
    turns = [(story, turn) for story in stories for turn in story.turns]
    responses = {parse_response(t.expect.text).key for _, t in turns
                 if t.expect.text and parse_response(t.expect.text)}
    assert responses == {"cannot_see_hint", "cannot_see_anything", "cannot_see_hint_but_one",
                         "only_see_list", "multiple_hint", "which_one_class", "point_or_describe"}
    calls = {t.expect.call for _, t in turns if t.expect.call}
    assert any(c.split(" ", 1)[1].startswith("#") and "," in c for c in calls)  # "#x, y"
    assert any(", #" in c for c in calls)  # "x, #y"
    assert any("#" not in c for c in calls)  # p = no
    assert any(t.point and 0 < t.after <= s.config.pointing_window_s and t.expect.call
               for s, t in turns)
    assert any(t.point and t.after > s.config.pointing_window_s and t.expect.kind == "none"
               for s, t in turns)
    assert any(t.expect.state == "gave_up" and not s.config.confirm for s, t in turns)
    confirm_answers = [t.user.lower() for s, t in turns if s.config.confirm and t.user]
    assert any(a.startswith("yes") for a in confirm_answers)
    assert any(a.startswith("no") for a in confirm_answers)
