"""The confidence gate's rule, in one place for the chat, the service and the bench: words
the recognizer is not sure of are not acted on (asked again), except small talk.

Why the exception: the gate is there so the robot does not do the wrong thing on a misheard
request; small talk ("good job", "goodbye") only gets a short reply and changes nothing, so
asking it again would cost the user a turn for nothing (and a request misheard as small
talk is answered "Goodbye!", not acted on).
"""
from __future__ import annotations


def acted_on(text: str, unsure: bool) -> bool:
    """May these heard words go to the dialog? (Nothing heard never does.)"""
    from dialog_agent.dialog.utterance_parts import social_kind

    return bool(text) and (not unsure or social_kind(text) is not None)
