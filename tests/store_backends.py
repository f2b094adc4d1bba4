"""The two conversation stores behind one face, so a contract test runs on both.

`Backend.open()` is a new store object on the same place (a new process's view of it),
`spec` is what `--store` takes for it, `set_data` writes a row's JSON behind the store's
back (to test how a broken row is read).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any


@dataclass
class SqliteBackend:
    path: Path
    name: str = "sqlite"

    @property
    def spec(self) -> str:
        return str(self.path)

    def open(self, **options: Any):
        from dialog_agent.dialog.store import ConversationStore

        return ConversationStore(self.path, **options)

    def set_data(self, cid: str, data: str) -> None:
        import sqlite3

        with sqlite3.connect(str(self.path)) as db:
            db.execute("UPDATE conversations SET data = ? WHERE id = ?", (data, cid))


@dataclass
class PostgresBackend:
    url: str
    name: str = "postgresql"

    @property
    def spec(self) -> str:
        return self.url

    def open(self, **options: Any):
        from dialog_agent.dialog.store_postgres import PostgresConversationStore

        return PostgresConversationStore(self.url, **options)

    def set_data(self, cid: str, data: str) -> None:
        import psycopg

        with psycopg.connect(self.url, autocommit=True) as db:
            db.execute("UPDATE conversations SET data = %s WHERE id = %s", (data, cid))
