"""Writer processes for the PostgreSQL store tests: each is another server with its own
store object on the same database, appending turns to one shared conversation."""
from __future__ import annotations

from typing import Any

CID = "shared"


def _turn(text: str):
    from dialog_agent.dialog.state import DialogState, Turn, TurnKind

    return Turn(TurnKind.INFO, text, DialogState.IDLE)


def lockstep_writer(url: str, name: str, rounds: int, barrier: Any, results: Any) -> None:
    """Each round: read the conversation when the other writer does, then both save. The
    row lock serialises the saves; the second one holds a stale version."""
    from dialog_agent.dialog.store import CONFLICT, StoreError
    from dialog_agent.dialog.store_postgres import PostgresConversationStore

    store = PostgresConversationStore(url, busy_timeout_s=10)
    saved, refused = [], []
    for index in range(rounds):
        barrier.wait()
        conversation = store.load(CID)
        barrier.wait()  # both writers now hold the same version
        text = f"{name}-{index}"
        conversation.turns.append(_turn(text))
        try:
            store.save(conversation)
            saved.append((index, text))
        except StoreError as error:
            refused.append((index, error.kind == CONFLICT, str(error)))
    store.close()
    results.put((name, saved, refused))


def retrying_writer(url: str, name: str, turns: int, start: Any, results: Any) -> None:
    """Append `turns` turns as fast as it can; on a refused save, read again and retry
    (what a server does with a stale conversation)."""
    from dialog_agent.dialog.store import CONFLICT, StoreError
    from dialog_agent.dialog.store_postgres import PostgresConversationStore

    store = PostgresConversationStore(url, busy_timeout_s=10)
    start.wait()
    refusals = 0
    for index in range(turns):
        while True:
            conversation = store.load(CID)
            conversation.turns.append(_turn(f"{name}-{index}"))
            try:
                store.save(conversation)
                break
            except StoreError as error:
                if error.kind != CONFLICT:
                    raise
                refusals += 1
    store.close()
    results.put((name, refusals))
