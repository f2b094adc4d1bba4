"""Speech in for the service: a recording sent for a message is decoded, transcribed with
the words of the conversation's objects, and then handled exactly like a typed message.

Why one shared recognizer behind a lock: a pocketsphinx decoder holds the state of one
utterance at a time and is not safe to call from two threads, while loading it (the domain
language model, built once and cached) takes seconds to a minute. So the server loads it
on the first recording, not at start (a robot that never sends audio never pays for it),
and decodes one recording at a time; a decode is a fraction of the audio's length, so
the queue stays short for a few robots. Labels added for one conversation stay known to
the decoder (its dictionary only grows), which is harmless: a word the language model
gives no context still needs the audio to match it.
"""
from __future__ import annotations

import threading
from dataclasses import dataclass
from typing import Callable, Iterable, Protocol

from dialog_agent.speech.audio import Audio, decode_wav
from dialog_agent.speech.defaults import MIN_CONFIDENCE
from dialog_agent.speech.errors import SpeechError, SpeechUnavailable


class Transcribing(Protocol):
    """What the service needs of a recognizer (`dialog_agent.speech.asr.Recognizer`)."""

    def add_labels(self, labels: Iterable[str]) -> list[str]: ...
    def transcribe(self, audio: Audio, answering: bool = False) -> "Heard": ...


class Heard(Protocol):
    """A transcript: its words; `confidence` and `unsure` where the recognizer tells them
    (`asr.Transcript` does; one that does not is taken as sure)."""

    text: str


class BadRecording(ValueError):
    """The body is not a usable recording (422), or too long for one utterance."""


class NoRecognizer(RuntimeError):
    """Speech recognition cannot run on this server (503): pocketsphinx is missing."""


@dataclass(frozen=True)
class Hearing:
    """What one recording gave: the words ("" when nothing was heard), the lowest posterior
    of a word, and whether that is below the recognizer's minimum (asked again, not acted on)."""

    text: str
    confidence: float = 1.0
    unsure: bool = False


def default_recognizer(domain=None, min_confidence: float = MIN_CONFIDENCE) -> Transcribing:
    """pocketsphinx with the language model of `domain` (the served one; None: the kitchen);
    transcripts less sure than `min_confidence` are `unsure`."""
    import logging

    from dialog_agent.speech.asr import Recognizer

    log = logging.getLogger("dialog_agent.serve")
    return Recognizer(announce=lambda: log.warning(
        "building the speech language model (once, about a minute)"), domain=domain,
        min_confidence=min_confidence)


class SharedRecognizer:
    """One recognizer per server, made on first use by `make`, called by one thread at a time."""

    def __init__(self, make: Callable[[], Transcribing] = default_recognizer) -> None:
        self._make = make
        self._recognizer: Transcribing | None = None
        self._lock = threading.Lock()

    def hear(self, wav: bytes, labels: Iterable[str], max_seconds: float,
             answering: bool = False) -> Hearing:
        """The words of the WAV in `wav`, the words of `labels` added first; `answering`:
        the conversation has a question open (the answer model hears it).
        BadRecording (one line) for a body that is not a WAV or is too long;
        NoRecognizer when recognition is not installed."""
        try:
            audio = decode_wav(wav, "body")
        except SpeechError as error:
            raise BadRecording(str(error)) from None
        if audio.seconds > max_seconds:
            raise BadRecording(f"body: {audio.seconds:.1f} s of audio; one message is at most "
                               f"{max_seconds:g} s")
        with self._lock:
            recognizer = self._loaded()
            recognizer.add_labels(labels)
            heard = recognizer.transcribe(audio, answering=answering)
            return Hearing(heard.text, getattr(heard, "confidence", 1.0), getattr(heard, "unsure", False))

    def _loaded(self) -> Transcribing:
        if self._recognizer is None:
            try:
                self._recognizer = self._make()
            except SpeechUnavailable as error:
                raise NoRecognizer(f"speech recognition is not available on this server "
                                   f"({error})") from None
        return self._recognizer
