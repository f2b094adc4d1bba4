"""Speech test helpers: one small domain model per test session (built from the generator
in a temporary cache), WAVs spoken by espeak-ng, and a fake microphone stream."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from dialog_agent.speech.audio import RATE, Audio, encode_wav, to_pcm16
from dialog_agent.speech.tts import synthesize

TEST_LM_REQUESTS = 3000  # enough for the words of the tests' requests; builds in seconds


def spoken(text: str) -> Audio:
    return synthesize(text, rate=RATE)


def write_spoken(path: Path, text: str) -> Path:
    path.write_bytes(encode_wav(spoken(text)))
    return path


def write_silence(path: Path, seconds: float = 1.0, rate: int = 8000) -> Path:
    path.write_bytes(encode_wav(Audio(np.zeros(int(seconds * rate), np.float32), rate)))
    return path


class FakeStream:
    """A FrameSource over fixed PCM: what a microphone would give, then the end."""

    def __init__(self, *pieces: Audio | float) -> None:
        parts = [p.samples if isinstance(p, Audio) else np.zeros(int(p * RATE), np.float32)
                 for p in pieces]
        noise = np.random.default_rng(0).normal(0, 3e-4, sum(map(len, parts))).astype(np.float32)
        self.data = to_pcm16(np.concatenate(parts) + noise)
        self.offset = 0

    def read(self, size: int) -> bytes:
        chunk = self.data[self.offset:self.offset + size]
        self.offset += size
        return chunk


_MODELS: dict = {}


def small_model(domain=None, answers: bool = False):
    """The tests' model of `domain` (default the kitchen; `answers`: its answer model):
    built once per test process into a temporary folder."""
    from dialog_agent.domains import load_domain

    domain = load_domain(domain)
    key = (domain.sha256, answers)
    if key not in _MODELS:
        import tempfile

        from dialog_agent.speech.domain_lm import domain_model

        _MODELS[key] = domain_model(size=TEST_LM_REQUESTS, domain=domain, answers=answers,
                                    root=Path(tempfile.mkdtemp(prefix="speech-lm-")))
    return _MODELS[key]


def small_models(announce=None, domain=None):
    """The tests' request and answer models of `domain`, as `domain_lm.domain_models` gives
    the cached ones (a stand-in for it)."""
    return small_model(domain), small_model(domain, answers=True)


def recognizer(domain=None, answers: bool = False):
    """The tests' recognizer: the small request model, and the small answer model too
    when `answers`."""
    from dialog_agent.speech.asr import Recognizer

    return Recognizer(small_model(domain), domain=domain,
                      answers=small_model(domain, answers=True) if answers else None)
