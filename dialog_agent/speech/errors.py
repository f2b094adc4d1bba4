"""The errors of the speech parts; each message is one line a user can act on."""
from __future__ import annotations


class SpeechError(ValueError):
    """A bad input (an unreadable WAV, an unknown voice): one line, the caller goes on."""


class SpeechUnavailable(RuntimeError):
    """A speech part cannot run here (no PortAudio, no sound card, no espeak-ng, no
    pocketsphinx): one line saying why, and the chat stays in text."""
