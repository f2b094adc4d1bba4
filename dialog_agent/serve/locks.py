"""One lock per conversation, so its turns run one at a time in arrival order.

Why a timeout: a client whose request waits behind a long turn of the same conversation is
better told "busy, retry" (409) than left hanging; other conversations never wait on it.
Why a queue of tickets rather than a plain lock: a plain lock wakes waiters in no promised
order, and the issue's promise is arrival order. Locks are created on first use and dropped
when nobody holds or waits for them, so a server that saw a million conversations does not
keep a million locks.
"""
from __future__ import annotations

import threading
import time
from collections import deque
from contextlib import contextmanager
from typing import Iterator


class ConversationBusy(RuntimeError):
    """The conversation's lock could not be taken within the timeout."""


class _Queue:
    """The tickets waiting for one conversation, first in line first; `held` while a
    request runs."""

    def __init__(self) -> None:
        self.waiting: deque[object] = deque()
        self.held = False


class ConversationLocks:
    """`with locks.hold(cid, timeout_s):` runs the block alone for that conversation, after
    every request for it that arrived earlier."""

    def __init__(self) -> None:
        self._changed = threading.Condition(threading.Lock())
        self._queues: dict[str, _Queue] = {}

    @contextmanager
    def hold(self, cid: str, timeout_s: float) -> Iterator[None]:
        ticket = object()
        deadline = time.monotonic() + max(0.0, timeout_s)
        with self._changed:
            queue = self._queues.setdefault(cid, _Queue())
            queue.waiting.append(ticket)
            while queue.held or queue.waiting[0] is not ticket:
                left = deadline - time.monotonic()
                if left <= 0 or not self._changed.wait(left) and time.monotonic() >= deadline:
                    if not queue.held and queue.waiting[0] is ticket:
                        break  # its turn came just as the time ran out
                    queue.waiting.remove(ticket)
                    self._drop_if_idle(cid, queue)
                    self._changed.notify_all()
                    raise ConversationBusy(
                        f"conversation {cid!r} is busy with another request (waited "
                        f"{timeout_s:g} s); retry")
            queue.waiting.popleft()
            queue.held = True
        try:
            yield
        finally:
            with self._changed:
                queue.held = False
                self._drop_if_idle(cid, queue)
                self._changed.notify_all()

    def _drop_if_idle(self, cid: str, queue: _Queue) -> None:
        if not queue.held and not queue.waiting and self._queues.get(cid) is queue:
            del self._queues[cid]

    def __len__(self) -> int:
        """Conversations with a request running or waiting now."""
        with self._changed:
            return len(self._queues)
