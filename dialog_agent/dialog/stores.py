"""Which conversation store a `--store` value names: the one place that reads it.

    None                      -> SQLite in memory (gone at exit)
    a path                    -> a SQLite file (dialog_agent/dialog/store.py)
    postgresql://... (or postgres://...) -> PostgreSQL (dialog_agent/dialog/store_postgres.py)

Anything else with a `scheme://` is refused with one line, so a typo never becomes a
SQLite file named after a URL.
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from dialog_agent.dialog.store import DEFAULT_BUSY_TIMEOUT_S, FOREIGN, ConversationStore, StoreError

STORE_FORMS = "a SQLite file path or a postgresql:// URL"
_URL = re.compile(r"^([A-Za-z][A-Za-z0-9+.-]*)://")


def open_store(spec: str | Path | None, *, create: bool = True, read_only: bool = False,
               busy_timeout_s: float = DEFAULT_BUSY_TIMEOUT_S) -> Any:
    """The store `spec` names (a ConversationStore or a PostgresConversationStore: the same
    methods). `create=False` opens an existing store only; `read_only=True` (an existing
    store too) never writes to it, so a file in a folder without write access can be read. Raises StoreError (one line) for
    a spec of no known form, an unreachable server, or a store that cannot be used."""
    if spec is None:
        return ConversationStore(None, busy_timeout_s=busy_timeout_s)
    text = str(spec)
    if not text.strip():
        raise StoreError(f"an empty store name; give {STORE_FORMS}", FOREIGN)
    url = _URL.match(text)
    if url is None:
        return ConversationStore(text, create=create, read_only=read_only,
                                 busy_timeout_s=busy_timeout_s)
    from dialog_agent.dialog.store_postgres import (PostgresConversationStore, display_url,
                                             is_postgres_url)

    if not is_postgres_url(text):
        raise StoreError(f"{display_url(text)}: unknown kind of store {url.group(1)!r}; give "
                         f"{STORE_FORMS}", FOREIGN)
    return PostgresConversationStore(text, create=create, read_only=read_only,
                                     busy_timeout_s=busy_timeout_s)
