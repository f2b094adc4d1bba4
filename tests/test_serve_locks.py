"""Per-conversation locks: one request at a time, in arrival order, 409-style busy after
the timeout, other conversations never waiting."""
from __future__ import annotations

import threading
import time

import pytest

from dialog_agent.serve.locks import ConversationBusy, ConversationLocks


def test_waiters_run_in_arrival_order():
    locks = ConversationLocks()
    order: list[int] = []
    release = threading.Event()

    def first():
        with locks.hold("c", 5):
            release.wait(5)
            order.append(0)

    def later(i: int):
        with locks.hold("c", 5):
            order.append(i)

    threads = [threading.Thread(target=first)]
    threads[0].start()
    time.sleep(0.05)
    for i in range(1, 8):
        thread = threading.Thread(target=later, args=(i,))
        thread.start()
        threads.append(thread)
        time.sleep(0.02)  # arrival order is the order they start waiting
    release.set()
    for thread in threads:
        thread.join(5)
    assert order == list(range(8))
    assert len(locks) == 0  # nothing kept once nobody holds or waits


def test_a_waiter_gives_up_after_the_timeout_and_others_do_not_wait():
    locks = ConversationLocks()
    with locks.hold("busy", 5):
        started = time.monotonic()
        with pytest.raises(ConversationBusy, match="'busy' is busy .* retry"):
            with locks.hold("busy", 0.1):
                pass
        assert time.monotonic() - started < 2
        with locks.hold("other", 0.1):  # another conversation: no wait
            pass
    with locks.hold("busy", 0.1):  # free again, and the timed-out ticket is gone
        pass
    assert len(locks) == 0
