"""What a dialog story is, as plain data: a scene, a configuration and a list of turns.

A story is a scripted conversation with expectations (a dialog test). The loader builds these
objects from YAML and checks every field, so the runner can trust them; keeping them free of
YAML details lets tests build stories directly in code.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from dialog_agent.clarifiers import CLARIFIER_KINDS, ClarifierKind
from dialog_agent.dialog.state import DialogSettings, DialogState, TurnKind

_DEFAULTS = DialogSettings()
# The values `expect_kind` accepts: Turn kinds of the dialog manager, plus "none" for a
# perception event the manager does not answer.
NO_REPLY = "none"
TURN_KINDS = tuple(kind.value for kind in TurnKind) + (NO_REPLY,)
# The values `expect_state` accepts (DialogState names, lower case).
DIALOG_STATES = tuple(state.value for state in DialogState)
CLARIFIERS = CLARIFIER_KINDS


@dataclass(frozen=True)
class SceneSpec:
    """The scene a story plays in, and the pointing it starts with (None: as in the file)."""

    path: Path
    name: str
    pointed: tuple[int, ...] | None = None
    pointing: bool | None = None


@dataclass(frozen=True)
class StoryConfig:
    """Dialog manager settings for one story (DESIGN §5 defaults)."""

    max_rounds: int = _DEFAULTS.max_rounds
    confirm: bool = _DEFAULTS.confirm
    clarifier: str = ClarifierKind.ATTRIBUTE.value
    pointing_window_s: float = _DEFAULTS.pointing_window_s


@dataclass(frozen=True)
class PointEvent:
    """A simulated pointing gesture: `pointing` False is "no gesture" (p = no); True with
    no ids is a gesture that hits nothing (p = yes, no candidates)."""

    pointing: bool
    ids: tuple[int, ...] = ()

    def describe(self) -> str:
        if not self.pointing:
            return "point: none"
        return f"point: [{', '.join(str(i) for i in self.ids)}]"


# `expect_grounded: none` must be told apart from "not given".
NO_OBJECT = "none"


@dataclass(frozen=True)
class Expectation:
    """What the reply to a turn must be; None fields are not checked."""

    text: str | None = None  # the exact sentence / call string the system says
    call: str | None = None  # the API call (only an api_call turn passes)
    grounded: int | str | None = None  # object id of the `#` argument, or NO_OBJECT
    state: str | None = None  # the conversation's state after the turn
    kind: str | None = None  # the Turn kind, "none" for no reply
    note: str | None = None  # the sentence said before the reply ("I drop the question ...")
    calls: tuple[str, ...] | None = None  # every API call of the reply, in order

    def is_empty(self) -> bool:
        return all(v is None for v in (self.text, self.call, self.grounded, self.state, self.kind,
                                       self.note, self.calls))


@dataclass(frozen=True)
class StoryTurn:
    """One step: the user says something or perception reports a gesture, `after` seconds
    (on the story's clock) after the previous step; then the expectations are checked."""

    index: int  # 0-based position in `turns`
    line: int  # line in the story file (1-based; 0 when built in code)
    after: float = 0.0
    user: str | None = None
    point: PointEvent | None = None
    expect: Expectation = field(default_factory=Expectation)

    def describe(self) -> str:
        if self.user is not None:
            return f'user: "{self.user}"'
        assert self.point is not None
        return self.point.describe()


@dataclass(frozen=True)
class Story:
    name: str
    path: Path
    scene: SceneSpec
    config: StoryConfig
    turns: tuple[StoryTurn, ...]
    description: str = ""
    domain: Any = None  # the Domain the story says it is for (`domain:`), None: any / the kitchen

    @property
    def test_id(self) -> str:
        """A stable id for reports and pytest: the file stem."""
        return self.path.stem
