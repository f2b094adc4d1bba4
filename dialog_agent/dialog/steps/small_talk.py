"""Small talk ("thanks", "hello", "good job"): a short social reply from prompts/, and no
state change; an open question stays open and is asked again after the reply."""
from __future__ import annotations

import prompts
from dialog_agent.dialog.context import StepContext
from dialog_agent.dialog.state import ConversationState, EventKind, Turn, TurnKind
from dialog_agent.dialog.utterances import dialog_sentence


def small_talk(ctx: StepContext, conv: ConversationState, utterance: str, kind: str) -> Turn:
    """The social reply of `kind` (a key of prompts/dialog.yaml `social`), logged."""
    reply = str(prompts.load("dialog")["social"][kind])
    if conv.state.awaiting and conv.last_response:
        reply = dialog_sentence("social_then_question", reply=reply, question=conv.last_response)
    ctx.log(conv, EventKind.OUT_OF_SCOPE, text=utterance, scope="social", social=kind)
    return Turn(TurnKind.INFO, reply, conv.state)
