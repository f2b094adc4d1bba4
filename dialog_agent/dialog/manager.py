"""The dialog manager (DESIGN §5): turns a vague, pointed command into one API call.

A conversation is a small state machine:

    IDLE/RESOLVED/GAVE_UP --query--> NLU(p | labels | query)
        no request evidence (`scope`) -> a short reply, no NLU, the state stays
        API call            -> RESOLVED (or AWAITING_CONFIRMATION when confirm=True and grounded)
        follow-up question  -> the request's own words may pick the candidate ("the red
                               cup") -> as API call; else AWAITING_CLARIFICATION
        API call whose other argument names several visible objects -> "Which bowl do
                               you mean?" (AWAITING_CLARIFICATION about that argument)
    RESOLVED --"no, the other one"--> the next candidate, same verb and other argument
    AWAITING_CLARIFICATION --utterance--> clarifier filters the cache, NLU re-run on the
                                          ORIGINAL query (still several: the question
                                          names what is left)
                           --pointing update within `pointing_window_s` of the question-->
                                          the new gesture replaces the cache, NLU re-run
        still a question after `max_rounds` rounds -> GAVE_UP
    AWAITING_CONFIRMATION  --"yes"--> the held call; --"no"--> the next most likely candidate
    either AWAITING state  --"cancel"/"never mind"--> IDLE (the request is dropped)
                           --a request of its own--> the question is dropped (Turn.note),
                                          the utterance is a new query
    any state --small talk ("thanks")--> a short reply, nothing changes
    a query is read for its parts first (DESIGN §5.4): a reason is set aside, coordinated
    requests are queued and each API call lets the next part run (Turn.before holds the
    calls that went out earlier in the same reply)

Why the NLU is always re-run on the original query: the model decides from the *whole*
request plus the candidates, so a narrowed cache turns "bring me that cup" into
`carry #cup` without any hand-written merging of the two utterances.

The NLU is anything with `predict_detailed(sources, num_beams=...)` returning one
`nlu.base.NluPrediction` per source: its `Decision` says whether the answer is an API call
(an `ApiCall`) or a question, and which candidate the `#` argument grounds. The manager
acts on that structure; it never parses the rendered sentence back. Every sentence comes
from `prompts/`. Each conversation has its own state and event log; times come from
the injectable `clock`, so tests can step through the 3-second pointing window.

The manager only routes: it picks the step (`dialog_agent.dialog.steps`) for each input;
the step decides what to say and makes its transition through the `ConversationState`
methods (the one writer of each field). Perception news and saving stay here.
"""
from __future__ import annotations

import threading
import time
import uuid
from typing import Any, Callable

from dialog_agent.cache import PointingCache
from dialog_agent.clarifiers.base import Clarifier
from dialog_agent.dialog.context import StepContext
from dialog_agent.dialog.held_in import HeldIn
from dialog_agent.dialog.pointing_window import in_window, why_no_answer
from dialog_agent.dialog.scope import Scope, classify
from dialog_agent.dialog.state import (
    ConversationState,
    DialogSettings,
    DialogState,
    Event,
    EventKind,
    Turn,
    TurnKind,
)
from dialog_agent.dialog.steps.clarification import answer_by_gesture, clarify
from dialog_agent.dialog.steps.confirmation import answer_confirmation
from dialog_agent.dialog.steps.correction import correct
from dialog_agent.dialog.steps.out_of_scope import out_of_scope
from dialog_agent.dialog.steps.outcomes import cancel
from dialog_agent.dialog.steps.new_request import is_new_request, switch_request
from dialog_agent.dialog.steps.request_parts import continue_parts, start_request
from dialog_agent.dialog.steps.second_object import answer_second, point_second
from dialog_agent.dialog.steps.small_talk import small_talk
from dialog_agent.dialog.utterance_parts import social_kind
from dialog_agent.dialog.store_protocol import Store
from dialog_agent.dialog.utterances import dialog_sentence, is_cancel, is_correction
from dialog_agent.nlu.base import NLU
from dialog_agent.perception.base import PerceptionProvider, PointingUpdate

__all__ = ["DialogManager", "DialogState", "ConversationState", "Event", "Turn", "TurnKind"]

Clock = Callable[[], float]
_DEFAULTS = DialogSettings()


