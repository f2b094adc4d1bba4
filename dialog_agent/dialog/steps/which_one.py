"""The NLU asks which candidate is meant: the request's own words may already say it
("the red cup", "the left one", "the second cup"); else the question is asked, naming
what is left when the candidates were narrowed."""
from __future__ import annotations

from dialog_agent.cache import SeenObject
from dialog_agent.decision import Decision
from dialog_agent.dialog.context import StepContext
from dialog_agent.dialog.scene_context import elsewhere, seen_elsewhere_text
from dialog_agent.dialog.state import ConversationState, Turn
from dialog_agent.dialog.steps.outcomes import question
from dialog_agent.dialog.steps.second_object import confirm_or_deliver
from dialog_agent.dialog.utterances import (
    about_pointed,
    dialog_sentence,
    hint_fits,
    narrowed_question,
    with_object,
)

# Responses that ask which of the pointed candidates is meant: words of the request itself
# ("the red cup", "the left one") may already say it.
WHICH_ONE_RESPONSES = frozenset({"multiple_hint", "which_one_class", "point_or_describe",
                                 "only_see_list", "cannot_see_hint_but_one"})


def which_one(ctx: StepContext, conv: ConversationState, decision: Decision) -> Turn:
    """The NLU asks which candidate is meant. The clarifier reads the request's words over
    the candidates, as it reads answers. One fits: it is grounded in the call the NLU read.
    Several (fewer than all) fit: they are kept and the question names them. Else, and
    after an answer narrowed the candidates to several, the question says what is left."""
    cache = conv.cache
    chosen = request_selects(ctx, conv, decision)
    if chosen is not None and len(chosen) == 1:
        read = decision.read_as
        assert read is not None and read.grounded_index is not None
        call = with_object(read, read.grounded_index, chosen[0].label.strip().lower())
        return confirm_or_deliver(ctx, conv, call, chosen[0], decision.text)
    if chosen:
        conv.narrow([e.id for e in chosen])
        return question(ctx, conv, narrowed_question(chosen), decision.text)
    # Fewer than the gesture (a described answer) or than the last question was about
    # (a better gesture): say what is left.
    left = len(cache.entries)
    narrowed = 1 < left and (left < len(conv.gesture.entries)
                             or (conv.rounds > 0 and left < conv.asked_among))
    if narrowed and decision.response_key in WHICH_ONE_RESPONSES:
        return question(ctx, conv, narrowed_question(cache.entries), decision.text)
    seen = elsewhere(ctx, decision, cache)
    if seen and decision.read_as is not None and decision.read_as.grounded_index is not None:
        hint = decision.read_as.args[decision.read_as.grounded_index][1:].strip()
        key, fields = seen_elsewhere_text(seen, hint)
        return question(ctx, conv, dialog_sentence(key, **fields), decision.text)
    return question(ctx, conv, decision.text, decision.text)


def request_selects(
    ctx: StepContext, conv: ConversationState, decision: Decision
) -> list[SeenObject] | None:
    """The candidates the words of the request select, when they select some but not
    all of several (or the one left); None when they say nothing about which."""
    read = decision.read_as
    entries = list(conv.cache.entries)
    if (ctx.clarifier is None or read is None or read.grounded_index is None
            or decision.response_key not in WHICH_ONE_RESPONSES or not conv.cache.pointing
            or not entries or conv.original_query is None):
        return None
    hint = read.args[read.grounded_index][1:]
    kept = set(ctx.filter(conv, about_pointed(conv.original_query, read), entries))
    named = [e for e in entries if hint_fits(hint, e, ctx.domain)]
    chosen = [e for e in named if e.id in kept]
    if not chosen or (len(chosen) == len(named) > 1):  # the words only name the kind
        return None
    return chosen
