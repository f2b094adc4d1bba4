"""Listening: a stream of 16 kHz 16-bit mono frames cut into utterances by pocketsphinx's
Endpointer (voice activity over a short window).

Why a frame-source protocol: the microphone (sounddevice, which needs the PortAudio system
library and a sound card) is one source; tests hand in a fake stream that reads a WAV, so
the whole listening path runs without a sound card.
"""
from __future__ import annotations

from typing import Iterator, Protocol

import numpy as np

from dialog_agent.speech.audio import RATE, Audio
from dialog_agent.speech.errors import SpeechUnavailable

MAX_UTTERANCE_SECONDS = 20.0  # a request is a few seconds; a stuck endpointer is cut here
END_WINDOW_SECONDS = 0.6  # this much non-speech ends an utterance


class FrameSource(Protocol):
    """Something that gives 16 kHz mono 16-bit PCM: `read(n)` returns n bytes, fewer (or
    b"") when the stream has ended."""

    def read(self, size: int) -> bytes: ...


def import_sounddevice():
    """The sounddevice module; SpeechUnavailable (one line) when PortAudio is missing."""
    try:
        import sounddevice
    except ImportError:
        raise SpeechUnavailable("sounddevice is not installed (pip install sounddevice)") from None
    except OSError as error:  # sounddevice raises OSError('PortAudio library not found')
        raise SpeechUnavailable(f"{error}: install the PortAudio system library "
                                "(Debian/Ubuntu: apt install libportaudio2)") from None
    return sounddevice


class Microphone:
    """The default input device as a FrameSource (16 kHz mono int16)."""

    def __init__(self) -> None:
        sounddevice = import_sounddevice()
        try:
            self._stream = sounddevice.RawInputStream(samplerate=RATE, channels=1, dtype="int16")
            self._stream.start()
        except Exception as error:  # PortAudioError, ValueError: no input device
            raise SpeechUnavailable(f"no microphone to listen on ({error})") from None

    def read(self, size: int) -> bytes:
        data, _overflowed = self._stream.read(size // 2)
        return bytes(data)

    def discard_pending(self) -> None:
        """Drop what was recorded while nobody listened (the robot's own spoken reply)."""
        pending = self._stream.read_available
        if pending > 0:
            self._stream.read(pending)

    def close(self) -> None:
        self._stream.stop()
        self._stream.close()


def utterances(source: FrameSource, window: float = END_WINDOW_SECONDS) -> Iterator[Audio]:
    """The utterances in the stream, one Audio each, as the Endpointer finds them (with its
    own lead-in), until the stream ends."""
    from pocketsphinx import Endpointer

    endpointer = Endpointer(window=window, sample_rate=RATE)
    size = endpointer.frame_bytes
    limit = int(MAX_UTTERANCE_SECONDS * RATE * 2)
    speech: list[bytes] = []
    while True:
        frame = source.read(size)
        ended = len(frame) < size
        found = endpointer.end_stream(frame) if ended else endpointer.process(frame)
        if found is not None:
            speech.append(found)
        if speech and (ended or not endpointer.in_speech or sum(map(len, speech)) >= limit):
            yield _audio(b"".join(speech))
            speech = []
        if ended:
            return


def _audio(pcm: bytes) -> Audio:
    return Audio(np.frombuffer(pcm, "<i2").astype(np.float32) / 32768.0, RATE)
