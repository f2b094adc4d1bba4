"""How a step ends: a question, a confirmation question, an API call, a cancel, giving up,
or refusing malformed NLU output. Each makes its transition and returns the Turn."""
from __future__ import annotations

from typing import Sequence

from dialog_agent.cache import SeenObject
from dialog_agent.dialog.context import StepContext, prediction_details
from dialog_agent.dialog.state import (
    ConversationState,
    EventKind,
    PendingConfirmation,
    Turn,
    TurnKind,
)
from dialog_agent.dialog.utterances import describe, dialog_sentence
from dialog_agent.nlu.base import NluPrediction
from dialog_agent.nlu_io import ApiCall


def question(ctx: StepContext, conv: ConversationState, text: str, output: str) -> Turn:
    """Ask `text` (AWAITING_CLARIFICATION), or give up when the rounds are spent."""
    if conv.rounds >= ctx.settings.max_rounds:
        return gave_up(conv, dialog_sentence("gave_up"), output)
    conv.ask(text, ctx.clock())
    return Turn(TurnKind.QUESTION, text, conv.state, nlu_output=output)


def ask_confirmation(
    ctx: StepContext, conv: ConversationState, call: ApiCall, candidate: SeenObject,
    output: str, rejected: Sequence[int],
) -> Turn:
    """Hold the grounded call and ask "Do you mean the red cup?"."""
    at = ctx.clock()
    name = describe(candidate)
    text = dialog_sentence("confirm_question", object=name, the_object=f"the {name}")
    conv.ask_confirmation(PendingConfirmation(call, candidate, output, list(rejected)), text, at)
    return Turn(TurnKind.CONFIRMATION, text, conv.state, grounded=candidate,
                nlu_output=output)


def resolved(
    conv: ConversationState, call: ApiCall, grounded: SeenObject | None, output: str,
    rejected: Sequence[int] = (), *, second: SeenObject | None = None,
) -> Turn:
    """The call goes out (RESOLVED)."""
    conv.resolve(call, grounded, output, rejected)
    return Turn(TurnKind.API_CALL, call.format(), conv.state, api_call=call,
                grounded=grounded, nlu_output=output, second=second)


def cancel(conv: ConversationState) -> Turn:
    """"Cancel" while a question is open: the request is dropped."""
    text = dialog_sentence("cancelled")
    conv.drop_query(text)
    return Turn(TurnKind.INFO, text, conv.state)


def gave_up(conv: ConversationState, text: str, output: str | None) -> Turn:
    """No more questions: GAVE_UP; the next utterance is a new query."""
    conv.give_up(text)
    return Turn(TurnKind.GAVE_UP, text, conv.state, nlu_output=output)


def malformed(
    ctx: StepContext, conv: ConversationState, source: str, prediction: NluPrediction,
    error: str,
) -> Turn:
    """Output that breaks the grammar is never acted on: log it, ask generically, and
    treat the next utterance as a fresh (rephrased) query."""
    ctx.log(conv, EventKind.MALFORMED_NLU, source=source, output=prediction.text,
            error=error, **prediction_details(prediction))
    text = dialog_sentence("malformed_nlu")
    conv.refuse_output(text)
    return Turn(TurnKind.QUESTION, text, conv.state, nlu_output=prediction.text,
                malformed=True)
