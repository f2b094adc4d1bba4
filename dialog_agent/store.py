"""Conversations on disk: one SQLite file (`--store FILE`), one row per conversation.

    python -m dialog_agent.store FILE                    # list the stored conversations
    python -m dialog_agent.store FILE --export ID|all [--out conversation.json]

Why SQLite and a JSON column: it is in the standard library, safe for a chat and a test
runner to share one file, and the JSON is exactly `ConversationState.to_dict()`, so an
export is the same data a reload continues from.
"""
from __future__ import annotations

import argparse
import json
import sqlite3
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

from dialog_agent.state import ConversationState

SCHEMA_VERSION = 1

_SCHEMA = """
CREATE TABLE IF NOT EXISTS conversations (
    id TEXT PRIMARY KEY,
    state TEXT NOT NULL,
    original_query TEXT,
    updated_at REAL NOT NULL,
    data TEXT NOT NULL
)
"""


class StoreError(ValueError):
    """A store file that is not a conversation database, or a row that cannot be read."""


@dataclass(frozen=True)
class StoredConversation:
    """One line of `ConversationStore.list()`."""

    id: str
    state: str
    original_query: str | None
    updated_at: float  # wall-clock seconds since the epoch


class ConversationStore:
    """Save, load, list and export conversations in one SQLite file."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        if self.path.parent and not self.path.parent.exists():
            raise StoreError(f"{self.path}: the folder {self.path.parent} does not exist")
        try:
            self._db = sqlite3.connect(str(self.path), check_same_thread=False)
            self._db.execute(_SCHEMA)
            self._db.execute("PRAGMA user_version = %d" % SCHEMA_VERSION)
            self._db.commit()
        except sqlite3.DatabaseError as error:
            raise StoreError(f"{self.path}: not a conversation store ({error})") from None

    def save(self, conversation: ConversationState) -> None:
        data = json.dumps(conversation.to_dict(), ensure_ascii=False)
        with self._db:
            self._db.execute(
                "INSERT INTO conversations (id, state, original_query, updated_at, data) "
                "VALUES (?, ?, ?, ?, ?) ON CONFLICT(id) DO UPDATE SET state = excluded.state, "
                "original_query = excluded.original_query, updated_at = excluded.updated_at, "
                "data = excluded.data",
                (conversation.id, conversation.state.value, conversation.original_query,
                 time.time(), data),
            )

    def load(self, conversation_id: str) -> ConversationState | None:
        """The stored conversation, or None when the id is not in the store."""
        row = self._db.execute(
            "SELECT data FROM conversations WHERE id = ?", (conversation_id,)
        ).fetchone()
        if row is None:
            return None
        try:
            return ConversationState.from_dict(json.loads(row[0]))
        except (ValueError, KeyError, TypeError) as error:
            raise StoreError(
                f"{self.path}: conversation {conversation_id!r} cannot be read ({error})"
            ) from None

    def __contains__(self, conversation_id: object) -> bool:
        row = self._db.execute(
            "SELECT 1 FROM conversations WHERE id = ?", (conversation_id,)
        ).fetchone()
        return row is not None

    def list(self) -> list[StoredConversation]:
        """All stored conversations, the most recently changed first."""
        rows = self._db.execute(
            "SELECT id, state, original_query, updated_at FROM conversations "
            "ORDER BY updated_at DESC, id"
        ).fetchall()
        return [StoredConversation(*row) for row in rows]

    def delete(self, conversation_id: str) -> bool:
        with self._db:
            cursor = self._db.execute("DELETE FROM conversations WHERE id = ?", (conversation_id,))
        return cursor.rowcount > 0

    def export_json(self, conversation_id: str | None = None) -> dict[str, Any]:
        """One conversation as `ConversationState.to_dict()`, or all of them under
        {"conversations": [...]} when no id is given."""
        if conversation_id is not None:
            conversation = self.load(conversation_id)
            if conversation is None:
                raise StoreError(f"{self.path}: no conversation {conversation_id!r}")
            return conversation.to_dict()
        conversations = [self.load(item.id) for item in self.list()]
        return {"conversations": [c.to_dict() for c in conversations if c is not None]}

    def write_json(self, out_path: str | Path, conversation_id: str | None = None) -> Path:
        """`export_json` written to a file (UTF-8, indented)."""
        out = Path(out_path)
        out.write_text(
            json.dumps(self.export_json(conversation_id), indent=2, ensure_ascii=False) + "\n",
            encoding="utf-8",
        )
        return out

    def close(self) -> None:
        self._db.close()

    def __enter__(self) -> "ConversationStore":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def main(argv: Sequence[str] | None = None) -> int:
    """List or export the conversations of a store file (one-line errors, exit 2)."""
    parser = argparse.ArgumentParser(prog="python -m dialog_agent.store",
                                     description="List or export stored conversations.")
    parser.add_argument("file", help="the SQLite store (as given to chat --store)")
    parser.add_argument("--export", metavar="ID|all", help="print or write one conversation "
                        "(or all) as JSON")
    parser.add_argument("--out", metavar="FILE", help="write the export here instead of stdout")
    args = parser.parse_args(argv)
    try:
        if not Path(args.file).is_file():
            raise StoreError(f"{args.file}: no such store file")
        with ConversationStore(args.file) as store:
            if args.export is None:
                for item in store.list():
                    stamp = time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(item.updated_at))
                    print(f"{item.id}\t{item.state}\t{stamp}\t{item.original_query or ''}")
                return 0
            which = None if args.export == "all" else args.export
            if args.out:
                store.write_json(args.out, which)
            else:
                print(json.dumps(store.export_json(which), indent=2, ensure_ascii=False))
            return 0
    except (StoreError, OSError) as error:
        print(f"dialog_agent.store: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
