""""No, the other one" after a grounded call went out: the next candidate, with the verb
and the other argument of the call unchanged."""
from __future__ import annotations

from dialog_agent.cache import SeenObject
from dialog_agent.dialog.context import StepContext
from dialog_agent.dialog.state import ConversationState, Turn, TurnKind
from dialog_agent.dialog.steps.second_object import confirm_or_deliver
from dialog_agent.dialog.utterances import describe, dialog_sentence, match_answer, with_object


def correct(ctx: StepContext, conv: ConversationState, utterance: str) -> Turn:
    """The next candidate of the same gesture (the same label first: "the other one" is
    another of its kind), else another object of that kind in the scene; confirmed first
    when confirm=True. None left: the request is dropped."""
    last = conv.resolved
    assert last is not None
    rejected = last.rejected + [last.candidate.id]
    _, rest = match_answer(utterance)
    remaining = _others(ctx, conv, rest or utterance, last.candidate.label, rejected)
    if not remaining:
        name = describe(last.candidate)
        text = dialog_sentence("correction_none", object=name, the_object=f"the {name}")
        conv.drop_query(text)
        return Turn(TurnKind.INFO, text, conv.state)
    label = last.candidate.label
    entry = sorted(remaining, key=lambda e: (e.label != label, -e.score))[0]
    slot = last.call.grounded_index
    assert slot is not None
    call = with_object(last.call, slot, entry.label.strip().lower())
    conv.restart_rounds()
    return confirm_or_deliver(ctx, conv, call, entry, last.nlu_output, rejected)


def _others(
    ctx: StepContext, conv: ConversationState, said: str, label: str, rejected: list[int]
) -> list[SeenObject]:
    """The objects `said` ("no, the green one", "the other cup") fits among the rest of
    the gesture, else among the other objects of the same kind in the scene."""
    gesture = [e for e in conv.gesture.entries if e.id not in rejected]
    pointed = {e.id for e in gesture}
    scene = [o for o in ctx.visible()
             if o.label == label and o.id not in rejected and o.id not in pointed]
    remaining: list[SeenObject] = []
    for pool in (gesture, scene):
        remaining = ctx.fitting(conv, said, pool)
        if remaining:
            break
    return remaining
