"""The second object: "put this in the bowl" with two bowls asks "Which bowl do you mean?"
before the call goes out, and reads the answer (words or a gesture)."""
from __future__ import annotations

from typing import Sequence

from dialog_agent.cache import SeenObject
from dialog_agent.dialog.context import StepContext
from dialog_agent.dialog.state import ConversationState, SecondObject, Turn, TurnKind
from dialog_agent.dialog.steps.outcomes import ask_confirmation, gave_up, question, resolved
from dialog_agent.dialog.utterances import (
    bare_noun,
    dialog_sentence,
    hint_fits,
    narrowed_question,
    only_attributes,
)
from dialog_agent.nlu_io import ApiCall
from dialog_agent.perception.base import PointingUpdate


def deliver(
    ctx: StepContext, conv: ConversationState, call: ApiCall, grounded: SeenObject | None,
    output: str, rejected: Sequence[int] = (),
) -> Turn:
    """The call goes out, unless its other argument names several visible objects
    ("put this in the bowl" with two bowls): then the robot asks which one first."""
    found = second_candidates(ctx, call, grounded)
    if found is None:
        return resolved(conv, call, grounded, output, rejected)
    slot, candidates = found
    if len(candidates) == 1:
        return resolved(conv, call, grounded, output, rejected, second=candidates[0])
    conv.hold_second(SecondObject(call, grounded, output, slot, candidates, list(rejected)))
    labels = {e.label for e in candidates}
    if len(labels) == 1:
        text = ctx.domain.sentence("which_one_class", A=candidates[0].label)
    else:
        text = narrowed_question(candidates)
    return question(ctx, conv, text, output)


def confirm_or_deliver(
    ctx: StepContext, conv: ConversationState, call: ApiCall, grounded: SeenObject,
    output: str, rejected: Sequence[int] = (),
) -> Turn:
    """A grounded call: confirmed first when confirm=True, else delivered."""
    if ctx.settings.confirm:
        return ask_confirmation(ctx, conv, call, grounded, output, rejected)
    return deliver(ctx, conv, call, grounded, output, rejected)


def second_candidates(
    ctx: StepContext, call: ApiCall, grounded: SeenObject | None
) -> tuple[int, list[SeenObject]] | None:
    """The visible objects (besides the grounded one) that the call's other argument
    names, narrowed by its own describing words ("the blue bowl"); None if none."""
    slot = call.grounded_index
    if slot is None or len(call.args) != 2 or ctx.perception is None:
        return None
    other = 1 - slot
    arg = call.args[other]
    matches = [o for o in ctx.visible()
               if (grounded is None or o.id != grounded.id)
               and hint_fits(arg, o, ctx.domain)]
    if not matches or only_attributes(arg):
        return None
    if len(matches) > 1 and ctx.clarifier is not None and arg != bare_noun(arg):
        result = ctx.clarifier.clarify(arg, matches, ctx.image_path(matches))
        kept = [o for o in matches if o.id in set(result.kept)]
        matches = kept or matches
    return other, matches


def answer_second(ctx: StepContext, conv: ConversationState, utterance: str) -> Turn:
    """An answer to "Which bowl do you mean?" about the call's other argument."""
    second = conv.second
    assert second is not None
    conv.next_round()
    kept = set(ctx.filter(conv, utterance, second.candidates)) if ctx.clarifier else set()
    chosen = [e for e in second.candidates if e.id in kept]
    if len(chosen) == 1:
        return resolved(conv, second.call, second.grounded, second.nlu_output,
                        second.rejected, second=chosen[0])
    if conv.rounds >= ctx.settings.max_rounds:
        return gave_up(conv, dialog_sentence("gave_up"), None)
    conv.ask_again(ctx.clock())
    if 1 < len(chosen) < len(second.candidates):
        text = narrowed_question(chosen)
        conv.narrow_second(chosen, text)
    else:
        text = dialog_sentence("clarifier_kept_none", question=conv.last_response or "").strip()
    return Turn(TurnKind.QUESTION, text, conv.state)


def point_second(conv: ConversationState, update: PointingUpdate) -> Turn | None:
    """A gesture while "Which bowl do you mean?" is open: pointing at exactly one of
    those objects answers it; anything else answers nothing (None)."""
    second = conv.second
    assert second is not None
    ids = {e.id for e in update.candidates}
    chosen = [e for e in second.candidates if e.id in ids]
    if len(chosen) != 1:
        return None
    return resolved(conv, second.call, second.grounded, second.nlu_output,
                    second.rejected, second=chosen[0])
