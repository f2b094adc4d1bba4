"""The service's store from `--store`: what `dialog_agent.dialog.stores.open_store` opens,
except that no `--store` gives a fresh SQLite file in a temporary folder (removed when the
store is closed, so nothing outlives the server) rather than one in-memory connection that
the server's worker threads would share.
"""
from __future__ import annotations

import shutil
import tempfile
from pathlib import Path
from typing import Any

from dialog_agent.dialog.store import ConversationStore
from dialog_agent.dialog.store_postgres import display_url, is_postgres_url
from dialog_agent.dialog.stores import open_store as open_named_store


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
    return _TemporaryStore() if spec is None else open_named_store(spec)


def describe_store(spec: str | None) -> str:
    """How to name the store to a person (a URL without its password)."""
    if spec is None:
        return "in memory (a temporary SQLite file, removed at exit)"
    return display_url(spec) if is_postgres_url(spec) else spec
