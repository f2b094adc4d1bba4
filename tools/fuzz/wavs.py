"""Fuzzing the WAV reader of `transcribe` and `chat --audio` (dialog_agent/speech/audio.py):
header fields, chunk sizes and bytes changed, files cut short."""
from __future__ import annotations

import random
import tempfile
from pathlib import Path

from tools.fuzz.tally import FuzzTally, judge


def _mutate_wav(rng: random.Random, data: bytes) -> bytes:
    """A header field, a chunk size or a few bytes changed, or the file cut short."""
    data = bytearray(data)
    op = rng.randrange(4)
    if op == 0:  # a field of the fmt chunk (tag, channels, rate, bits) or a chunk size
        offset = rng.choice([4, 16, 20, 22, 24, 34, 40])
        data[offset:offset + 2] = rng.randrange(65536).to_bytes(2, "little")
    elif op == 1:
        del data[rng.randrange(len(data)):]
    else:
        for _ in range(rng.randint(1, 8)):
            data[rng.randrange(min(len(data), 64))] = rng.randrange(256)
    return bytes(data)


def fuzz_wavs(count: int, seed: int = 0) -> FuzzTally:
    """Each mutated WAV is read, or refused with a one-line SpeechError."""
    import numpy as np

    from dialog_agent.speech.audio import Audio, encode_wav, read_wav
    from dialog_agent.speech.errors import SpeechError

    rng = random.Random(seed)
    tone = np.sin(np.arange(4000) / 7.0).astype(np.float32) * 0.5
    seeds = [encode_wav(Audio(tone, rate)) for rate in (8000, 16000, 44100)]
    tally = FuzzTally("wavs")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "audio.wav"
        for _ in range(count):
            data = _mutate_wav(rng, rng.choice(seeds))
            path.write_bytes(data)
            judge(tally, lambda: read_wav(path), SpeechError, data[:44].hex(), len(str(path)))
    return tally
