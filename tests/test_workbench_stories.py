"""The workbench domain's stories (stories/workbench/), under pytest: one test id per story.

Two runs of each, as tests/test_stories.py does for the kitchen:
- with the workbench model shipped in dialog_agent/domains/workbench/model/ (what
  `dialog-agent chat --domain workbench` gets), among them the two dialogs issue 24 is done
  with ("hand me that screwdriver" at two screwdrivers, "charge this" at the drill);
- with an oracle NLU that writes the right meaning of each query (below, by hand) and the
  workbench domain's decision, so the expectations are checked against DESIGN §3 and §5
  apart from the model.
"""
from __future__ import annotations

from pathlib import Path

import pytest

from one_thread_nlu import load_one_thread_nlu
from dialog_agent.domains import load_domain
from dialog_agent.nlu.base import MeaningNLU
from dialog_agent.nlu_io import parse_response
from dialog_agent.stories.loader import load_story
from dialog_agent.stories.runner import run_story

STORIES_DIR = Path(__file__).resolve().parents[1] / "stories" / "workbench"
STORY_FILES = sorted(STORIES_DIR.glob("*.yaml"))

# The meaning (DESIGN §3 model output) of every query in the workbench stories.
MEANINGS = {
    "hand me that screwdriver": "carry #screwdriver",
    "charge this": "charge #",
    "could you give me that?": "carry #",
    "pass me that tool": "carry #",
    "hand me the hammer": "carry #hammer",
    "charge the drill": "charge #drill",
    "give me the hammer": "carry #hammer",
    "put the pliers in the toolbox": "put #pliers, toolbox",
    "can you pass me the spanner?": "carry #spanner",
    "please open the drawer": "open drawer",
    "please open the toolbox": "open toolbox",
    "scan that box": "scan #box",
    "charge this battery": "charge #battery",
    "throw this away, it's dead": "throw #",
}


class OracleNLU(MeaningNLU):
    """The right meaning of every known query, rendered by the workbench decision."""

    domain = load_domain("workbench")

    def meaning(self, source) -> str:
        return MEANINGS[source.utterance]  # KeyError: add the new story's query above


@pytest.fixture(scope="module")
def workbench_nlu():
    return load_one_thread_nlu(domain="workbench")


@pytest.fixture(scope="module")
def clarifier_factory():
    from dialog_agent.stories.runner import default_clarifier_factory

    return default_clarifier_factory(load_domain("workbench"))


@pytest.mark.parametrize("path", STORY_FILES, ids=lambda p: p.stem)
def test_story_with_the_workbench_model(path, workbench_nlu, clarifier_factory):
    result = run_story(load_story(path), workbench_nlu, clarifier_factory)
    assert result.passed, f"{result.message()}\n{result.transcript()}"


@pytest.mark.parametrize("path", STORY_FILES, ids=lambda p: p.stem)
def test_story_expectations_follow_the_design(path, clarifier_factory):
    result = run_story(load_story(path), OracleNLU(), clarifier_factory)
    assert result.passed, f"{result.message()}\n{result.transcript()}"


def test_the_workbench_stories_cover_the_seven_responses_and_new_skills():
    stories = [load_story(path) for path in STORY_FILES]
    turns = [turn for story in stories for turn in story.turns]
    domain = load_domain("workbench")
    responses = {parse_response(t.expect.text, domain.response_templates()).key for t in turns
                 if t.expect.text and parse_response(t.expect.text, domain.response_templates())}
    assert responses == {"cannot_see_hint", "cannot_see_anything", "cannot_see_hint_but_one",
                         "only_see_list", "multiple_hint", "which_one_class", "point_or_describe"}
    calls = {t.expect.call for t in turns if t.expect.call}
    assert {"carry #screwdriver", "charge #drill"} <= calls
    assert {call.split(" ", 1)[0] for call in calls} >= {"carry", "charge", "put", "scan", "throw", "open"}
