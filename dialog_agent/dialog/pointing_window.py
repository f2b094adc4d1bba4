"""The pointing window (DESIGN §5.2): a new gesture answers an open question only when it
comes within `pointing_window_s` after it; otherwise the chat says why it answered nothing."""
from __future__ import annotations

from dialog_agent.dialog.state import ConversationState
from dialog_agent.dialog.utterances import dialog_sentence
from dialog_agent.perception.base import PointingUpdate


def in_window(conv: ConversationState, at: float, window_s: float) -> bool:
    """Is a question open, asked at most `window_s` seconds before `at`?"""
    if not conv.state.awaiting or conv.question_at is None:
        return False
    return conv.question_at <= at <= conv.question_at + window_s


def why_no_answer(
    conv: ConversationState, update: PointingUpdate, changed: bool, window_s: float
) -> str | None:
    """The chat's note on a gesture that answered no open question, with the real time."""
    if not conv.state.awaiting or conv.question_at is None:
        return None
    if not update.pointing:
        return dialog_sentence("gesture_none")
    if not changed:
        return dialog_sentence("gesture_same")
    elapsed = update.at - conv.question_at
    if elapsed > window_s:
        return dialog_sentence("gesture_late", elapsed=f"{elapsed:.1f}", window=f"{window_s:g}")
    return None
