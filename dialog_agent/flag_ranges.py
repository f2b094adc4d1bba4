"""Ranged argparse types: every numeric flag of every command has a range that argparse
enforces, with the range in the message (`--threads: expected an integer in 1..16, got 0`),
so a value that would crash, hang or exhaust memory is refused before anything runs.

It lives in the library, not in `cli/`, because the benches and the trainer declare their
flags in `dialog_agent.bench` and `training.options`, which must not import
the command line. The shared bounds (threads, beams, seeds) are declared here once.
"""
from __future__ import annotations

import argparse
import math
import os
from dataclasses import dataclass

MAX_BEAMS = 16  # wider beams change nothing here and cost time and memory linearly
MAX_SEED = 2**32 - 1  # what numpy and random accept alike
MAX_COUNT = 10**9  # counts of samples, turns, frames: beyond this a run never ends
MAX_CAMERA = 255  # a camera index (/dev/video0..255, the V4L2 device minors)
MAX_MARGIN = 10_000.0  # pixels around a pointing line; a frame is a few thousand wide
MAX_SAMPLES = 10**7  # generated samples of one dataset split


def cores() -> int:
    """CPU cores of this machine: the most threads a flag accepts."""
    return os.cpu_count() or 1


@dataclass(frozen=True)
class Ranged:
    """An argparse `type=` that parses an int or a finite float within [lo, hi] (or
    (lo, hi] when `above` is true) and refuses anything else with the range named."""

    kind: type
    lo: float
    hi: float
    above: bool = False  # lo itself is not allowed (a positive float)
    why: str = ""  # said after the range, e.g. "byte fallback needs 256 pieces"

    @property
    def __name__(self) -> str:  # argparse names the type in some of its messages
        return "integer" if self.kind is int else "number"

    def describe(self) -> str:
        """`an integer in 1..16`, `a number in 0..1`, `a number in (0, 60]`."""
        article = "an" if self.kind is int else "a"
        if self.above:
            return f"{article} {self.__name__} in ({_show(self.lo)}, {_show(self.hi)}]"
        return f"{article} {self.__name__} in {_show(self.lo)}..{_show(self.hi)}"

    def __call__(self, text: str) -> int | float:
        try:
            value = self.kind(text.strip())
        except (ValueError, OverflowError):
            value = None
        if value is None or (isinstance(value, float) and not math.isfinite(value)) \
                or value < self.lo or value > self.hi or (self.above and value == self.lo):
            why = f" ({self.why})" if self.why else ""
            raise argparse.ArgumentTypeError(f"expected {self.describe()}{why}, got {text[:40]!r}")
        return value


def _show(number: float) -> str:
    return f"{number:g}" if isinstance(number, float) else str(number)


def int_in(lo: int, hi: int, why: str = "") -> Ranged:
    """An integer flag's type: lo..hi inclusive."""
    return Ranged(int, lo, hi, why=why)


def float_in(lo: float, hi: float, *, above: bool = False, why: str = "") -> Ranged:
    """A number flag's type: finite, lo..hi inclusive (above=True: lo excluded)."""
    return Ranged(float, float(lo), float(hi), above, why)


def threads() -> Ranged:
    """CPU threads (ONNX Runtime, torch): 1 up to the cores there are (more gives nothing, and 100000 crashes)."""
    return int_in(1, cores())


BEAMS = int_in(1, MAX_BEAMS)
SEED = int_in(0, MAX_SEED)


def count(lo: int = 1, hi: int = MAX_COUNT) -> Ranged:
    """A count of samples, turns, frames or rounds."""
    return int_in(lo, hi)
