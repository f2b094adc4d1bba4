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

Why the NLU is always re-run on the original query: the model decides from the *whole*
request plus the candidates, so a narrowed cache turns "bring me that cup" into
`carry #cup` without any hand-written merging of the two utterances.

The NLU is anything with `predict_detailed(sources, num_beams=...)` returning one
`nlu.base.NluPrediction` per source: its `Decision` says whether the answer is an API call
(an `ApiCall`) or a question, and which candidate the `#` argument grounds. The manager
acts on that structure; it never parses the rendered sentence back. Every sentence comes
from `prompts/`. Each conversation has its own state and event log; times come from
the injectable `clock`, so tests can step through the 3-second pointing window.
"""
from __future__ import annotations

import threading
import time
import uuid
from typing import Any, Callable, Sequence

import prompts
from dialog_agent.cache import CacheEntry, PointingCache
from dialog_agent.clarifiers.base import Clarifier
from dialog_agent.decision import Decision
from dialog_agent.nlu.base import NLU, NluPrediction
from dialog_agent.nlu_io import ApiCall, Source
from dialog_agent.perception.base import PerceptionProvider, PointingUpdate
from dialog_agent.scope import Scope, classify
from dialog_agent.state import (
    ConversationState,
    DialogSettings,
    DialogState,
    Event,
    EventKind,
    PendingConfirmation,
    SecondObject,
    Turn,
    TurnKind,
)
from dialog_agent.utterances import (
    about_pointed,
    bare_noun,
    describe,
    hint_fits,
    is_cancel,
    is_correction,
    match_answer,
    narrowed_question,
    only_attributes,
    split_words,
    unsaid_argument,
    with_object,
)

__all__ = ["DialogManager", "DialogState", "ConversationState", "Event", "Turn", "TurnKind"]

Clock = Callable[[], float]
_DEFAULTS = DialogSettings()
# Responses that ask which of the pointed candidates is meant: words of the request itself
# ("the red cup", "the left one") may already say it.
_WHICH_ONE = frozenset({"multiple_hint", "which_one_class", "point_or_describe", "only_see_list",
                        "cannot_see_hint_but_one"})
def _say(key: str, **fields: str) -> str:
    return prompts.sentence("dialog", key, **fields)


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
        max_rounds: int = _DEFAULTS.max_rounds,
        pointing_window_s: float = _DEFAULTS.pointing_window_s,
        confirm: bool = _DEFAULTS.confirm,
        store: Any = None,
        num_beams: int = 4,
    ) -> None:
        settings = DialogSettings(max_rounds, pointing_window_s, confirm)
        for name, problem in settings.problems():
            raise ValueError(f"{name}: {problem}, got {getattr(settings, name)!r}")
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
        # Why the last gesture answered no open question, per conversation (for the chat).
        self._gesture_notes: dict[str, str] = {}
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
        """The embedded NLU (`dialog_agent.nlu.loading.load_nlu`) and the attribute clarifier."""
        from dialog_agent.clarifiers import make_clarifier
        from dialog_agent.nlu.loading import load_nlu

        nlu = load_nlu(model_dir or None)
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
            self._clear_query(conv, DialogState.IDLE)
            conv.original_query = None
            conv.last_response = None
            self._log(conv, EventKind.RESET)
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
                return self._finish(conv, Turn(TurnKind.INFO, _say("empty_utterance"), conv.state))
            self._log(conv, EventKind.USER_SAID, text=utterance, state=conv.state.value)
            # A gesture that perception saw meanwhile belongs to this utterance's context:
            # it updates the cache but answers nothing by itself.
            news = self._news(conv)
            if news is not None:
                self._apply(conv, news)
            if conv.state.awaiting and is_cancel(utterance):
                turn = self._cancel(conv)
            elif conv.state is DialogState.AWAITING_CONFIRMATION:
                turn = self._answer_confirmation(conv, utterance)
            elif conv.state is DialogState.AWAITING_CLARIFICATION and conv.second is not None:
                turn = self._answer_second(conv, utterance)
            elif conv.state is DialogState.AWAITING_CLARIFICATION:
                turn = self._clarify(conv, utterance)
            elif is_cancel(utterance):  # nothing is open
                turn = Turn(TurnKind.INFO, _say("nothing_to_cancel"), conv.state)
            elif conv.resolved is not None and is_correction(utterance):
                turn = self._correct(conv, utterance)
            else:
                scope = classify(utterance)
                if scope is Scope.REQUEST:
                    turn = self._query(conv, utterance)
                else:
                    turn = self._out_of_scope(conv, utterance, scope)
            return self._finish(conv, turn)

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
            if not (changed and update.pointing and self._in_window(conv, update.at)):
                note = self._why_no_answer(conv, update, changed)
                if note:
                    self._gesture_notes[conv.id] = note
                self._save(conv)
                return None
            if conv.second is not None:  # pointing at one of the objects the question names
                return self._point_second(conv, update)
            conv.rounds += 1
            conv.pending = None  # a new gesture replaces a candidate awaiting confirmation
            return self._finish(conv, self._run(conv))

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

    # ----------------------------------------------------------------- dialog steps

    def _query(self, conv: ConversationState, utterance: str) -> Turn:
        self._clear_query(conv, conv.state)
        conv.original_query = utterance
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
                return Turn(TurnKind.QUESTION, text, conv.state)
            conv.cache.keep(kept)
        return self._run(conv)

    def _fitting(
        self, conv: ConversationState, text: str, pool: Sequence[CacheEntry]
    ) -> list[CacheEntry]:
        """The objects of `pool` that the words fit; all of them when the words describe
        none ("the other one"); none when they describe something no object has."""
        if not pool or self.clarifier is None:
            return list(pool)
        kept, understood = self._filter_explained(conv, text, pool)
        if kept:
            return [e for e in pool if e.id in set(kept)]
        return [] if understood else list(pool)

    def _filter(
        self, conv: ConversationState, text: str, candidates: Sequence[CacheEntry]
    ) -> list[int]:
        """Run the clarifier; the ids it keeps (unknown ids ignored), logged."""
        return self._filter_explained(conv, text, candidates)[0]

    def _filter_explained(
        self, conv: ConversationState, text: str, candidates: Sequence[CacheEntry]
    ) -> tuple[list[int], bool]:
        """`_filter`, and whether the clarifier understood anything in the text (only an
        explaining clarifier says; otherwise True when it kept something)."""
        assert self.clarifier is not None
        result = self.clarifier.clarify(text, candidates, self._image_path(candidates))
        known = {entry.id for entry in candidates}
        kept = [i for i in result.kept if i in known]
        self._log(
            conv,
            EventKind.CLARIFIER_KEPT,
            text=text,
            clarifier=getattr(self.clarifier, "name", type(self.clarifier).__name__),
            candidates=[entry.id for entry in candidates],
            scores={str(k): float(v) for k, v in result.scores.items()},
            kept=kept,
        )
        return kept, bool(getattr(result, "understood", kept))

    def _run(self, conv: ConversationState) -> Turn:
        """NLU(p | labels | ORIGINAL query) on the current cache, and what it decided."""
        assert conv.original_query is not None
        cache = conv.cache
        source = Source(cache.pointing, tuple(cache.labels), conv.original_query).format()
        prediction = self._interpret([source])[0]
        self._log(conv, EventKind.NLU_RAN, source=source, output=prediction.text,
                  **_details(prediction))
        decision = prediction.decision
        if decision is None:
            reason = prediction.input_error or prediction.malformed or "the NLU decided nothing"
            return self._malformed(conv, source, prediction, reason)
        if not decision.is_api_call or decision.call is None:
            return self._which_one(conv, decision)
        unsaid = unsaid_argument(decision.call, conv.original_query)
        if unsaid is not None:
            reason = f"the argument {unsaid!r} is not in the request"
            return self._malformed(conv, source, prediction, reason)
        grounded = None
        if decision.grounded is not None:
            if not 0 <= decision.grounded < len(cache.entries):
                reason = f"grounded index {decision.grounded} names none of {cache.labels}"
                return self._malformed(conv, source, prediction, reason)
            grounded = cache.entries[decision.grounded]
            if self.confirm:
                return self._ask_confirmation(conv, decision.call, grounded, decision.text, [])
        return self._deliver(conv, decision.call, grounded, decision.text)

    def _which_one(self, conv: ConversationState, decision: Decision) -> Turn:
        """The NLU asks which candidate is meant. The request's own words may say it ("the
        red cup", "the left one", "the second cup"): the clarifier reads them over the
        candidates, as it reads answers. One fits: it is grounded in the call the NLU read.
        Several (fewer than all) fit: they are kept and the question names them. Else, and
        after an answer narrowed the candidates to several, the question says what is left."""
        cache = conv.cache
        chosen = self._request_selects(conv, decision)
        if chosen is not None and len(chosen) == 1:
            read = decision.read_as
            assert read is not None and read.grounded_index is not None
            call = with_object(read, read.grounded_index, chosen[0].label.strip().lower())
            if self.confirm:
                return self._ask_confirmation(conv, call, chosen[0], decision.text, [])
            return self._deliver(conv, call, chosen[0], decision.text)
        if chosen:
            cache.keep([e.id for e in chosen])
            return self._question(conv, narrowed_question(chosen), decision.text)
        # Fewer than the gesture (a described answer) or than the last question was about
        # (a better gesture): say what is left.
        left = len(cache.entries)
        narrowed = 1 < left and (left < len(conv.gesture.entries)
                                 or (conv.rounds > 0 and left < conv.asked_among))
        if narrowed and decision.response_key in _WHICH_ONE:
            return self._question(conv, narrowed_question(cache.entries), decision.text)
        return self._question(conv, decision.text, decision.text)

    def _request_selects(
        self, conv: ConversationState, decision: Decision
    ) -> list[CacheEntry] | None:
        """The candidates the words of the request select, when they select some but not
        all of several (or the one left); None when they say nothing about which."""
        read = decision.read_as
        entries = list(conv.cache.entries)
        if (self.clarifier is None or read is None or read.grounded_index is None
                or decision.response_key not in _WHICH_ONE or not conv.cache.pointing
                or not entries or conv.original_query is None):
            return None
        hint = read.args[read.grounded_index][1:]
        kept = set(self._filter(conv, about_pointed(conv.original_query, read), entries))
        named = [e for e in entries if hint_fits(hint, e)]
        chosen = [e for e in named if e.id in kept]
        if not chosen or (len(chosen) == len(named) > 1):  # the words only name the kind
            return None
        return chosen

    def _answer_confirmation(self, conv: ConversationState, utterance: str) -> Turn:
        pending = conv.pending
        assert pending is not None
        answer, rest = match_answer(utterance)
        if answer == "yes":
            return self._deliver(conv, pending.call, pending.candidate, pending.nlu_output,
                                 pending.rejected)
        if answer is None:
            conv.question_at = self.clock()
            text = _say("confirm_unclear", object=describe(pending.candidate),
                        the_object=f"the {describe(pending.candidate)}")
            return Turn(TurnKind.CONFIRMATION, text, conv.state, grounded=pending.candidate)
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
        predictions = self._interpret(sources) if sources else []
        for entry, source, prediction in zip(ordered, sources, predictions):
            self._log(conv, EventKind.NLU_RAN, source=source, output=prediction.text,
                      **_details(prediction))
            decision = prediction.decision
            if decision is None:
                self._log(conv, EventKind.MALFORMED_NLU, source=source, output=prediction.text,
                          error=prediction.input_error or prediction.malformed or "no decision",
                          **_details(prediction))
                continue
            if (decision.is_api_call and decision.call is not None and decision.grounded == 0
                    and unsaid_argument(decision.call, conv.original_query) is None):
                return self._ask_confirmation(conv, decision.call, entry, decision.text, rejected)
        return self._gave_up(conv, _say("confirm_exhausted"), None)

    def _correct(self, conv: ConversationState, utterance: str) -> Turn:
        """"No, the other one" after a grounded call: the next candidate of the same gesture
        (the same label first: "the other one" is another of its kind), with the verb and
        the other argument of the call unchanged; confirmed first when confirm=True."""
        last = conv.resolved
        assert last is not None
        rejected = last.rejected + [last.candidate.id]
        _, rest = match_answer(utterance)
        said = rest or utterance  # "no, the green one", "the other cup"
        label = last.candidate.label
        gesture = [e for e in conv.gesture.entries if e.id not in rejected]
        # Nothing else pointed at: another object of the same kind in the scene will do.
        scene = [o for o in (self.perception.objects() if self.perception is not None else ())
                 if o.label == label and o.id not in rejected
                 and o.id not in {e.id for e in gesture}]
        remaining: list[CacheEntry] = []
        for pool in (gesture, scene):
            remaining = self._fitting(conv, said, pool)
            if remaining:
                break
        if not remaining:
            self._clear_query(conv, DialogState.IDLE)
            text = _say("correction_none", object=describe(last.candidate),
                        the_object=f"the {describe(last.candidate)}")
            conv.last_response = text
            return Turn(TurnKind.INFO, text, conv.state)
        entry = sorted(remaining, key=lambda e: (e.label != label, -e.score))[0]
        slot = last.call.grounded_index
        assert slot is not None
        call = with_object(last.call, slot, entry.label.strip().lower())
        conv.rounds = 0
        if self.confirm:
            return self._ask_confirmation(conv, call, entry, last.nlu_output, rejected)
        return self._deliver(conv, call, entry, last.nlu_output, rejected)

    def _deliver(
        self, conv: ConversationState, call: ApiCall, grounded: CacheEntry | None, output: str,
        rejected: Sequence[int] = (),
    ) -> Turn:
        """The call goes out, unless its other argument names several visible objects
        ("put this in the bowl" with two bowls): then the robot asks which one first."""
        found = self._second_candidates(call, grounded)
        if found is None:
            return self._resolved(conv, call, grounded, output, rejected)
        slot, candidates = found
        if len(candidates) == 1:
            return self._resolved(conv, call, grounded, output, rejected, second=candidates[0])
        conv.second = SecondObject(call, grounded, output, slot, candidates, list(rejected))
        conv.rounds = 0
        labels = {e.label for e in candidates}
        if len(labels) == 1:
            text = prompts.sentence("responses", "which_one_class", A=candidates[0].label)
        else:
            text = narrowed_question(candidates)
        return self._question(conv, text, output)

    def _second_candidates(
        self, call: ApiCall, grounded: CacheEntry | None
    ) -> tuple[int, list[CacheEntry]] | None:
        """The visible objects (besides the grounded one) that the call's other argument
        names, narrowed by its own describing words ("the blue bowl"); None if none."""
        slot = call.grounded_index
        if slot is None or len(call.args) != 2 or self.perception is None:
            return None
        other = 1 - slot
        arg = call.args[other]
        matches = [o for o in self.perception.objects()
                   if (grounded is None or o.id != grounded.id)
                   and hint_fits(arg, o)]
        if not matches or only_attributes(arg):
            return None
        if len(matches) > 1 and self.clarifier is not None and arg != bare_noun(arg):
            result = self.clarifier.clarify(arg, matches, self._image_path(matches))
            kept = [o for o in matches if o.id in set(result.kept)]
            matches = kept or matches
        return other, matches

    def _answer_second(self, conv: ConversationState, utterance: str) -> Turn:
        """An answer to "Which bowl do you mean?" about the call's other argument."""
        second = conv.second
        assert second is not None
        conv.rounds += 1
        kept = set(self._filter(conv, utterance, second.candidates)) if self.clarifier else set()
        chosen = [e for e in second.candidates if e.id in kept]
        if len(chosen) == 1:
            return self._resolved(conv, second.call, second.grounded, second.nlu_output,
                                  second.rejected, second=chosen[0])
        if conv.rounds >= self.max_rounds:
            return self._gave_up(conv, _say("gave_up"), None)
        conv.question_at = self.clock()
        if 1 < len(chosen) < len(second.candidates):
            second.candidates = chosen
            text = narrowed_question(chosen)
            conv.last_response = text
        else:
            text = _say("clarifier_kept_none", question=conv.last_response or "").strip()
        return Turn(TurnKind.QUESTION, text, conv.state)

    def _point_second(self, conv: ConversationState, update: PointingUpdate) -> Turn | None:
        """A gesture while "Which bowl do you mean?" is open: pointing at exactly one of
        those objects answers it; anything else answers nothing."""
        second = conv.second
        assert second is not None
        ids = {e.id for e in update.candidates}
        chosen = [e for e in second.candidates if e.id in ids]
        if len(chosen) != 1:
            self._save(conv)
            return None
        turn = self._resolved(conv, second.call, second.grounded, second.nlu_output,
                              second.rejected, second=chosen[0])
        return self._finish(conv, turn)

    def _out_of_scope(self, conv: ConversationState, utterance: str, scope: Scope) -> Turn:
        """No request in the utterance: say what the robot can do (or suggest something for
        a stated need); nothing goes to the NLU and the dialog state does not change."""
        needs = prompts.load("dialog").get("needs", {})
        said = [str(needs[w]) for w in split_words(utterance) if w in needs]
        if said:
            text = said[0]
        elif scope is Scope.QUESTION:
            text = _say("out_of_scope_question")
        else:
            text = _say("out_of_scope")
        self._log(conv, EventKind.OUT_OF_SCOPE, text=utterance, scope=scope.value)
        return Turn(TurnKind.INFO, text, conv.state)

    # ----------------------------------------------------------------- outcomes

    def _question(self, conv: ConversationState, text: str, output: str) -> Turn:
        if conv.rounds >= self.max_rounds:
            return self._gave_up(conv, _say("gave_up"), output)
        conv.state = DialogState.AWAITING_CLARIFICATION
        conv.question_at = self.clock()
        conv.last_response = text
        conv.asked_among = len(conv.cache.entries)
        return Turn(TurnKind.QUESTION, text, conv.state, nlu_output=output)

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
        return Turn(TurnKind.CONFIRMATION, text, conv.state, grounded=candidate,
                    nlu_output=output)

    def _resolved(
        self, conv: ConversationState, call: ApiCall, grounded: CacheEntry | None, output: str,
        rejected: Sequence[int] = (), *, second: CacheEntry | None = None,
    ) -> Turn:
        conv.state = DialogState.RESOLVED
        conv.pending = None
        conv.second = None
        conv.question_at = None
        conv.last_response = call.format()
        # Kept so that "no, the other one" can move on to the next candidate.
        conv.resolved = (PendingConfirmation(call, grounded, output, list(rejected))
                         if grounded is not None else None)
        return Turn(TurnKind.API_CALL, call.format(), conv.state, api_call=call,
                    grounded=grounded, nlu_output=output, second=second)

    def _cancel(self, conv: ConversationState) -> Turn:
        self._clear_query(conv, DialogState.IDLE)
        text = _say("cancelled")
        conv.last_response = text
        return Turn(TurnKind.INFO, text, conv.state)

    def _gave_up(self, conv: ConversationState, text: str, output: str | None) -> Turn:
        conv.state = DialogState.GAVE_UP
        conv.pending = None
        conv.second = None
        conv.question_at = None
        conv.last_response = text
        return Turn(TurnKind.GAVE_UP, text, conv.state, nlu_output=output)

    def _malformed(
        self, conv: ConversationState, source: str, prediction: NluPrediction, error: str
    ) -> Turn:
        """Output that breaks the grammar is never acted on: log it, ask generically, and
        treat the next utterance as a fresh (rephrased) query."""
        self._log(conv, EventKind.MALFORMED_NLU, source=source, output=prediction.text,
                  error=error, **_details(prediction))
        conv.state = DialogState.IDLE
        conv.pending = None
        conv.second = None
        conv.question_at = None
        text = _say("malformed_nlu")
        conv.last_response = text
        return Turn(TurnKind.QUESTION, text, conv.state, nlu_output=prediction.text,
                    malformed=True)

    # ----------------------------------------------------------------- helpers

    @staticmethod
    def _clear_query(conv: ConversationState, state: DialogState) -> None:
        """The one reset of the query state: no open question, rounds or held candidate,
        and the cache back to the whole gesture (unfiltered)."""
        conv.state = state
        conv.rounds = 0
        conv.pending = None
        conv.resolved = None
        conv.second = None
        conv.question_at = None
        conv.cache = conv.gesture.copy()

    def _interpret(self, sources: list[str]) -> list[NluPrediction]:
        """One NluPrediction per source. A reply of the wrong length counts as malformed
        for every source."""
        predictions = list(self.nlu.predict_detailed(sources, num_beams=self.num_beams))
        if len(predictions) != len(sources):
            error = f"the NLU returned {len(predictions)} outputs for {len(sources)} sources"
            return [NluPrediction(source=s, malformed=error) for s in sources]
        return predictions

    def _image_path(self, candidates: Sequence[CacheEntry]) -> str | None:
        for entry in candidates:
            if entry.image:
                return entry.image
        return self.perception.image_path() if self.perception is not None else None

    def _why_no_answer(
        self, conv: ConversationState, update: PointingUpdate, changed: bool
    ) -> str | None:
        """The chat's note on a gesture that answered no open question, with the real time."""
        if not conv.state.awaiting or conv.question_at is None:
            return None
        if not update.pointing:
            return _say("gesture_none")
        if not changed:
            return _say("gesture_same")
        elapsed = update.at - conv.question_at
        if elapsed > self.pointing_window_s:
            return _say("gesture_late", elapsed=f"{elapsed:.1f}",
                        window=f"{self.pointing_window_s:g}")
        return None

    def _in_window(self, conv: ConversationState, at: float) -> bool:
        if not conv.state.awaiting or conv.question_at is None:
            return False
        return conv.question_at <= at <= conv.question_at + self.pointing_window_s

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
            conv.gesture.updated_at = update.at
            return False
        gesture = PointingCache()
        gesture.update(update.candidates, update.pointing, update.at)
        conv.gesture = gesture
        conv.cache = gesture.copy()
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
        conv.turns.append(turn)
        self._log(conv, EventKind.SYSTEM_SAID, turn=turn.to_dict())
        self._save(conv)
        return turn

    def _log(self, conv: ConversationState, kind: EventKind, **data: Any) -> None:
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


def _details(prediction: NluPrediction) -> dict[str, Any]:
    """What the event log keeps of a prediction besides its text (only what is set)."""
    details: dict[str, Any] = {}
    if prediction.meaning is not None:
        details["meaning"] = prediction.meaning.format()
    elif prediction.raw:
        details["meaning"] = prediction.raw
    for key in ("malformed", "input_error", "rank", "mended_from", "misfit"):
        value = getattr(prediction, key)
        if value:
            details[key] = value
    return details
