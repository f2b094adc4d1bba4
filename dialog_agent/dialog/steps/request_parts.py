"""A request as people say it: the reason set aside ("..., I need to cut some paper"), the
coordinated parts ("the fork and the knife", "wash it and then put it away") queued and run
one after the other, each a query of its own; the calls go out in the order said."""
from __future__ import annotations

from dataclasses import replace

from dialog_agent.dialog.context import StepContext
from dialog_agent.dialog.state import ConversationState, DialogState, EventKind, Turn, TurnKind
from dialog_agent.dialog.steps.query import run_nlu
from dialog_agent.dialog.utterance_parts import refer_back, split_requests, without_reasons
from dialog_agent.dialog.utterances import dialog_sentence
from dialog_agent.labels import join_words
from dialog_agent.nlu_io import ApiCall


def start_request(ctx: StepContext, conv: ConversationState, utterance: str) -> Turn:
    """A new request: its first part becomes the query, the others wait in the queue."""
    request, reasons = without_reasons(utterance, ctx.domain)
    parts = split_requests(request, ctx.domain)
    if reasons or len(parts) > 1:
        ctx.log(conv, EventKind.UTTERANCE_PARTS, text=utterance, requests=parts,
                reasons=reasons)
    conv.begin_query(parts[0], parts[1:])
    return continue_parts(ctx, conv, run_nlu(ctx, conv))


def continue_parts(ctx: StepContext, conv: ConversationState, turn: Turn) -> Turn:
    """After an API call, the next queued part runs at once; the calls that went out are
    the reply's `before`, so the executive gets every call in order. A part that needs a
    question stops the run; its answer continues it (the manager calls this again). A part
    that ends the dialog without a call (gave up, not understood) says which parts are
    left undone: none is dropped without a word."""
    earlier: list[Turn] = []
    while turn.kind is TurnKind.API_CALL and conv.queued and turn.api_call is not None:
        earlier += [*turn.before, replace(turn, before=())]
        said = conv.queued[0]
        part = refer_back(said, _object_of(turn.api_call))
        conv.begin_query(part, conv.queued[1:])
        acted_on = turn.grounded
        in_cache = acted_on is not None and acted_on.id in {e.id for e in conv.cache.entries}
        if part != said and in_cache:
            conv.narrow([acted_on.id])  # "it" is the very object the last call acted on
        turn = run_nlu(ctx, conv)
    if conv.queued and conv.state in (DialogState.GAVE_UP, DialogState.IDLE):
        parts = join_words([f'"{part}"' for part in conv.drop_parts()])
        turn = replace(turn, text=dialog_sentence("parts_dropped", said=turn.text, parts=parts))
    if not earlier:
        return turn
    return replace(turn, before=tuple(earlier) + turn.before)


def _object_of(call: ApiCall) -> str:
    """What "it" in the next part names: the call's pointed object, else its first argument."""
    slot = call.grounded_index
    return call.args[slot][1:] if slot is not None else call.args[0]
