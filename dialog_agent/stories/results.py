"""What running a story produced: per-turn replies and the expectations they broke.

Kept apart from the runner so the rich report and the JUnit writer depend on plain data
only (and tests can build results without a dialog manager).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from dialog_agent.stories.model import NO_OBJECT, Expectation, Story, StoryTurn

PASSED = "passed"
FAILED = "failed"
ERROR = "error"  # the story could not be loaded or the run raised


@dataclass(frozen=True)
class Reply:
    """The part of a dialog-manager Turn a story can check (None: no reply)."""

    kind: str
    text: str
    call: str | None = None
    grounded_id: int | None = None
    grounded_label: str | None = None
    grounded_bbox: tuple[float, ...] | None = None
    note: str | None = None
    calls: tuple[str, ...] = ()

    @classmethod
    def from_turn(cls, turn: Any) -> "Reply":
        grounded = getattr(turn, "grounded", None)
        api_call = getattr(turn, "api_call", None)
        return cls(
            kind=str(turn.kind),
            text=str(turn.text),
            call=api_call.format() if api_call is not None else None,
            grounded_id=grounded.id if grounded is not None else None,
            grounded_label=grounded.label if grounded is not None else None,
            grounded_bbox=tuple(grounded.bbox) if grounded is not None else None,
            note=getattr(turn, "note", None),
            calls=tuple(call.format() for call in getattr(turn, "calls", ())),
        )

    def describe(self) -> str:
        said = f"[note] {self.note} " if self.note else ""
        earlier = "".join(f"{call}; " for call in self.calls[:-1]) if self.kind == "api_call" \
            else "".join(f"{call}; " for call in self.calls)
        if self.kind == "api_call":
            where = f" -> #{self.grounded_id} {self.grounded_label}" if self.grounded_id is not None else ""
            return f"{said}{earlier}{self.call or self.text}{where}"
        return f"{said}{earlier}[{self.kind}] {self.text}"


def check_expectation(expect: Expectation, reply: Reply | None, state: str) -> list[str]:
    """Every expectation the reply breaks, one readable line each (empty: all hold)."""
    failures: list[str] = []
    got = "no reply" if reply is None else f"{reply.kind} {reply.text!r}"
    if expect.kind is not None:
        actual_kind = "none" if reply is None else reply.kind
        if actual_kind != expect.kind:
            failures.append(f"expect_kind: expected {expect.kind}, got {got}")
    if expect.text is not None and (reply is None or reply.text != expect.text):
        failures.append(f"expect: expected {expect.text!r}, got {got}")
    if expect.call is not None:
        if reply is None or reply.kind != "api_call":
            failures.append(f"expect_call: expected the API call {expect.call!r}, got {got}")
        elif (reply.call or reply.text) != expect.call:
            failures.append(f"expect_call: expected {expect.call!r}, got {reply.call or reply.text!r}")
    if expect.grounded is not None:
        actual_id = reply.grounded_id if reply is not None else None
        if expect.grounded == NO_OBJECT:
            if actual_id is not None:
                failures.append(f"expect_grounded: expected no grounded object, got #{actual_id}")
        elif actual_id != expect.grounded:
            actual = f"#{actual_id} {reply.grounded_label}" if actual_id is not None else "none"
            failures.append(f"expect_grounded: expected object #{expect.grounded}, got {actual}")
    if expect.note is not None and (reply is None or reply.note != expect.note):
        failures.append(f"expect_note: expected {expect.note!r}, got "
                        f"{reply.note if reply is not None else None!r}")
    if expect.calls is not None and (reply is None or reply.calls != expect.calls):
        failures.append(f"expect_calls: expected {list(expect.calls)}, got "
                        f"{list(reply.calls) if reply is not None else []}")
    if expect.state is not None and state != expect.state:
        failures.append(f"expect_state: expected {expect.state}, got {state}")
    return failures


@dataclass(frozen=True)
class TurnOutcome:
    turn: StoryTurn
    at: float  # story clock when the turn happened
    reply: Reply | None
    state: str
    failures: tuple[str, ...] = ()


@dataclass
class StoryResult:
    path: Path
    name: str
    status: str
    outcomes: list[TurnOutcome] = field(default_factory=list)
    error: str | None = None
    seconds: float = 0.0
    story: Story | None = None

    @property
    def test_id(self) -> str:
        return self.path.stem

    @property
    def passed(self) -> bool:
        return self.status == PASSED

    def message(self) -> str:
        """One line: why the story did not pass (empty when it passed)."""
        if self.error:
            return self.error
        for outcome in self.outcomes:
            if outcome.failures:
                line = f", line {outcome.turn.line}" if outcome.turn.line else ""
                return (f"turn {outcome.turn.index + 1}{line} ({outcome.turn.describe()}): "
                        + "; ".join(outcome.failures))
        return ""

    def transcript(self) -> str:
        """The conversation as it ran, for a failure report."""
        lines = []
        for outcome in self.outcomes:
            mark = "FAIL " if outcome.failures else "     "
            lines.append(f"{mark}t={outcome.at:5.2f}s  {outcome.turn.describe()}")
            reply = outcome.reply.describe() if outcome.reply else "(no reply)"
            lines.append(f"{'':5}          robot: {reply}   [{outcome.state}]")
            for failure in outcome.failures:
                lines.append(f"{'':5}          !! {failure}")
        return "\n".join(lines)
