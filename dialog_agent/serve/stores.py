"""The one function that opens the service's store from `--store`.

None: a fresh SQLite file in a temporary folder, removed when the store is closed (nothing
outlives the server); a path: that SQLite file (created if missing); `postgresql://...`:
the PostgreSQL store (`dialog_agent.store_postgres`, psycopg 3), which several servers
can share.
"""
from __future__ import annotations

import shutil
import tempfile
from pathlib import Path
from typing import Any

from dialog_agent.store import BROKEN, ConversationStore, StoreError

POSTGRES_PREFIXES = ("postgresql://", "postgres://")


class _TemporaryStore(ConversationStore):
    """A ConversationStore in a temporary folder that is removed on close."""

    def __init__(self) -> None:
        self._folder = tempfile.mkdtemp(prefix="dialog-agent-serve-")
        super().__init__(Path(self._folder) / "conversations.db")

    def close(self) -> None:
        super().close()
        shutil.rmtree(self._folder, ignore_errors=True)


def open_store(spec: str | None) -> Any:
    """The store `spec` names; StoreError (one line) when it cannot be opened."""
    if spec is None:
        return _TemporaryStore()
    if spec.startswith(POSTGRES_PREFIXES):
        try:
            from dialog_agent.store_postgres import PostgresConversationStore
        except ImportError as error:
            raise StoreError(f"{describe_store(spec)}: PostgreSQL stores are not available "
                             f"in this installation ({error})", BROKEN) from None
        return PostgresConversationStore(spec)
    return ConversationStore(spec)


def describe_store(spec: str | None) -> str:
    """How to name the store to a person (a URL without its password)."""
    if spec is None:
        return "in memory (a temporary SQLite file, removed at exit)"
    if spec.startswith(POSTGRES_PREFIXES):
        scheme, _, rest = spec.partition("://")
        return f"{scheme}://{rest.rsplit('@', 1)[-1]}"
    return spec
