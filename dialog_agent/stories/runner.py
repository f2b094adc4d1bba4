"""Run a story against the real dialog manager, on a fake clock, and check every turn.

The scene's own pointing is the perception event at t = 0; each `point:` turn is handed to
the scripted timeline (TimelineProvider) when the runner reaches it, at the time the
`after:` fields add up to. Events therefore apply in the story's order even when several
turns share one clock time: a later gesture never reaches an earlier utterance. The
manager's clock is a FakeClock the runner advances, so "1.5 s after the question" is exact
and a story runs in milliseconds. Only the NLU is injected: tests pass a fake one, the
`dialog-agent test` command and tests/test_stories.py the embedded model.
"""
from __future__ import annotations

import dataclasses
import time
from typing import Any, Callable

from dialog_agent.nlu.base import NLU
from dialog_agent.stories.model import Story
from dialog_agent.stories.results import (
    ERROR,
    FAILED,
    PASSED,
    Reply,
    StoryResult,
    TurnOutcome,
    check_expectation,
)

ClarifierFactory = Callable[[str], Any]


class FakeClock:
    """A clock that only moves when told to: `clock()` reads it, `advance(s)` moves it."""

    def __init__(self, start: float = 0.0) -> None:
        self.now = float(start)

    def __call__(self) -> float:
        return self.now

    def advance(self, seconds: float) -> float:
        self.now += float(seconds)
        return self.now


def default_clarifier_factory(domain: Any = None) -> ClarifierFactory:
    """One clarifier per kind, made once (a CLIP model is expensive to build), reading the
    labels of `domain` (None: the kitchen)."""
    from dialog_agent.clarifiers import make_clarifier

    made: dict[str, Any] = {}

    def factory(kind: str) -> Any:
        if kind not in made:
            made[kind] = make_clarifier(kind=kind, domain=domain)
        return made[kind]

    return factory


def build_perception(story: Story) -> Any:
    """The story's scene (with its overrides) as a timeline holding only the scene's own
    pointing; the runner adds each point event when its turn comes (see `run_story`)."""
    from dialog_agent.perception.scene_file import load_scene
    from dialog_agent.perception.timeline import TimelineProvider

    scene = load_scene(story.scene.path, story.domain)
    if story.scene.pointed is not None or story.scene.pointing is not None:
        pointed = story.scene.pointed if story.scene.pointed is not None else scene.pointed
        pointing = story.scene.pointing if story.scene.pointing is not None else bool(pointed)
        scene = dataclasses.replace(scene, pointed=tuple(pointed), pointing=pointing)
    return TimelineProvider.from_scene(scene, initial_at=0.0)


def run_story(
    story: Story,
    nlu: NLU,
    clarifier_factory: ClarifierFactory | None = None,
) -> StoryResult:
    """Play the story turn by turn; stop at the first turn whose expectations break (the
    rest of a conversation that went wrong tells nothing)."""
    from dialog_agent.dialog.manager import DialogManager

    started = time.perf_counter()
    result = StoryResult(path=story.path, name=story.name, status=PASSED, story=story)
    try:
        served = getattr(nlu, "domain", None)
        if story.domain is not None and served is not None and served.name != story.domain.name:
            raise ValueError(f"the story is for the domain {story.domain.name}, the NLU serves "
                             f"{served.name}")
        clarifier = (clarifier_factory or default_clarifier_factory(story.domain or served))(story.config.clarifier)
        clock = FakeClock()
        perception = build_perception(story)
        manager = DialogManager(
            nlu, clarifier, perception, clock=clock,
            max_rounds=story.config.max_rounds,
            pointing_window_s=story.config.pointing_window_s,
            confirm=story.config.confirm,
        )
        cid = manager.start()
        for turn in story.turns:
            clock.advance(turn.after)
            if turn.user is not None:
                reply_turn = manager.say(cid, turn.user)
            else:
                assert turn.point is not None
                perception.add(clock(), turn.point.ids, turn.point.pointing)
                reply_turn = manager.poll(cid)
            reply = Reply.from_turn(reply_turn) if reply_turn is not None else None
            state = manager.state(cid).state
            state_name = str(getattr(state, "value", state))
            failures = tuple(check_expectation(turn.expect, reply, state_name))
            result.outcomes.append(TurnOutcome(turn=turn, at=clock(), reply=reply,
                                               state=state_name, failures=failures))
            if failures:
                result.status = FAILED
                break
    except Exception as error:  # a crash in a story is a result to report, not a traceback
        result.status = ERROR
        result.error = f"{story.path}: the run raised {type(error).__name__}: {error}"
    result.seconds = time.perf_counter() - started
    return result


def load_error_result(path: Any, message: str) -> StoryResult:
    """A story file that could not be loaded, as a result the report can list."""
    from pathlib import Path

    return StoryResult(path=Path(path), name=Path(path).stem, status=ERROR, error=message)
