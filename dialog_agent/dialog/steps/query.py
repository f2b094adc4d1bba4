"""A request: the NLU reads p | labels | the ORIGINAL query on the current cache, and
what it decided becomes a call, a question or a refusal of malformed output. (A new
request starts in `request_parts.start_request`, which sets the query.)"""
from __future__ import annotations

from dialog_agent.dialog.context import StepContext, prediction_details
from dialog_agent.dialog.hint_wording import attribute_as_noun
from dialog_agent.dialog.pointed_slot import generic_as_pointed, needs_gesture
from dialog_agent.dialog.scene_context import seen_object
from dialog_agent.dialog.state import ConversationState, EventKind, Turn
from dialog_agent.dialog.steps.outcomes import malformed, question
from dialog_agent.dialog.steps.second_object import confirm_or_deliver, deliver
from dialog_agent.dialog.steps.which_one import which_one
from dialog_agent.dialog.utterances import dialog_sentence, unsaid_argument
from dialog_agent.nlu_io import Source


def run_nlu(ctx: StepContext, conv: ConversationState) -> Turn:
    """NLU(p | labels | ORIGINAL query) on the current cache, and what it decided."""
    assert conv.original_query is not None
    cache = conv.cache
    source = Source(cache.pointing, tuple(cache.labels), conv.original_query).format()
    prediction = ctx.interpret([source])[0]
    ctx.log(conv, EventKind.NLU_RAN, source=source, output=prediction.text,
            **prediction_details(prediction))
    decision = prediction.decision
    if decision is None:
        reason = prediction.input_error or prediction.malformed or "the NLU decided nothing"
        return malformed(ctx, conv, source, prediction, reason)
    decision = attribute_as_noun(generic_as_pointed(decision, cache, ctx.domain), cache, ctx.domain)
    if needs_gesture(decision, cache, ctx.domain):
        return question(ctx, conv, dialog_sentence("point_please"), decision.text)
    if not decision.is_api_call or decision.call is None:
        return which_one(ctx, conv, decision)
    unsaid = unsaid_argument(decision.call, conv.original_query)
    if unsaid is not None:
        reason = f"the argument {unsaid!r} is not in the request"
        return malformed(ctx, conv, source, prediction, reason)
    if decision.grounded is None:
        seen = None if cache.pointing else seen_object(ctx, decision.call, decision.read_as)
        if seen is not None:  # no gesture, and the robot sees the one object named
            return confirm_or_deliver(ctx, conv, decision.call, seen, decision.text)
        return deliver(ctx, conv, decision.call, None, decision.text)
    if not 0 <= decision.grounded < len(cache.entries):
        reason = f"grounded index {decision.grounded} names none of {cache.labels}"
        return malformed(ctx, conv, source, prediction, reason)
    grounded = cache.entries[decision.grounded]
    return confirm_or_deliver(ctx, conv, decision.call, grounded, decision.text)
