"""An answer to "Do you mean the red cup?": yes sends the held call; no moves on to the
next most likely candidate the ORIGINAL query fits; anything else asks again."""
from __future__ import annotations

from dialog_agent.cache import SeenObject
from dialog_agent.dialog.context import StepContext, prediction_details
from dialog_agent.dialog.state import ConversationState, EventKind, Turn, TurnKind
from dialog_agent.dialog.steps.outcomes import ask_confirmation, gave_up
from dialog_agent.dialog.steps.second_object import deliver
from dialog_agent.dialog.utterances import (
    describe,
    dialog_sentence,
    match_answer,
    unsaid_argument,
)
from dialog_agent.nlu_io import Source


def answer_confirmation(ctx: StepContext, conv: ConversationState, utterance: str) -> Turn:
    """Yes, no ("no, the green one" narrows the rest) or unclear."""
    pending = conv.pending
    assert pending is not None
    answer, rest = match_answer(utterance)
    if answer == "yes":
        return deliver(ctx, conv, pending.call, pending.candidate, pending.nlu_output,
                       pending.rejected)
    if answer is None:
        conv.ask_again(ctx.clock())
        name = describe(pending.candidate)
        text = dialog_sentence("confirm_unclear", object=name, the_object=f"the {name}")
        return Turn(TurnKind.CONFIRMATION, text, conv.state, grounded=pending.candidate)
    rejected = pending.rejected + [pending.candidate.id]
    remaining = [e for e in conv.gesture.entries if e.id not in rejected]
    if rest and remaining and ctx.clarifier is not None:  # "no, the green one"
        kept = set(ctx.filter(conv, rest, remaining))
        remaining = [e for e in remaining if e.id in kept] or remaining
    return next_candidate(ctx, conv, remaining, rejected)


def next_candidate(
    ctx: StepContext, conv: ConversationState, entries: list[SeenObject], rejected: list[int]
) -> Turn:
    """The most likely remaining candidate the ORIGINAL query fits (asked by running the
    NLU on each candidate alone: "this apple" does not fit a cup), to be confirmed."""
    query = conv.original_query
    assert query is not None
    ordered = sorted(entries, key=lambda e: -e.score)  # stable: cache order on ties
    sources = [Source(True, (e.label,), query).format() for e in ordered]
    predictions = ctx.interpret(sources) if sources else []
    for entry, source, prediction in zip(ordered, sources, predictions):
        ctx.log(conv, EventKind.NLU_RAN, source=source, output=prediction.text,
                **prediction_details(prediction))
        decision = prediction.decision
        if decision is None:
            ctx.log(conv, EventKind.MALFORMED_NLU, source=source, output=prediction.text,
                    error=prediction.input_error or prediction.malformed or "no decision",
                    **prediction_details(prediction))
            continue
        if (decision.is_api_call and decision.call is not None and decision.grounded == 0
                and unsaid_argument(decision.call, query) is None):
            return ask_confirmation(ctx, conv, decision.call, entry, decision.text, rejected)
    return gave_up(conv, dialog_sentence("confirm_exhausted"), None)
