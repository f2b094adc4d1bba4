"""No request in the utterance: say what the robot can do (or suggest something for a
stated need); nothing goes to the NLU and the dialog state does not change."""
from __future__ import annotations

import prompts
from dialog_agent.dialog.context import StepContext
from dialog_agent.dialog.scope import Scope
from dialog_agent.dialog.state import ConversationState, EventKind, Turn, TurnKind
from dialog_agent.dialog.utterances import dialog_sentence, split_words


def out_of_scope(
    ctx: StepContext, conv: ConversationState, utterance: str, scope: Scope
) -> Turn:
    """The reply to an utterance that asks the robot to do nothing (logged)."""
    needs = prompts.load("dialog").get("needs", {})
    said = [str(needs[w]) for w in split_words(utterance) if w in needs]
    if said:
        text = said[0]
    elif scope is Scope.QUESTION:
        text = dialog_sentence("out_of_scope_question")
    else:
        text = dialog_sentence("out_of_scope")
    ctx.log(conv, EventKind.OUT_OF_SCOPE, text=utterance, scope=scope.value)
    return Turn(TurnKind.INFO, text, conv.state)
