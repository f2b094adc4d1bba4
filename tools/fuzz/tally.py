"""What a fuzzed reader did with its inputs, how one input is judged, and the table.

An input is accepted, refused with its own one-line error, or a failure: a traceback (any
other exception), a bad message (multi-line, empty or oversized), or a timeout (over
`TIMEOUT_S`, stopped by SIGALRM). Signals that kill the process (a segfault) cannot be
counted from inside it: `python -m tools.fuzz` runs each reader in a child process and
counts those.
"""
from __future__ import annotations

import random
import signal
import time
import traceback
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Callable

from tools.fuzz.mutations import mutate_bytes

MAX_MESSAGE = 600  # an error line longer than this (beyond its path) counts as a bad message
TIMEOUT_S = 20  # one input running longer than this is a hang


class InputTimeout(Exception):
    """Raised by the alarm inside an input that ran past TIMEOUT_S (or by a reader whose
    child process ran past its own limit)."""


class KilledBySignal(Exception):
    """Raised by a reader whose child process was killed by a signal (a segfault)."""


@dataclass
class FuzzTally:
    """What one reader did with its inputs."""

    reader: str
    inputs: int = 0
    accepted: int = 0
    refused: int = 0
    tracebacks: int = 0
    signals: int = 0
    timeouts: int = 0
    ungrammatical: int = 0
    misaligned: int = 0
    bad_messages: int = 0
    slowest_s: float = 0.0
    examples: list[str] = field(default_factory=list)  # the first few failures, for the report

    def fail(self, what: str, sample: Any) -> None:
        if len(self.examples) < 5:
            self.examples.append(f"{what}: {repr(sample)[:200]}")

    @property
    def clean(self) -> bool:
        return not (self.tracebacks or self.signals or self.timeouts or self.ungrammatical
                    or self.misaligned or self.bad_messages)

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def _on_alarm(signum, frame) -> None:  # noqa: ARG001
    raise InputTimeout()


def judge(tally: FuzzTally, run: Callable[[], Any], expected: type[Exception] | tuple[type[Exception], ...],
          sample: Any, limit: int, check: Callable[[str], bool] | None = None,
          timeout_s: int = TIMEOUT_S) -> None:
    """Run one input: accepted, refused with a good one-line message (and `check(message)`
    true when given), or a failure."""
    tally.inputs += 1
    start = time.perf_counter()
    alarm = hasattr(signal, "SIGALRM")
    if alarm:
        previous = signal.signal(signal.SIGALRM, _on_alarm)
        signal.alarm(timeout_s)
    try:
        run()
        tally.accepted += 1
    except InputTimeout:
        tally.timeouts += 1
        tally.fail("timeout", sample)
    except KilledBySignal as error:
        tally.signals += 1
        tally.fail(f"signal ({error})", sample)
    except expected as error:
        tally.refused += 1
        message = str(error)
        if ("\n" in message or len(message) > limit + MAX_MESSAGE or not message.strip()
                or (check is not None and not check(message))):
            tally.bad_messages += 1
            tally.fail("bad message", message[:300])
    except Exception:  # noqa: BLE001 (a fuzzer counts what it is looking for)
        tally.tracebacks += 1
        tally.fail("traceback " + traceback.format_exc().strip().splitlines()[-1], sample)
    finally:
        if alarm:
            signal.alarm(0)
            signal.signal(signal.SIGALRM, previous)
    tally.slowest_s = max(tally.slowest_s, time.perf_counter() - start)


def judge_file(rng: random.Random, tally: FuzzTally, path: Path, text: str,
               load: Callable[[Path], Any], expected: type[Exception] | tuple[type[Exception], ...]) -> None:
    """Write `text` to `path` (its bytes mangled one time in ten: the readers get raw
    bytes) and judge what `load(path)` does with it."""
    data = text.encode("utf-8", errors="surrogatepass")
    if rng.random() < 0.1:
        data = mutate_bytes(rng, data)
    path.write_bytes(data)
    judge(tally, lambda: load(path), expected, text[:300], len(str(path)))


COLUMNS = ("reader", "inputs", "accepted", "refused", "tracebacks", "signals", "timeouts",
           "ungrammatical", "misaligned", "bad_messages", "slowest_s")


def table(tallies: list[FuzzTally]) -> str:
    """The results as a plain text table."""
    head = tuple(name.replace("_", " ") for name in COLUMNS)
    rows = [head] + [
        tuple(f"{value:.2f}" if isinstance(value, float) else str(value)
              for value in (getattr(t, name) for name in COLUMNS))
        for t in tallies
    ]
    widths = [max(len(row[i]) for row in rows) for i in range(len(head))]
    return "\n".join("  ".join(cell.ljust(w) for cell, w in zip(row, widths)) for row in rows)
