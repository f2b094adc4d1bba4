"""One lock per conversation, so its turns run one at a time in arrival order.

Why a timeout: a client whose request waits behind a long turn of the same conversation is
better told "busy, retry" (409) than left hanging; other conversations never wait on it.
Locks are created on first use and dropped when nobody holds or waits for them, so a
server that saw a million conversations does not keep a million locks.
"""
from __future__ import annotations

import threading
from contextlib import contextmanager
from typing import Iterator


class ConversationBusy(RuntimeError):
    """The conversation's lock could not be taken within the timeout."""


class ConversationLocks:
    """`with locks.hold(cid, timeout_s):` runs the block alone for that conversation."""

    def __init__(self) -> None:
        self._guard = threading.Lock()
        self._locks: dict[str, tuple[threading.Lock, int]] = {}  # cid -> (lock, users)

    def _enter(self, cid: str) -> threading.Lock:
        with self._guard:
            lock, users = self._locks.get(cid, (None, 0))
            if lock is None:
                lock = threading.Lock()
            self._locks[cid] = (lock, users + 1)
            return lock

    def _leave(self, cid: str) -> None:
        with self._guard:
            lock, users = self._locks[cid]
            if users <= 1:
                del self._locks[cid]
            else:
                self._locks[cid] = (lock, users - 1)

    @contextmanager
    def hold(self, cid: str, timeout_s: float) -> Iterator[None]:
        lock = self._enter(cid)
        try:
            # FIFO enough for a robot: threading.Lock wakes waiters in arrival order on CPython.
            if not lock.acquire(timeout=max(0.0, timeout_s)):
                raise ConversationBusy(
                    f"conversation {cid!r} is busy with another request (waited "
                    f"{timeout_s:g} s); retry")
            try:
                yield
            finally:
                lock.release()
        finally:
            self._leave(cid)

    def __len__(self) -> int:
        with self._guard:
            return len(self._locks)
