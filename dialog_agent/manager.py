"""The dialog manager (DESIGN §5): turns a vague, pointed command into one API call.

A conversation is a small state machine:

    IDLE/RESOLVED/GAVE_UP --query--> NLU(p | labels | query)
        API call            -> RESOLVED (or AWAITING_CONFIRMATION when confirm=True and grounded)
        follow-up question  -> AWAITING_CLARIFICATION
    AWAITING_CLARIFICATION --utterance--> clarifier filters the cache, NLU re-run on the
                                          ORIGINAL query
                           --pointing update within `pointing_window_s` of the question-->
                                          the new gesture replaces the cache, NLU re-run
        still a question after `max_rounds` rounds -> GAVE_UP
    AWAITING_CONFIRMATION  --"yes"--> the held call; --"no"--> the next most likely candidate
    either AWAITING state  --"cancel"/"never mind"--> IDLE (the request is dropped)

Why the NLU is always re-run on the original query: the model decides from the *whole*
request plus the candidates, so a narrowed cache turns "bring me that cup" into
`carry #cup` without any hand-written merging of the two utterances.

The NLU is anything with `predict(sources, num_beams=...) -> list[str]` (final targets,
DESIGN §3); the grounded object is found here from the `#label` of the call. Every sentence
comes from `prompts/`. Each conversation has its own state and event log; times come from
the injectable `clock`, so tests can step through the 3-second pointing window.
"""
from __future__ import annotations

import re
import threading
import time
import uuid
from typing import Any, Callable, Sequence

import prompts
from dialog_agent.cache import CacheEntry, PointingCache
from dialog_agent.clarifiers.base import Clarifier
from dialog_agent.nlu.base import NLU
from dialog_agent.nlu_io import ApiCall, Response, Source, TargetGrammarError, parse_target
from dialog_agent.perception.base import PerceptionProvider, PointingUpdate
from dialog_agent.state import (
    CLARIFIER_KEPT,
    MALFORMED_NLU,
    NLU_RAN,
    PERCEPTION,
    RESET,
    SYSTEM_SAID,
    USER_SAID,
    ConversationState,
    DialogState,
    Event,
    PendingConfirmation,
    Turn,
)

__all__ = ["DialogManager", "DialogState", "ConversationState", "Event", "Turn"]

Clock = Callable[[], float]
_AWAITING = (DialogState.AWAITING_CLARIFICATION, DialogState.AWAITING_CONFIRMATION)
_DETAIL_FIELDS = ("meaning", "malformed", "input_error", "rank")


def _say(key: str, **fields: str) -> str:
    return prompts.sentence("dialog", key, **fields)


def _words(text: str) -> list[str]:
    """Lower-case words without punctuation: "No, the green one!" -> [no, the, green, one]."""
    return re.sub(r"[^\w\s'-]", " ", text.lower()).split()


def _match_answer(text: str) -> tuple[str | None, str]:
    """Is a confirmation answer yes or no? Returns ("yes"|"no"|None, the rest of the answer).

    The longest listed phrase that starts the answer wins, so "not that one" is a no and
    "no, the green one" is a no followed by a clarification ("the green one")."""
    words = _words(text)
    table = prompts.load("dialog")
    best: tuple[int, str | None] = (0, None)
    for answer, key in (("yes", "yes_words"), ("no", "no_words")):
        for phrase in table.get(key, []):
            phrase_words = _words(str(phrase))
            n = len(phrase_words)
            if n > best[0] and words[:n] == phrase_words:
                best = (n, answer)
    return best[1], " ".join(words[best[0]:]) if best[1] else ""


def _is_cancel(text: str) -> bool:
    """Is the whole answer "cancel", "never mind", ...? (Then the open request is dropped.)"""
    words = _words(text)
    return any(words == _words(str(p)) for p in prompts.load("dialog").get("cancel_words", []))


