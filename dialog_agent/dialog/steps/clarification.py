"""An answer to a follow-up question, in words or by a better gesture: the candidates are
narrowed and the NLU re-run on the ORIGINAL query."""
from __future__ import annotations

from dialog_agent.dialog.context import StepContext, prediction_details
from dialog_agent.dialog.state import ConversationState, EventKind, Turn, TurnKind
from dialog_agent.dialog.steps.outcomes import gave_up
from dialog_agent.dialog.steps.query import run_nlu
from dialog_agent.dialog.steps.second_object import confirm_or_deliver
from dialog_agent.dialog.utterances import dialog_sentence, unsaid_argument
from dialog_agent.nlu_io import Source


def clarify(ctx: StepContext, conv: ConversationState, utterance: str) -> Turn:
    """The clarifier keeps the candidates the answer fits; the NLU reads the rest. When
    it keeps none, the candidates stay and the question is asked again (or the robot gives
    up after `max_rounds`)."""
    conv.next_round()
    candidates = list(conv.cache.entries)
    if not candidates and not conv.cache.pointing:
        turn = answer_from_the_scene(ctx, conv, utterance)
        if turn is not None:
            return turn
    if candidates and ctx.clarifier is not None:
        kept = ctx.filter(conv, utterance, candidates)
        if not kept:
            if conv.rounds >= ctx.settings.max_rounds:
                return gave_up(conv, dialog_sentence("gave_up"), None)
            conv.ask_again(ctx.clock())
            asked = conv.last_response or ""
            text = dialog_sentence("clarifier_kept_none", question=asked).strip()
            return Turn(TurnKind.QUESTION, text, conv.state)
        conv.narrow(kept)
    return run_nlu(ctx, conv)


def answer_from_the_scene(
    ctx: StepContext, conv: ConversationState, utterance: str
) -> Turn | None:
    """No gesture ("I do not see you pointing"), and the answer describes exactly one object
    the robot sees ("the banana"): the NLU reads the original query with that object as the
    one candidate (as a "no" to a confirmation moves on); None when the words pick no one
    object or the query does not fit it."""
    seen = ctx.visible()
    if not seen or ctx.clarifier is None or conv.original_query is None:
        return None
    kept, _ = ctx.filter_explained(conv, utterance, seen)
    if len(kept) != 1:
        return None
    (chosen,) = [o for o in seen if o.id == kept[0]]
    source = Source(True, (chosen.label,), conv.original_query).format()
    prediction = ctx.interpret([source])[0]
    ctx.log(conv, EventKind.NLU_RAN, source=source, output=prediction.text,
            **prediction_details(prediction))
    decision = prediction.decision
    if (decision is None or not decision.is_api_call or decision.call is None
            or decision.grounded != 0 or unsaid_argument(decision.call, conv.original_query)):
        return None
    return confirm_or_deliver(ctx, conv, decision.call, chosen, decision.text)


def answer_by_gesture(ctx: StepContext, conv: ConversationState) -> Turn:
    """A new gesture within the pointing window (already the cache): one more round, and
    it replaces a candidate awaiting confirmation."""
    conv.next_round()
    conv.drop_pending()
    return run_nlu(ctx, conv)
