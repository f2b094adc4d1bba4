"""Progress feedback for long commands (`eval`, `test`), always on stderr.

Why stderr: stdout carries the result (a report, JSON) that scripts read, and it must stay
byte-for-byte the same with or without feedback. By default feedback appears only when
stderr is a terminal (a spinner or a bar that disappears when done); `--progress` forces
plain, occasional lines even into a pipe or a log, `--no-progress` silences it.
"""
from __future__ import annotations

import argparse
import sys
import time
from contextlib import contextmanager
from typing import IO, Iterator

PLAIN_EVERY_S = 2.0  # forced plain progress: at most one line per this many seconds


def add_progress_option(parser: argparse.ArgumentParser) -> None:
    """--progress / --no-progress (default: only when stderr is a terminal)."""
    parser.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                        help="progress on stderr (default: only when stderr is a terminal)")


def wanted(flag: bool | None, stream: IO[str] | None = None) -> bool:
    """Show progress? The flag when given, else whether `stream` (stderr) is a terminal."""
    if flag is not None:
        return flag
    stream = stream or sys.stderr
    return bool(getattr(stream, "isatty", lambda: False)())


class Progress:
    """`done` of `total` items with a label. On a terminal: a transient rich bar. Forced
    into a non-terminal: a plain line now and then and one at the end. Disabled: nothing."""

    def __init__(self, label: str, total: int, enabled: bool,
                 stream: IO[str] | None = None, unit: str = "") -> None:
        self.label, self.total, self.enabled, self.unit = label, max(0, total), enabled, unit
        self.stream = stream or sys.stderr
        self.done = 0
        self._bar = None
        self._task = None
        self._last_line = 0.0
        self._started = time.perf_counter()
        if not enabled:
            return
        if self.stream.isatty():
            from rich.console import Console
            from rich.progress import (BarColumn, MofNCompleteColumn, Progress as Bar,
                                       TextColumn, TimeElapsedColumn)

            console = Console(file=self.stream)
            self._bar = Bar(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                            TimeElapsedColumn(), console=console, transient=True)
            self._bar.start()
            self._task = self._bar.add_task(label, total=self.total)
        else:
            self._line()

    def advance(self, count: int = 1, note: str | None = None) -> None:
        self.done = min(self.total, self.done + count) if self.total else self.done + count
        if not self.enabled:
            return
        if self._bar is not None:
            description = f"{self.label} {note}" if note else self.label
            self._bar.update(self._task, completed=self.done, description=description)
        elif time.perf_counter() - self._last_line >= PLAIN_EVERY_S:
            self._line()

    def close(self) -> None:
        if not self.enabled:
            return
        if self._bar is not None:
            self._bar.stop()
            self._bar = None
        else:
            self._line(final=True)
        self.enabled = False

    def _line(self, final: bool = False) -> None:
        self._last_line = time.perf_counter()
        unit = f" {self.unit}" if self.unit else ""
        percent = f" ({100 * self.done / self.total:.0f}%)" if self.total else ""
        tail = f" in {self._last_line - self._started:.1f} s" if final else ""
        print(f"{self.label}: {self.done}/{self.total}{unit}{percent}{tail}",
              file=self.stream, flush=True)

    def __enter__(self) -> "Progress":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


@contextmanager
def status(message: str, enabled: bool, stream: IO[str] | None = None) -> Iterator[None]:
    """A message while something without steps runs (loading a model): a spinner on a
    terminal, one plain line (and the time it took) when forced into a non-terminal."""
    stream = stream or sys.stderr
    if not enabled:
        yield
        return
    started = time.perf_counter()
    if stream.isatty():
        from rich.console import Console

        with Console(file=stream).status(message):
            yield
        return
    print(message, file=stream, flush=True)
    yield
    print(f"{message} done ({time.perf_counter() - started:.1f} s)", file=stream, flush=True)