def describe(entry: CacheEntry) -> str:
    """How the robot names a candidate in a confirmation: its colour, if known, and label."""
    colour = entry.attributes.get("colour") or entry.attributes.get("color")
    return f"{colour} {entry.label}" if colour else entry.label


class DialogManager:
    """Several conversations over one NLU, one clarifier and one perception provider.

    `perception` may be None (caches are then set only through `perceive`). Pointing updates
    must be stamped on the same clock as `clock` (the manager polls with `provider.poll(clock())`).
    `store` (a `dialog_agent.store.ConversationStore`) saves every conversation after each
    change; `start(id)` resumes a stored one.
    """

    def __init__(
        self,
        nlu: NLU,
        clarifier: Clarifier | None,
        perception: PerceptionProvider | None,
        *,
        clock: Clock = time.monotonic,
        max_rounds: int = 3,
        pointing_window_s: float = 3.0,
        confirm: bool = False,
        store: Any = None,
        num_beams: int = 4,
    ) -> None:
        if max_rounds < 0:
            raise ValueError(f"max_rounds must be >= 0, got {max_rounds}")
        if pointing_window_s < 0:
            raise ValueError(f"pointing_window_s must be >= 0, got {pointing_window_s}")
        self.nlu = nlu
        self.clarifier = clarifier
        self.perception = perception
        self.clock = clock
        self.max_rounds = max_rounds
        self.pointing_window_s = pointing_window_s
        self.confirm = confirm
        self.store = store
        self.num_beams = num_beams
        self._conversations: dict[str, ConversationState] = {}
        # The newest provider update, numbered, so every conversation applies it once.
        self._world: PointingUpdate | None = None
        self._world_seq = 0
        self._applied: dict[str, int] = {}
        self._lock = threading.RLock()

    @classmethod
    def with_defaults(
        cls,
        perception: PerceptionProvider | None,
        *,
        model_dir: str | None = None,
        clarifier_kind: str = "attribute",
        **options: Any,
    ) -> "DialogManager":
        """The embedded NLU (`dialog_agent.nlu.t5.load_nlu`) and the attribute clarifier."""
        from dialog_agent.clarifiers import make_clarifier
        from dialog_agent.nlu.t5 import load_nlu

        nlu = load_nlu(model_dir) if model_dir else load_nlu()
        return cls(nlu, make_clarifier(kind=clarifier_kind), perception, **options)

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
            self._sync(conv)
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
            conv.state = DialogState.IDLE
            conv.original_query = None
            conv.last_response = None
            conv.rounds = 0
            conv.question_at = None
            conv.pending = None
            conv.cache = conv.gesture.copy()
            self._log(conv, RESET)
            self._save(conv)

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
                return self._finish(conv, Turn("info", _say("empty_utterance"), conv.state))
            self._log(conv, USER_SAID, text=utterance, state=conv.state.value)
            # A gesture that perception saw meanwhile belongs to this utterance's context.
            self._sync(conv)
            if conv.state in _AWAITING and _is_cancel(utterance):
                turn = self._cancel(conv)
            elif conv.state is DialogState.AWAITING_CONFIRMATION:
                turn = self._answer_confirmation(conv, utterance)
            elif conv.state is DialogState.AWAITING_CLARIFICATION:
                turn = self._clarify(conv, utterance)
            else:
                turn = self._query(conv, utterance)
            return self._finish(conv, turn)

    def perceive(self, conversation_id: str, update: PointingUpdate) -> Turn | None:
        """A pointing update for this conversation. It replaces the cache; when it comes
        within `pointing_window_s` after a question (update.at on the manager's clock), the
        NLU is re-run on the original query and the resulting Turn is returned. Only a
        recognised gesture answers a question: the hand going down ("no pointing") updates
        the cache but is no better gesture, so the question stays open."""
        with self._lock:
            conv = self._get(conversation_id)
            changed = self._apply(conv, update)
            if not (changed and update.pointing and self._in_window(conv, update.at)):
                self._save(conv)
                return None
            conv.rounds += 1
            conv.pending = None  # a new gesture replaces a candidate awaiting confirmation
            return self._finish(conv, self._run(conv))

    def poll(self, conversation_id: str) -> Turn | None:
        """Ask the perception provider for news (at `clock()`); see `perceive`."""
        with self._lock:
            self._pull_world()
            if self._world is None or self._applied.get(conversation_id, 0) >= self._world_seq:
                self._get(conversation_id)  # unknown ids still raise
                return None
            self._applied[conversation_id] = self._world_seq
            return self.perceive(conversation_id, self._world)

    # ----------------------------------------------------------------- dialog steps

    def _query(self, conv: ConversationState, utterance: str) -> Turn:
        conv.original_query = utterance
        conv.rounds = 0
        conv.pending = None
        conv.question_at = None
        conv.cache = conv.gesture.copy()  # a new query sees the whole gesture, unfiltered
        return self._run(conv)

    def _clarify(self, conv: ConversationState, utterance: str) -> Turn:
        conv.rounds += 1
        candidates = list(conv.cache.entries)
        if candidates and self.clarifier is not None:
            kept = self._filter(conv, utterance, candidates)
            if not kept:  # nothing fits: keep the candidates, ask again (or give up)
                if conv.rounds >= self.max_rounds:
                    return self._gave_up(conv, _say("gave_up"), None)
                conv.question_at = self.clock()
                question = conv.last_response or ""
                text = _say("clarifier_kept_none", question=question).strip()
                return Turn("question", text, conv.state)
            conv.cache.keep(kept)
        return self._run(conv)

    def _filter(
        self, conv: ConversationState, text: str, candidates: Sequence[CacheEntry]
    ) -> list[int]:
        """Run the clarifier; the ids it keeps (unknown ids ignored), logged."""
        assert self.clarifier is not None
        result = self.clarifier.clarify(text, candidates, self._image_path(candidates))
        known = {entry.id for entry in candidates}
        kept = [i for i in result.kept if i in known]
        self._log(
            conv,
            CLARIFIER_KEPT,
            text=text,
            clarifier=getattr(self.clarifier, "name", type(self.clarifier).__name__),
            candidates=[entry.id for entry in candidates],
            scores={str(k): float(v) for k, v in result.scores.items()},
            kept=kept,
        )
        return kept

    def _run(self, conv: ConversationState) -> Turn:
        """NLU(p | labels | ORIGINAL query) on the current cache, and what it means."""
        assert conv.original_query is not None
        cache = conv.cache
        source = Source(cache.pointing, tuple(cache.labels), conv.original_query).format()
        output, details = self._predict([source])[0]
        self._log(conv, NLU_RAN, source=source, output=output, **details)
        try:
            target = parse_target(output) if isinstance(output, str) else None
        except TargetGrammarError as error:
            return self._malformed(conv, source, output, str(error), details)
        if target is None:
            return self._malformed(conv, source, output, "the NLU returned no string", details)
        if isinstance(target, Response):
            return self._question(conv, target.text, output)
        grounded = None
        slot = target.grounded_index
        if slot is not None:
            grounded = self._ground(cache, target.args[slot][1:])
            if grounded is None:
                reason = f"{target.args[slot]!r} names none of the candidates {cache.labels}"
                return self._malformed(conv, source, output, reason, details)
            if self.confirm:
                return self._ask_confirmation(conv, target, grounded, output, [])
        return self._resolved(conv, target, grounded, output)

    def _answer_confirmation(self, conv: ConversationState, utterance: str) -> Turn:
        pending = conv.pending
        assert pending is not None
        answer, rest = _match_answer(utterance)
        if answer == "yes":
            return self._resolved(conv, pending.call, pending.candidate, pending.nlu_output)
        if answer is None:
            conv.question_at = self.clock()
            text = _say("confirm_unclear", object=describe(pending.candidate),
                        the_object=f"the {describe(pending.candidate)}")
            return Turn("confirmation", text, conv.state, grounded=pending.candidate)
        rejected = pending.rejected + [pending.candidate.id]
        remaining = [e for e in conv.gesture.entries if e.id not in rejected]
        if rest and remaining and self.clarifier is not None:  # "no, the green one"
            kept = set(self._filter(conv, rest, remaining))
            remaining = [e for e in remaining if e.id in kept] or remaining
        return self._next_candidate(conv, remaining, rejected)

    def _next_candidate(
        self, conv: ConversationState, entries: list[CacheEntry], rejected: list[int]
    ) -> Turn:
        """The most likely remaining candidate the ORIGINAL query fits (asked by running the
        NLU on each candidate alone: "this apple" does not fit a cup), to be confirmed."""
        assert conv.original_query is not None
        ordered = sorted(entries, key=lambda e: -e.score)  # stable: cache order on ties
        sources = [Source(True, (e.label,), conv.original_query).format() for e in ordered]
        outputs = self._predict(sources) if sources else []
        for entry, source, (output, details) in zip(ordered, sources, outputs):
            self._log(conv, NLU_RAN, source=source, output=output, **details)
            try:
                target = parse_target(output) if isinstance(output, str) else None
            except TargetGrammarError as error:
                self._log(conv, MALFORMED_NLU, source=source, output=output, error=str(error),
                          **details)
                continue
            if isinstance(target, ApiCall) and target.grounded_index is not None:
                if target.args[target.grounded_index][1:] == entry.label.strip().lower():
                    return self._ask_confirmation(conv, target, entry, output, rejected)
        return self._gave_up(conv, _say("confirm_exhausted"), None)

    # ----------------------------------------------------------------- outcomes

    def _question(self, conv: ConversationState, text: str, output: str) -> Turn:
        if conv.rounds >= self.max_rounds:
            return self._gave_up(conv, _say("gave_up"), output)
        conv.state = DialogState.AWAITING_CLARIFICATION
        conv.question_at = self.clock()
        conv.last_response = text
        return Turn("question", text, conv.state, nlu_output=output)

    def _ask_confirmation(
        self,
        conv: ConversationState,
        call: ApiCall,
        candidate: CacheEntry,
        output: str,
        rejected: list[int],
    ) -> Turn:
        conv.pending = PendingConfirmation(call, candidate, output, list(rejected))
        conv.state = DialogState.AWAITING_CONFIRMATION
        conv.question_at = self.clock()
        name = describe(candidate)
        text = _say("confirm_question", object=name, the_object=f"the {name}")
        conv.last_response = text
        return Turn("confirmation", text, conv.state, grounded=candidate, nlu_output=output)

    def _resolved(
        self, conv: ConversationState, call: ApiCall, grounded: CacheEntry | None, output: str
    ) -> Turn:
        conv.state = DialogState.RESOLVED
        conv.pending = None
        conv.question_at = None
        conv.last_response = call.format()
        return Turn("api_call", call.format(), conv.state, api_call=call, grounded=grounded,
                    nlu_output=output)

    def _cancel(self, conv: ConversationState) -> Turn:
        conv.state = DialogState.IDLE
        conv.pending = None
        conv.question_at = None
        conv.rounds = 0
        conv.cache = conv.gesture.copy()
        text = _say("cancelled")
        conv.last_response = text
        return Turn("info", text, conv.state)

    def _gave_up(self, conv: ConversationState, text: str, output: str | None) -> Turn:
        conv.state = DialogState.GAVE_UP
        conv.pending = None
        conv.question_at = None
        conv.last_response = text
        return Turn("gave_up", text, conv.state, nlu_output=output)

    def _malformed(
        self, conv: ConversationState, source: str, output: Any, error: str,
        details: dict[str, Any] | None = None,
    ) -> Turn:
        """Output that breaks the grammar is never acted on: log it, ask generically, and
        treat the next utterance as a fresh (rephrased) query."""
        self._log(conv, MALFORMED_NLU, source=source, output=output, error=error,
                  **(details or {}))
        conv.state = DialogState.IDLE
        conv.pending = None
        conv.question_at = None
        text = _say("malformed_nlu")
        conv.last_response = text
        return Turn("question", text, conv.state, nlu_output=output if isinstance(output, str)
                    else None, malformed=True)

    # ----------------------------------------------------------------- helpers

    def _predict(self, sources: list[str]) -> list[tuple[Any, dict[str, Any]]]:
        """(final target, details) per source. Only `predict` is required of an NLU; when it
        also offers `predict_detailed` (the T5 wrapper does), its raw output and the reason a
        prediction was unusable go into the event log. A reply of the wrong length counts
        as malformed for every source."""
        detailed = getattr(self.nlu, "predict_detailed", None)
        if callable(detailed):
            predictions = list(detailed(sources, num_beams=self.num_beams))
            if len(predictions) == len(sources) and all(
                isinstance(getattr(p, "text", None), str) for p in predictions
            ):
                return [(p.text, {key: getattr(p, key) for key in _DETAIL_FIELDS
                                  if getattr(p, key, None)}) for p in predictions]
        outputs = list(self.nlu.predict(sources, num_beams=self.num_beams))
        if len(outputs) != len(sources):
            return [(None, {"nlu_error": f"the NLU returned {len(outputs)} outputs for "
                                     f"{len(sources)} sources"}) for _ in sources]
        return [(output, {}) for output in outputs]

    @staticmethod
    def _ground(cache: PointingCache, label: str) -> CacheEntry | None:
        """The cache entry a `#label` names (the highest score if several)."""
        label = label.strip().lower()
        matches = [e for e in cache.entries if e.label.strip().lower() == label]
        return max(matches, key=lambda e: e.score) if matches else None

    def _image_path(self, candidates: Sequence[CacheEntry]) -> str | None:
        for entry in candidates:
            if entry.image:
                return entry.image
        return self.perception.image_path() if self.perception is not None else None

    def _in_window(self, conv: ConversationState, at: float) -> bool:
        if conv.state not in _AWAITING or conv.question_at is None:
            return False
        return conv.question_at <= at <= conv.question_at + self.pointing_window_s

    def _pull_world(self) -> None:
        if self.perception is None:
            return
        update = self.perception.poll(self.clock())
        if update is not None:
            self._world = update
            self._world_seq += 1

    def _sync(self, conv: ConversationState) -> None:
        """Apply the provider's newest update to this conversation's cache (no re-run)."""
        self._pull_world()
        if self._world is not None and self._applied.get(conv.id, 0) < self._world_seq:
            self._applied[conv.id] = self._world_seq
            self._apply(conv, self._world)

    def _apply(self, conv: ConversationState, update: PointingUpdate) -> bool:
        """Store a new gesture as the conversation's cache and log it; returns False (and
        keeps the possibly clarifier-narrowed cache) when it repeats the last gesture, as a
        continuously running perception does."""
        ids = [e.id for e in update.candidates]
        if (update.pointing, ids) == (conv.gesture.pointing, [e.id for e in conv.gesture.entries]):
            conv.gesture.updated_at = update.at
            return False
        gesture = PointingCache()
        gesture.update(update.candidates, update.pointing, update.at)
        conv.gesture = gesture
        conv.cache = gesture.copy()
        self._log(
            conv,
            PERCEPTION,
            at=update.at,
            pointing=update.pointing,
            ids=ids,
            labels=[e.label for e in update.candidates],
        )
        return True

    def _finish(self, conv: ConversationState, turn: Turn) -> Turn:
        conv.turns.append(turn)
        self._log(conv, SYSTEM_SAID, turn=turn.to_dict())
        self._save(conv)
        return turn

    def _log(self, conv: ConversationState, kind: str, **data: Any) -> None:
        conv.events.append(Event(at=self.clock(), kind=kind, data=data))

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