class DialogManager:
    """Several conversations over one NLU, one clarifier and one perception provider.

    `perception` may be None (caches are then set only through `perceive`). Pointing updates
    must be stamped on the same clock as `clock` (the manager polls with `provider.poll(clock())`).
    `store` (any `Store`, e.g. `dialog_agent.dialog.store.ConversationStore`) saves every
    conversation after each change; `start(id)` resumes a stored one.
    """

    def __init__(
        self,
        nlu: NLU,
        clarifier: Clarifier | None,
        perception: PerceptionProvider | None,
        *,
        clock: Clock = time.monotonic,
        max_rounds: int = _DEFAULTS.max_rounds,
        pointing_window_s: float = _DEFAULTS.pointing_window_s,
        confirm: bool = _DEFAULTS.confirm,
        store: Store | None = None,
        num_beams: int = 4,
    ) -> None:
        settings = DialogSettings(max_rounds, pointing_window_s, confirm)
        for name, problem in settings.problems():
            raise ValueError(f"{name}: {problem}, got {getattr(settings, name)!r}")
        self.steps = StepContext(nlu, clarifier, perception, clock, settings, num_beams)
        self.perception = perception
        self.clock = clock
        self.store = store
        self._conversations: dict[str, ConversationState] = {}
        # The newest provider update, numbered, so every conversation applies it once.
        self._world: PointingUpdate | None = None
        self._world_seq = 0
        self._applied: dict[str, int] = {}
        # Why the last gesture answered no open question, per conversation (for the chat).
        self._gesture_notes: dict[str, str] = {}
        self._lock = threading.RLock()

    @property
    def settings(self) -> DialogSettings:
        """max_rounds, pointing_window_s and confirm, as given."""
        return self.steps.settings

    # ----------------------------------------------------------------- conversations

    def start(self, conversation_id: str | None = None) -> str:
        """Open a conversation (or resume it: from memory, else from the store)."""
        with self._lock:
            cid = conversation_id or uuid.uuid4().hex[:12]
            if cid in self._conversations:
                return cid
            stored = self.store.load(cid) if self.store is not None else None
            if stored is not None:
                self._conversations[cid] = stored
            else:
                self._conversations[cid] = ConversationState(id=cid, created_at=self.clock())
            self._applied[cid] = 0
            conv = self._conversations[cid]
            # What perception sees now; a resumed conversation keeps its (possibly narrowed)
            # cache when the gesture is the same one it saved.
            news = self._news(conv)
            if news is not None:
                self._apply(conv, news)
            self._save(conv)
            return cid

    def conversations(self) -> list[str]:
        """The ids of the conversations open in this manager."""
        return list(self._conversations)

    def state(self, conversation_id: str) -> ConversationState:
        return self._get(conversation_id)

    def reset(self, conversation_id: str) -> None:
        """Forget the dialog (query, rounds, pending confirmation); keep the perceived gesture."""
        with self._lock:
            conv = self._get(conversation_id)
            conv.forget()
            self._log(conv, EventKind.RESET)
            self._save(conv)

    def record_held_in(self, conversation_id: str, scene: str, domain: str | None = None) -> HeldIn:
        """Log the scene (`held_in.scene_reference`), this manager's settings and the domain
        (`domains.domain_reference`) in the conversation, so it can be replayed as a story
        and a resume elsewhere noticed."""
        with self._lock:
            conv = self._get(conversation_id)
            settings = self.settings
            record = HeldIn(scene, settings.max_rounds, settings.confirm,
                            settings.pointing_window_s, getattr(self.steps.clarifier, "name", None),
                            domain)
            self._log(conv, EventKind.SESSION, **record.to_dict())
            self._save(conv)
            return record

    def export_json(self, conversation_id: str) -> dict[str, Any]:
        """The whole conversation (state, cache, events, turns) as JSON-ready data."""
        return self._get(conversation_id).to_dict()

    # ----------------------------------------------------------------- inputs

    def say(self, conversation_id: str, text: str) -> Turn:
        """A user utterance: a new query, a clarification or a confirmation answer,
        depending on the state of the conversation."""
        with self._lock:
            conv = self._get(conversation_id)
            utterance = " ".join((text or "").split())
            if not utterance:
                return self._finish(conv, Turn(TurnKind.INFO, dialog_sentence("empty_utterance"), conv.state))
            self._log(conv, EventKind.USER_SAID, text=utterance, state=conv.state.value)
            # A gesture that perception saw meanwhile belongs to this utterance's context:
            # it updates the cache but answers nothing by itself.
            news = self._news(conv)
            if news is not None:
                self._apply(conv, news)
            turn = self._route(conv, utterance)
            return self._finish(conv, continue_parts(self.steps, conv, turn))

    def _route(self, conv: ConversationState, utterance: str) -> Turn:
        """The step that answers this utterance in this state."""
        if conv.state.awaiting and is_cancel(utterance):
            return cancel(conv)
        social = social_kind(utterance)
        if social is not None:
            return small_talk(self.steps, conv, utterance, social)
        if conv.state.awaiting and is_new_request(self.steps, conv, utterance):
            return switch_request(self.steps, conv, utterance)
        if conv.state is DialogState.AWAITING_CONFIRMATION:
            return answer_confirmation(self.steps, conv, utterance)
        if conv.state is DialogState.AWAITING_CLARIFICATION and conv.second is not None:
            return answer_second(self.steps, conv, utterance)
        if conv.state is DialogState.AWAITING_CLARIFICATION:
            return clarify(self.steps, conv, utterance)
        if is_cancel(utterance):  # nothing is open
            return Turn(TurnKind.INFO, dialog_sentence("nothing_to_cancel"), conv.state)
        if conv.resolved is not None and is_correction(utterance):
            return correct(self.steps, conv, utterance)
        scope = classify(utterance, self.steps.domain)
        if scope is Scope.REQUEST:
            return start_request(self.steps, conv, utterance)
        return out_of_scope(self.steps, conv, utterance, scope)

    def perceive(self, conversation_id: str, update: PointingUpdate) -> Turn | None:
        """A pointing update for this conversation: the one way in for perception. It
        replaces the cache; when it comes within `pointing_window_s` after a question
        (update.at on the manager's clock), the NLU is re-run on the original query and the
        resulting Turn is returned. Only a recognised gesture answers a question: the hand
        going down ("no pointing") updates the cache but is no better gesture, so the
        question stays open."""
        with self._lock:
            conv = self._get(conversation_id)
            changed = self._apply(conv, update)
            self._gesture_notes.pop(conv.id, None)
            window_s = self.settings.pointing_window_s
            if not (changed and update.pointing and in_window(conv, update.at, window_s)):
                note = why_no_answer(conv, update, changed, window_s)
                if note:
                    self._gesture_notes[conv.id] = note
                self._save(conv)
                return None
            if conv.second is None:
                turn = answer_by_gesture(self.steps, conv)
            else:
                turn = point_second(conv, update)  # one of the objects the question names?
            if turn is None:
                self._save(conv)
                return None
            return self._finish(conv, continue_parts(self.steps, conv, turn))

    def gesture_note(self, conversation_id: str) -> str | None:
        """Why the last pointing update answered no open question ("That gesture came 4.2 s
        after the question, ..."), or None when it did or no question was open."""
        with self._lock:
            self._get(conversation_id)
            return self._gesture_notes.get(conversation_id)

    def poll(self, conversation_id: str) -> Turn | None:
        """Ask the perception provider for news (at `clock()`) and `perceive` it."""
        with self._lock:
            news = self._news(self._get(conversation_id))
            return self.perceive(conversation_id, news) if news is not None else None

    def _news(self, conv: ConversationState) -> PointingUpdate | None:
        """The provider's newest update that this conversation has not seen yet, if any."""
        if self.perception is not None:
            update = self.perception.poll(self.clock())
            if update is not None:
                self._world = update
                self._world_seq += 1
        if self._world is None or self._applied.get(conv.id, 0) >= self._world_seq:
            return None
        self._applied[conv.id] = self._world_seq
        return self._world

    def _apply(self, conv: ConversationState, update: PointingUpdate) -> bool:
        """Store a new gesture as the conversation's cache and log it; returns False (and
        keeps the possibly clarifier-narrowed cache) when it repeats the last gesture, as a
        continuously running perception does."""
        ids = [e.id for e in update.candidates]
        if (update.pointing, ids) == (conv.gesture.pointing, [e.id for e in conv.gesture.entries]):
            conv.seen_again(update.at)
            return False
        gesture = PointingCache()
        gesture.update(update.candidates, update.pointing, update.at)
        conv.see(gesture)
        self._log(
            conv,
            EventKind.PERCEPTION,
            at=update.at,
            pointing=update.pointing,
            ids=ids,
            labels=[e.label for e in update.candidates],
        )
        return True

    def _finish(self, conv: ConversationState, turn: Turn) -> Turn:
        conv.record(turn)
        self._log(conv, EventKind.SYSTEM_SAID, turn=turn.to_dict())
        self._save(conv)
        return turn

    def _log(self, conv: ConversationState, kind: EventKind, **data: Any) -> None:
        self.steps.log(conv, kind, **data)

    def _save(self, conv: ConversationState) -> None:
        if self.store is not None:
            self.store.save(conv)

    def _get(self, conversation_id: str) -> ConversationState:
        try:
            return self._conversations[conversation_id]
        except KeyError:
            raise KeyError(
                f"unknown conversation {conversation_id!r}: call start() first"
            ) from None
