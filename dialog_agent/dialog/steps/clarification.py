"""An answer to a follow-up question, in words or by a better gesture: the candidates are
narrowed and the NLU re-run on the ORIGINAL query."""
from __future__ import annotations

from dialog_agent.dialog.context import StepContext
from dialog_agent.dialog.state import ConversationState, Turn, TurnKind
from dialog_agent.dialog.steps.outcomes import gave_up
from dialog_agent.dialog.steps.query import run_nlu
from dialog_agent.dialog.utterances import dialog_sentence


def clarify(ctx: StepContext, conv: ConversationState, utterance: str) -> Turn:
    """The clarifier keeps the candidates the answer fits; the NLU reads the rest. When
    it keeps none, the candidates stay and the question is asked again (or the robot gives
    up after `max_rounds`)."""
    conv.next_round()
    candidates = list(conv.cache.entries)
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


def answer_by_gesture(ctx: StepContext, conv: ConversationState) -> Turn:
    """A new gesture within the pointing window (already the cache): one more round, and
    it replaces a candidate awaiting confirmation."""
    conv.next_round()
    conv.drop_pending()
    return run_nlu(ctx, conv)
