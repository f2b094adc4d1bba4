"""Per-conversation fan-out of dialog events to WebSocket subscribers.

Turns run in worker threads; subscribers live on the server's event loop. `publish` is
called from any thread and hands each message to every subscriber's asyncio queue through
`call_soon_threadsafe`, so the order a conversation's events were logged in is the order
every subscriber receives them. A subscriber that stops reading is dropped once its queue
is full, rather than letting the server's memory grow.
"""
from __future__ import annotations

import asyncio
import threading
from typing import Any

QUEUE_LIMIT = 1_000


class Subscription:
    """One WebSocket's queue of messages for one conversation."""

    def __init__(self, loop: asyncio.AbstractEventLoop) -> None:
        self.loop = loop
        self.queue: asyncio.Queue[dict[str, Any] | None] = asyncio.Queue(QUEUE_LIMIT)
        self.overflowed = False

    def _put(self, message: dict[str, Any] | None) -> None:
        if self.overflowed:
            return
        try:
            self.queue.put_nowait(message)
        except asyncio.QueueFull:
            self.overflowed = True
            self.queue._queue.clear()  # type: ignore[attr-defined] - drop, then say so
            self.queue.put_nowait(None)


class EventHub:
    """Subscribers per conversation id; `publish(cid, messages)` from any thread."""

    def __init__(self) -> None:
        self._guard = threading.Lock()
        self._subscribers: dict[str, list[Subscription]] = {}

    def subscribe(self, cid: str) -> Subscription:
        subscription = Subscription(asyncio.get_running_loop())
        with self._guard:
            self._subscribers.setdefault(cid, []).append(subscription)
        return subscription

    def unsubscribe(self, cid: str, subscription: Subscription) -> None:
        with self._guard:
            subscribers = self._subscribers.get(cid, [])
            if subscription in subscribers:
                subscribers.remove(subscription)
            if not subscribers:
                self._subscribers.pop(cid, None)

    def publish(self, cid: str, messages: list[dict[str, Any]]) -> None:
        with self._guard:
            subscribers = list(self._subscribers.get(cid, ()))
        for subscription in subscribers:
            for message in messages:
                try:
                    subscription.loop.call_soon_threadsafe(subscription._put, message)
                except RuntimeError:  # the loop is closed: the server is stopping
                    break

    def close(self, cid: str) -> None:
        """End every subscription of a conversation (it was deleted)."""
        with self._guard:
            subscribers = self._subscribers.pop(cid, [])
        for subscription in subscribers:
            try:
                subscription.loop.call_soon_threadsafe(subscription._put, None)
            except RuntimeError:
                pass

    def subscriber_count(self, cid: str) -> int:
        with self._guard:
            return len(self._subscribers.get(cid, ()))
