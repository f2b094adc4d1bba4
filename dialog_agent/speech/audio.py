"""Audio as the recognizer wants it: 16 kHz mono 16-bit samples, from any WAV.

Why our own RIFF reader: Python's `wave` module reads only integer PCM and (before 3.12)
not WAVE_FORMAT_EXTENSIBLE, which many recorders write; here 8/16/24/32-bit PCM and
32/64-bit float, any rate and channel count, are read and converted, and anything else is
one `SpeechError` line naming the file and the problem.
"""
from __future__ import annotations

import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dialog_agent.speech.errors import SpeechError

RATE = 16_000  # what the pocketsphinx en-us acoustic model was trained on
MAX_SECONDS = 600.0  # one request is seconds long; a longer file is refused
MAX_BYTES = 256 * 1024 * 1024
_PCM, _FLOAT, _EXTENSIBLE = 1, 3, 0xFFFE


@dataclass(frozen=True)
class Audio:
    """Mono samples in -1..1 (float32) at `rate` Hz."""

    samples: np.ndarray
    rate: int

    @property
    def seconds(self) -> float:
        return len(self.samples) / self.rate if self.rate else 0.0


def _chunks(data: bytes, where: str):
    if len(data) < 12 or data[:4] != b"RIFF" or data[8:12] != b"WAVE":
        raise SpeechError(f"{where}: not a WAV file (no RIFF/WAVE header)")
    offset = 12
    while offset + 8 <= len(data):
        name, size = data[offset:offset + 4], struct.unpack("<I", data[offset + 4:offset + 8])[0]
        yield name, data[offset + 8:offset + 8 + size]
        offset += 8 + size + (size & 1)


def _format(chunk: bytes, where: str) -> tuple[int, int, int, int]:
    if len(chunk) < 16:
        raise SpeechError(f"{where}: broken WAV header (fmt chunk of {len(chunk)} bytes)")
    tag, channels, rate, _, _, bits = struct.unpack("<HHIIHH", chunk[:16])
    if tag == _EXTENSIBLE and len(chunk) >= 26:
        tag = struct.unpack("<H", chunk[24:26])[0]  # the first two bytes of the sub-format GUID
    if channels < 1 or not 1000 <= rate <= 384_000:
        raise SpeechError(f"{where}: a WAV of {channels} channel(s) at {rate} Hz cannot be read")
    return tag, channels, rate, bits


def _samples(tag: int, bits: int, raw: bytes, where: str) -> np.ndarray:
    if tag == _PCM and bits == 8:
        return (np.frombuffer(raw, np.uint8).astype(np.float32) - 128.0) / 128.0
    if tag == _PCM and bits == 16:
        return np.frombuffer(raw[:len(raw) // 2 * 2], "<i2").astype(np.float32) / 32768.0
    if tag == _PCM and bits == 24:
        b = np.frombuffer(raw[:len(raw) // 3 * 3], np.uint8).reshape(-1, 3).astype(np.int32)
        value = b[:, 0] | (b[:, 1] << 8) | (b[:, 2] << 16)
        return (np.where(value >= 1 << 23, value - (1 << 24), value) / float(1 << 23)).astype(np.float32)
    if tag == _PCM and bits == 32:
        return (np.frombuffer(raw[:len(raw) // 4 * 4], "<i4") / 2147483648.0).astype(np.float32)
    if tag == _FLOAT and bits in (32, 64):
        kind = "<f4" if bits == 32 else "<f8"
        values = np.frombuffer(raw[:len(raw) // (bits // 8) * (bits // 8)], kind)
        return np.nan_to_num(values.astype(np.float32)).clip(-1.0, 1.0)
    raise SpeechError(f"{where}: {bits}-bit WAV of format {tag} is not supported "
                      "(PCM 8/16/24/32-bit or float 32/64-bit)")


def decode_wav(data: bytes, where: str = "audio") -> Audio:
    """The WAV in `data` as 16 kHz mono; SpeechError (one line) when it is not a usable WAV."""
    fmt = raw = None
    for name, chunk in _chunks(data, where):
        if name == b"fmt ":
            fmt = _format(chunk, where)
        elif name == b"data":
            raw = chunk
    if fmt is None or raw is None:
        raise SpeechError(f"{where}: broken WAV file (no {'fmt' if fmt is None else 'data'} chunk)")
    tag, channels, rate, bits = fmt
    samples = _samples(tag, bits, raw, where)
    samples = samples[:len(samples) // channels * channels].reshape(-1, channels).mean(axis=1)
    if len(samples) / rate > MAX_SECONDS:
        raise SpeechError(f"{where}: {len(samples) / rate:.0f} s of audio; at most "
                          f"{MAX_SECONDS:.0f} s are accepted")
    return Audio(resample(samples.astype(np.float32), rate, RATE), RATE)


def read_wav(path: str | Path) -> Audio:
    """A WAV file as 16 kHz mono; SpeechError naming the file when it cannot be used."""
    path = Path(path)
    try:
        if path.stat().st_size > MAX_BYTES:
            raise SpeechError(f"{path}: larger than {MAX_BYTES // 2**20} MiB")
        data = path.read_bytes()
    except IsADirectoryError:
        raise SpeechError(f"{path}: is a directory, not a WAV file") from None
    except OSError as error:
        raise SpeechError(f"{path}: {error.strerror or error}") from None
    return decode_wav(data, str(path))


def resample(samples: np.ndarray, source: int, target: int = RATE) -> np.ndarray:
    """`samples` at `source` Hz as `target` Hz: a windowed-sinc low-pass before going down
    (no aliasing of 8-11 kHz speech energy into the band the model hears), then linear
    interpolation, which is plenty for speech features of 25 ms frames."""
    if source == target or len(samples) == 0:
        return samples.astype(np.float32)
    x = samples.astype(np.float64)
    if source > target:
        cutoff = 0.5 * target / source * 0.95
        taps = np.arange(-32, 33)
        kernel = np.sinc(2 * cutoff * taps) * 2 * cutoff * np.hamming(len(taps))
        x = np.convolve(x, kernel, mode="same")
    times = np.arange(int(len(x) * target / source)) * (source / target)
    return np.interp(times, np.arange(len(x)), x).astype(np.float32)


def to_pcm16(samples: np.ndarray) -> bytes:
    """Float samples in -1..1 as little-endian 16-bit PCM bytes."""
    return (np.clip(samples, -1.0, 1.0) * 32767.0).astype("<i2").tobytes()


def encode_wav(audio: Audio) -> bytes:
    """`audio` as a 16-bit mono PCM WAV file (what `dialog-agent speak` and tests write)."""
    pcm = to_pcm16(audio.samples)
    header = struct.pack("<4sI4s4sIHHIIHH4sI", b"RIFF", 36 + len(pcm), b"WAVE", b"fmt ", 16,
                         _PCM, 1, audio.rate, audio.rate * 2, 2, 16, b"data", len(pcm))
    return header + pcm
