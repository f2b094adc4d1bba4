"""The robot's voice: espeak-ng turns a reply into audio, sounddevice plays it.

Why two steps: synthesis needs only the espeakng-loader wheel, playback needs PortAudio and
a sound card; tests and the speech bench synthesise without either.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from dialog_agent.speech.audio import Audio, resample
from dialog_agent.speech.errors import SpeechUnavailable
from dialog_agent.speech.defaults import DEFAULT_VOICE, DEFAULT_WPM
from dialog_agent.speech.espeak import espeak


def synthesize(text: str, voice: str = DEFAULT_VOICE, wpm: int = DEFAULT_WPM,
               rate: int | None = None) -> Audio:
    """`text` spoken by eSpeak (float samples; at eSpeak's own rate unless `rate` is given)."""
    engine = espeak()
    samples = engine.synthesize(text, voice, wpm).astype(np.float32) / 32768.0
    if rate is not None and rate != engine.rate:
        return Audio(resample(samples, engine.rate, rate), rate)
    return Audio(samples, engine.rate)


def open_player() -> Callable[[Audio], None]:
    """A function that plays audio and waits until it is done; SpeechUnavailable (one line)
    without PortAudio or an output device."""
    from dialog_agent.speech.mic import import_sounddevice

    sounddevice = import_sounddevice()
    try:
        sounddevice.query_devices(kind="output")
    except Exception as error:  # PortAudioError or ValueError: no default output device
        raise SpeechUnavailable(f"no sound output device ({error})") from None

    def play(audio: Audio) -> None:
        sounddevice.play(audio.samples, audio.rate, blocking=True)

    return play


class Voice:
    """Speaks sentences with one voice and player; `say(text)` returns when it is spoken."""

    def __init__(self, play: Callable[[Audio], None], voice: str = DEFAULT_VOICE,
                 wpm: int = DEFAULT_WPM) -> None:
        espeak()  # SpeechUnavailable now, not at the first reply
        self.play, self.voice, self.wpm = play, voice, wpm

    def say(self, text: str) -> None:
        if text.strip():
            self.play(synthesize(text, self.voice, self.wpm))


def check_voice(voice: str) -> None:
    """SpeechError (one line) when eSpeak has no such voice; SpeechUnavailable without eSpeak."""
    synthesize("ok", voice)
