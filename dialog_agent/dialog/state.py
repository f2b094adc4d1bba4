"""What the dialog manager remembers about a conversation, as plain JSON-ready data.

Everything here is a dataclass with `to_dict`/`from_dict`, so a conversation can be saved
to SQLite, exported as JSON and reloaded to continue exactly where it stopped. Which
transition to make is decided by the dialog steps (`dialog_agent.dialog.steps`);
`ConversationState` makes it: its methods are the one writer of each of its fields.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Any, Iterable, Sequence

from dialog_agent.cache import SeenObject, PointingCache
from dialog_agent.nlu_io import ANY_VERB, ApiCall, parse_meaning


class _Names(str, Enum):
    """A `str` enum that prints as its value, so it serialises and formats as its name."""

    def __str__(self) -> str:
        return str(self.value)

    def __format__(self, spec: str) -> str:
        return format(str(self.value), spec)


class DialogState(_Names):
    """Where a conversation stands (DESIGN §5)."""

    IDLE = "idle"  # waiting for a query
    AWAITING_CLARIFICATION = "awaiting_clarification"  # a follow-up question was asked
    AWAITING_CONFIRMATION = "awaiting_confirmation"  # "Do you mean the red cup?" was asked
    RESOLVED = "resolved"  # an API call came out; the next utterance is a new query
    GAVE_UP = "gave_up"  # the round limit was reached; the next utterance is a new query

    @property
    def awaiting(self) -> bool:
        """Is a question open (the next utterance answers it)?"""
        return self in (DialogState.AWAITING_CLARIFICATION, DialogState.AWAITING_CONFIRMATION)


class TurnKind(_Names):
    """What a Turn is (see `Turn`)."""

    API_CALL = "api_call"
    QUESTION = "question"
    CONFIRMATION = "confirmation"
    GAVE_UP = "gave_up"
    INFO = "info"


class EventKind(_Names):
    """The kinds of lines in the per-conversation log (Event.kind)."""

    USER_SAID = "user_said"
    PERCEPTION = "perception"
    NLU_RAN = "nlu"
    CLARIFIER_KEPT = "clarifier"
    MALFORMED_NLU = "malformed_nlu"
    SYSTEM_SAID = "system_said"
    RESET = "reset"
    OUT_OF_SCOPE = "out_of_scope"  # no request in the utterance: not sent to the NLU
    SESSION = "session"  # the scene and settings it is held in (dialog.held_in)
    UTTERANCE_PARTS = "parts"  # the requests and reasons an utterance was read as


USER_SAID = EventKind.USER_SAID
PERCEPTION = EventKind.PERCEPTION
NLU_RAN = EventKind.NLU_RAN
CLARIFIER_KEPT = EventKind.CLARIFIER_KEPT
MALFORMED_NLU = EventKind.MALFORMED_NLU
SYSTEM_SAID = EventKind.SYSTEM_SAID
RESET = EventKind.RESET


@dataclass(frozen=True)
class DialogSettings:
    """The dialog manager's settings and their defaults (DESIGN §5), declared once: the
    manager, the chat, the stories and the CLI all start from these."""

    max_rounds: int = 3  # clarification rounds before the robot gives up
    pointing_window_s: float = 3.0  # seconds after a question in which a gesture answers it
    confirm: bool = False  # ask "Do you mean the red cup?" before a grounded call

    def problems(self) -> list[tuple[str, str]]:
        """(field, what is wrong) for each bad value; empty when the settings are usable."""
        found = []
        if isinstance(self.max_rounds, bool) or not isinstance(self.max_rounds, int) \
                or self.max_rounds < 1:
            found.append(("max_rounds", "expected a whole number >= 1"))
        if isinstance(self.pointing_window_s, bool) or not isinstance(
                self.pointing_window_s, (int, float)) or not self.pointing_window_s > 0:
            found.append(("pointing_window_s", "expected a number of seconds > 0"))
        return found


@dataclass
class Event:
    """One line of the conversation log: when (manager clock), what kind, and its details."""

    at: float
    kind: str
    data: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {"at": self.at, "kind": str(self.kind), "data": self.data}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "Event":
        return cls(at=float(data["at"]), kind=str(data["kind"]), data=dict(data.get("data") or {}))


@dataclass
class Turn:
    """What the system answers to one utterance or pointing update.

    kind (TurnKind): API_CALL (text is the call, `grounded` the `#` object), QUESTION (a
    follow-up question or the generic one after malformed NLU output), CONFIRMATION ("Do you
    mean the red cup?"), GAVE_UP (round limit) or INFO (e.g. an empty utterance).
    """

    kind: TurnKind
    text: str
    state: DialogState
    api_call: ApiCall | None = None
    grounded: SeenObject | None = None
    nlu_output: str | None = None
    malformed: bool = False
    # The scene object the call's other argument names ("the bowl" of "put this in the
    # bowl"), when exactly one is visible: extra information, the call string is unchanged.
    second: SeenObject | None = None
    # A sentence said before `text` ("I drop the question about the cup."), or None.
    note: str | None = None
    # The API-call turns that went out earlier in this same reply, in order ("give me the
    # fork and the knife": `carry #fork` here, this turn `carry #knife`).
    before: tuple["Turn", ...] = ()

    @property
    def calls(self) -> list[ApiCall]:
        """Every API call of this reply, in the order the executive gets them."""
        earlier = [t.api_call for t in self.before if t.api_call is not None]
        return earlier + ([self.api_call] if self.api_call is not None else [])

    def to_dict(self) -> dict[str, Any]:
        return {
            "kind": TurnKind(self.kind).value,
            "text": self.text,
            "state": self.state.value,
            "api_call": self.api_call.format() if self.api_call else None,
            "grounded": self.grounded.to_dict() if self.grounded else None,
            "nlu_output": self.nlu_output,
            "malformed": self.malformed,
            "second": self.second.to_dict() if self.second else None,
            "note": self.note,
            "before": [turn.to_dict() for turn in self.before],
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "Turn":
        return cls(
            kind=TurnKind(data["kind"]),
            text=str(data["text"]),
            state=DialogState(data["state"]),
            api_call=parse_meaning(data["api_call"], ANY_VERB) if data.get("api_call") else None,
            grounded=SeenObject.from_dict(data["grounded"]) if data.get("grounded") else None,
            nlu_output=data.get("nlu_output"),
            malformed=bool(data.get("malformed", False)),
            second=SeenObject.from_dict(data["second"]) if data.get("second") else None,
            note=data.get("note"),
            before=tuple(Turn.from_dict(t) for t in data.get("before") or ()),
        )


@dataclass
class PendingConfirmation:
    """A grounded call held back until the user says yes ("Do you mean the red cup?").

    `rejected` are the ids the user said no to, so "no" can move on to the next candidate.
    """

    call: ApiCall
    candidate: SeenObject
    nlu_output: str
    rejected: list[int] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return {
            "call": self.call.format(),
            "candidate": self.candidate.to_dict(),
            "nlu_output": self.nlu_output,
            "rejected": list(self.rejected),
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "PendingConfirmation":
        return cls(
            call=parse_meaning(data["call"], ANY_VERB),
            candidate=SeenObject.from_dict(data["candidate"]),
            nlu_output=str(data.get("nlu_output", "")),
            rejected=[int(i) for i in data.get("rejected", [])],
        )


@dataclass
class SecondObject:
    """A grounded call whose other argument names several visible objects ("put this in
    the bowl" with two bowls): held until the user says which one. `slot` is the argument's
    position in `call`; `candidates` the objects it may name (narrowed by each answer)."""

    call: ApiCall
    grounded: SeenObject | None
    nlu_output: str
    slot: int
    candidates: list[SeenObject]
    rejected: list[int] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return {
            "call": self.call.format(),
            "grounded": self.grounded.to_dict() if self.grounded else None,
            "nlu_output": self.nlu_output,
            "slot": self.slot,
            "candidates": [entry.to_dict() for entry in self.candidates],
            "rejected": list(self.rejected),
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "SecondObject":
        return cls(
            call=parse_meaning(data["call"], ANY_VERB),
            grounded=SeenObject.from_dict(data["grounded"]) if data.get("grounded") else None,
            nlu_output=str(data.get("nlu_output", "")),
            slot=int(data["slot"]),
            candidates=[SeenObject.from_dict(e) for e in data.get("candidates", [])],
            rejected=[int(i) for i in data.get("rejected", [])],
        )


@dataclass
class ConversationState:
    """Everything about one conversation (DESIGN §5).

    `cache` is what the NLU reads (narrowed by the clarifier); `gesture` is the last pointing
    gesture as perception reported it, kept unfiltered so that a "no" to a confirmation can
    move on to the next candidate. `question_at` is when the last follow-up question was
    asked (manager clock), for the pointing window. `resolved` is the last grounded call
    that went out (so "no, the other one" can move on from it); `second` a call waiting for
    the user to say which object its other argument means.
    """

    id: str
    state: DialogState = DialogState.IDLE
    original_query: str | None = None
    last_response: str | None = None
    cache: PointingCache = field(default_factory=PointingCache)
    gesture: PointingCache = field(default_factory=PointingCache)
    rounds: int = 0
    question_at: float | None = None
    asked_among: int = 0  # how many candidates the last question was about
    pending: PendingConfirmation | None = None
    resolved: PendingConfirmation | None = None
    second: SecondObject | None = None
    # The parts of a request still to do after this one ("... and the knife"), in order.
    queued: list[str] = field(default_factory=list)
    events: list[Event] = field(default_factory=list)
    turns: list[Turn] = field(default_factory=list)
    created_at: float = 0.0

    # ------------------------------------------------------------ transitions
    # The manager and the steps change a conversation only through these methods.

    def clear_query(self, state: DialogState) -> None:
        """The one reset of the query state: no open question, rounds or held candidate,
        and the cache back to the whole gesture (unfiltered)."""
        self.state = state
        self.rounds = 0
        self.pending = None
        self.resolved = None
        self.second = None
        self.question_at = None
        self.cache = self.gesture.copy()

    def begin_query(self, utterance: str, later: Sequence[str] = ()) -> None:
        """A new request: the query state reset, `utterance` the query the NLU reads and
        `later` the parts of the same request to do after it."""
        self.clear_query(self.state)
        self.original_query = utterance
        self.queued = list(later)

    def next_part(self) -> str:
        """The next queued part of the request becomes the query (the rest stays queued)."""
        part, *rest = self.queued
        self.begin_query(part, rest)
        return part

    def drop_query(self, said: str) -> None:
        """The request is dropped (cancel, no other candidate): IDLE, having said `said`."""
        self.clear_query(DialogState.IDLE)
        self.last_response = said
        self.queued = []

    def drop_parts(self) -> list[str]:
        """The queued parts are given up (the part before them did not go out); returned."""
        dropped, self.queued = self.queued, []
        return dropped

    def forget(self) -> None:
        """Back to the start (`reset`): no query, nothing said; the gesture stays."""
        self.clear_query(DialogState.IDLE)
        self.original_query = None
        self.last_response = None
        self.queued = []

    def see(self, gesture: PointingCache) -> None:
        """A new gesture: it becomes the cache the NLU reads (unfiltered)."""
        self.gesture = gesture
        self.cache = gesture.copy()

    def seen_again(self, at: float) -> None:
        """The same gesture reported again at `at` (the narrowed cache stays)."""
        self.gesture.updated_at = at

    def narrow(self, ids: Iterable[int]) -> None:
        """Keep only these candidates in the cache (what a clarifier or the request chose)."""
        self.cache.keep(ids)

    def next_round(self) -> None:
        """One more clarification round (an answer or a better gesture)."""
        self.rounds += 1

    def restart_rounds(self) -> None:
        """A new question about another thing (a corrected or second object) starts at 0."""
        self.rounds = 0

    def drop_pending(self) -> None:
        """A new gesture replaces a candidate awaiting confirmation."""
        self.pending = None

    def ask(self, question: str, at: float) -> None:
        """A follow-up question asked at `at` about the candidates now in the cache."""
        self.state = DialogState.AWAITING_CLARIFICATION
        self.question_at = at
        self.last_response = question
        self.asked_among = len(self.cache.entries)

    def ask_again(self, at: float) -> None:
        """The open question asked once more (the answer did not settle it)."""
        self.question_at = at

    def ask_confirmation(self, pending: PendingConfirmation, question: str, at: float) -> None:
        """"Do you mean the red cup?" asked at `at`, `pending` held until the answer."""
        self.pending = pending
        self.state = DialogState.AWAITING_CONFIRMATION
        self.question_at = at
        self.last_response = question

    def hold_second(self, second: SecondObject) -> None:
        """A call held until the user says which object its other argument means."""
        self.second = second
        self.rounds = 0

    def narrow_second(self, candidates: list[SeenObject], question: str) -> None:
        """An answer narrowed the objects the held call's other argument may mean."""
        assert self.second is not None
        self.second.candidates = candidates
        self.last_response = question

    def resolve(self, call: ApiCall, grounded: SeenObject | None, output: str,
                rejected: Sequence[int] = ()) -> None:
        """The call went out; kept (when grounded) so "no, the other one" can move on."""
        self._close_question(DialogState.RESOLVED, call.format())
        self.resolved = (PendingConfirmation(call, grounded, output, list(rejected))
                         if grounded is not None else None)

    def give_up(self, said: str) -> None:
        """The round limit (or the candidates) ran out: GAVE_UP, having said `said`."""
        self._close_question(DialogState.GAVE_UP, said)

    def refuse_output(self, said: str) -> None:
        """The NLU output broke the grammar: IDLE, so the next utterance is a new query."""
        self._close_question(DialogState.IDLE, said)

    def _close_question(self, state: DialogState, said: str) -> None:
        self.state = state
        self.pending = None
        self.second = None
        self.question_at = None
        self.last_response = said

    def log(self, event: Event) -> None:
        """One more line of the event log."""
        self.events.append(event)

    def record(self, turn: Turn) -> None:
        """One more answer of the system."""
        self.turns.append(turn)

    # ------------------------------------------------------------ JSON

    def to_dict(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "state": self.state.value,
            "original_query": self.original_query,
            "last_response": self.last_response,
            "cache": self.cache.to_dict(),
            "gesture": self.gesture.to_dict(),
            "rounds": self.rounds,
            "question_at": self.question_at,
            "asked_among": self.asked_among,
            "pending": self.pending.to_dict() if self.pending else None,
            "resolved": self.resolved.to_dict() if self.resolved else None,
            "second": self.second.to_dict() if self.second else None,
            "queued": list(self.queued),
            "events": [event.to_dict() for event in self.events],
            "turns": [turn.to_dict() for turn in self.turns],
            "created_at": self.created_at,
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "ConversationState":
        question_at = data.get("question_at")
        return cls(
            id=str(data["id"]),
            state=DialogState(data.get("state", DialogState.IDLE.value)),
            original_query=data.get("original_query"),
            last_response=data.get("last_response"),
            cache=PointingCache.from_dict(data.get("cache") or {}),
            gesture=PointingCache.from_dict(data.get("gesture") or {}),
            rounds=int(data.get("rounds", 0)),
            question_at=float(question_at) if question_at is not None else None,
            asked_among=int(data.get("asked_among", 0)),
            pending=PendingConfirmation.from_dict(data["pending"]) if data.get("pending") else None,
            resolved=PendingConfirmation.from_dict(data["resolved"]) if data.get("resolved") else None,
            second=SecondObject.from_dict(data["second"]) if data.get("second") else None,
            queued=[str(part) for part in data.get("queued") or []],
            events=[Event.from_dict(e) for e in data.get("events", [])],
            turns=[Turn.from_dict(t) for t in data.get("turns", [])],
            created_at=float(data.get("created_at", 0.0)),
        )
