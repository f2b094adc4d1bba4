"""Conversations in PostgreSQL (`--store postgresql://...`): one store shared by several
processes on several machines.

The same contract as the SQLite store (dialog_agent/dialog/store.py), method for method: one row
per conversation holding `ConversationState.to_dict()` as JSON, every save one
transaction, one-line `StoreError`s with the same kinds, and the same optimistic version
check: a save replaces only the row version this store last read or wrote. The row is
locked (`SELECT ... FOR UPDATE`) for the check-and-write, so two servers saving one
conversation at once are serialised, and the later one, holding a stale version, gets
CONFLICT instead of overwriting the other's turns.

The schema is created on first use; a lost connection is one BROKEN error on that call and
the next call connects again.
"""
from __future__ import annotations

import re
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, TypeVar
from urllib.parse import urlsplit

import psycopg
from psycopg import errors as pg_errors

from dialog_agent.dialog.state import ConversationState
from dialog_agent.dialog.store import (BROKEN, CONFLICT, DEFAULT_BUSY_TIMEOUT_S, FOREIGN, LOCKED,
                                MISSING, TABLE, StoredConversation, StoreError,
                                conflict_message, decode_conversation, encode_conversation,
                                ExportsConversations, listed_row)

SCHEMA_VERSION = 1
SCHEMA_TABLE = "conversation_store_schema"  # one row: the schema version of the store
URL_SCHEMES = ("postgresql", "postgres")
DEFAULT_CONNECT_TIMEOUT_S = 5
COLUMNS = ("id", "state", "original_query", "updated_at", "data", "version", "turns")
_SCHEMA_LOCK = 7_420_020  # pg_advisory_xact_lock key: one process creates the tables

_CREATE = (
    f"""CREATE TABLE IF NOT EXISTS {TABLE} (
        id TEXT PRIMARY KEY,
        state TEXT NOT NULL,
        original_query TEXT,
        updated_at DOUBLE PRECISION NOT NULL,
        data TEXT NOT NULL,
        version INTEGER NOT NULL DEFAULT 0,
        turns INTEGER NOT NULL DEFAULT 0
    )""",
    f"CREATE TABLE IF NOT EXISTS {SCHEMA_TABLE} (version INTEGER NOT NULL)",
)

T = TypeVar("T")


def is_postgres_url(spec: str) -> bool:
    """True for `postgresql://...` and `postgres://...` (the schemes libpq reads)."""
    return spec.partition("://")[0].lower() in URL_SCHEMES and "://" in spec


def display_url(url: str) -> str:
    """The URL without its password: what messages and listings show."""
    try:
        parts = urlsplit(url)
        host = parts.hostname or ""
        if parts.port is not None:
            host = f"{host}:{parts.port}"
        if parts.username:
            host = f"{parts.username}@{host}"
        return f"{parts.scheme}://{host}{parts.path}"
    except ValueError:  # a port that is not a number: keep the text, less any password
        return re.sub(r"^([^/]*//[^/@:]*):[^/@]*@", r"\1@", url.partition("?")[0])


def _secrets(url: str) -> list[str]:
    """The URL and its password, longest first: what an error text must not repeat."""
    found = re.match(r"^[^/]*//[^/@:]*:([^/@]+)@", url)
    query = re.findall(r"[?&]password=([^&]+)", url)
    return sorted({url, *([found.group(1)] if found else []), *query}, key=len, reverse=True)


def _one_line(error: BaseException, url: str = "") -> str:
    """The error as one line, with the URL and any password in it masked."""
    text = " ".join(str(error).split()) or type(error).__name__
    for secret in _secrets(url) if url else ():
        text = text.replace(secret, display_url(url) if secret == url else "***")
    return text[:200]


def _column_text(text: str | None) -> str | None:
    """A text column cannot hold NUL or a lone surrogate; the JSON keeps the exact text,
    this copy (for listings) gets a replacement character instead."""
    if text is None:
        return None
    return text.encode("utf-8", "replace").decode("utf-8").replace("\x00", "\ufffd")


class PostgresConversationStore(ExportsConversations):
    """Save, load, list and export conversations in one PostgreSQL database.

    `url` is a libpq URL (`postgresql://user:password@host:port/dbname`). `create=False`
    opens an existing store only (for reading tools): no tables are created.
    `busy_timeout_s` is how long a save waits for another process's row lock before it is
    reported as LOCKED."""

    def __init__(self, url: str, *, create: bool = True, read_only: bool = False,
                 busy_timeout_s: float = DEFAULT_BUSY_TIMEOUT_S,
                 connect_timeout_s: int = DEFAULT_CONNECT_TIMEOUT_S) -> None:
        if not is_postgres_url(url):
            raise StoreError(f"{display_url(url)}: not a postgresql:// URL", FOREIGN)
        self.url = url
        self.path = display_url(url)  # where the store is, as messages name it
        self.busy_timeout_s = busy_timeout_s
        self.connect_timeout_s = connect_timeout_s
        self._versions: dict[str, int] = {}  # the version of each row this store last saw
        self._lock = threading.RLock()
        self._db: psycopg.Connection | None = None
        try:
            self._run(lambda db: self._open(db, create and not read_only), "opening it")
        except StoreError:
            self.close()
            raise

    # ----------------------------------------------------------------- connection

    def _connect(self) -> psycopg.Connection:
        try:
            db = psycopg.connect(self.url, autocommit=True,
                                 connect_timeout=max(2, int(self.connect_timeout_s)),
                                 application_name="dialog-agent")
        except psycopg.Error as error:
            raise StoreError(f"{self.path}: cannot connect to the store "
                             f"({_one_line(error, self.url)})", BROKEN) from None
        except ValueError as error:  # a URL libpq cannot parse
            raise StoreError(f"{self.path}: not a usable postgresql:// URL "
                             f"({_one_line(error, self.url)})", BROKEN) from None
        try:
            db.execute("SELECT set_config('lock_timeout', %s, false)",
                       (f"{max(1, int(self.busy_timeout_s * 1000))}ms",))
        except psycopg.Error as error:
            db.close()
            raise StoreError(f"{self.path}: cannot set up the connection "
                             f"({_one_line(error)})", BROKEN) from None
        return db

    def _run(self, work: Callable[[psycopg.Connection], T], doing: str) -> T:
        """`work` on the connection (connected again when it was lost), psycopg's errors
        turned into one-line StoreErrors."""
        with self._lock:
            if self._db is None or self._db.closed:
                self._db = self._connect()
            try:
                return work(self._db)
            except psycopg.Error as error:
                raise self._fail(error, doing) from None

    def _fail(self, error: psycopg.Error, doing: str) -> StoreError:
        """The one-line StoreError for a psycopg error met while `doing` something."""
        if isinstance(error, (pg_errors.LockNotAvailable, pg_errors.DeadlockDetected)):
            return StoreError(
                f"{self.path}: the store is locked by another program (waited "
                f"{self.busy_timeout_s:g} s while {doing})", LOCKED)
        if self._db is not None and self._db.broken:
            self._db.close()  # the next call connects again
            return StoreError(f"{self.path}: lost the connection to the store while {doing} "
                              f"({_one_line(error)})", BROKEN)
        return StoreError(f"{self.path}: store error while {doing} ({_one_line(error)})",
                          BROKEN)

    @contextmanager
    def _transaction(self, db: psycopg.Connection) -> Iterator[psycopg.Cursor]:
        with db.transaction(), db.cursor() as cursor:
            yield cursor

    # ----------------------------------------------------------------- opening

    def _open(self, db: psycopg.Connection, create: bool) -> None:
        """Check the schema; create it (when allowed) in a database that has none."""
        with self._transaction(db) as cursor:
            if create:
                cursor.execute("SELECT pg_advisory_xact_lock(%s)", (_SCHEMA_LOCK,))
            cursor.execute("SELECT to_regclass(%s) IS NOT NULL, to_regclass(%s) IS NOT NULL",
                           (TABLE, SCHEMA_TABLE))
            has_table, has_schema = cursor.fetchone()
            if not has_table and not create:
                raise StoreError(f"{self.path}: no conversation store in this database "
                                 f"(no table {TABLE})", MISSING)
            if has_table:
                self._check_layout(cursor, has_schema)
            if not has_table or not has_schema:
                if not create:
                    return
                for statement in _CREATE:
                    cursor.execute(statement)
                cursor.execute(f"INSERT INTO {SCHEMA_TABLE} (version) SELECT %s WHERE NOT "
                               f"EXISTS (SELECT 1 FROM {SCHEMA_TABLE})", (SCHEMA_VERSION,))

    def _check_layout(self, cursor: psycopg.Cursor, has_schema: bool) -> None:
        cursor.execute("SELECT column_name FROM information_schema.columns WHERE "
                       "table_schema = current_schema() AND table_name = %s", (TABLE,))
        columns = {row[0] for row in cursor.fetchall()}
        missing = [c for c in COLUMNS if c not in columns]
        if missing:
            raise StoreError(f"{self.path}: its {TABLE} table has another layout (no "
                             f"column {', '.join(missing)}), not a conversation store",
                             FOREIGN)
        if has_schema:
            cursor.execute(f"SELECT max(version) FROM {SCHEMA_TABLE}")
            found = cursor.fetchone()[0]
            if found is not None and found > SCHEMA_VERSION:
                raise StoreError(f"{self.path}: written by a newer dialog-agent (store "
                                 f"schema {found}, this one reads up to {SCHEMA_VERSION})",
                                 FOREIGN)

    # ----------------------------------------------------------------- writing

    def save(self, conversation: ConversationState) -> None:
        """Write the conversation in one transaction. Raises StoreError: LOCKED or BROKEN
        when the store cannot be written (nothing was saved), CONFLICT when another writer
        changed this conversation since this store last read or wrote it."""
        cid = conversation.id
        row = (conversation.state.value, _column_text(conversation.original_query),
               time.time(), encode_conversation(conversation), len(conversation.turns))
        with self._lock:
            expected = self._versions.get(cid)
            version = self._run(lambda db: self._write(db, cid, row, expected), "saving")
            self._versions[cid] = version

    def _write(self, db: psycopg.Connection, cid: str, row: tuple, expected: int | None
               ) -> int:
        """Check the stored version under a row lock and write the next one."""
        version = (expected or 0) + 1
        with self._transaction(db) as cursor:
            cursor.execute(f"SELECT version FROM {TABLE} WHERE id = %s FOR UPDATE", (cid,))
            found = cursor.fetchone()
            if found is not None and found[0] != expected:
                raise StoreError(conflict_message(self.path, cid, expected, found[0]),
                                 CONFLICT)
            if found is None:
                cursor.execute(
                    f"INSERT INTO {TABLE} (state, original_query, updated_at, data, turns, "
                    "version, id) VALUES (%s, %s, %s, %s, %s, %s, %s) "
                    "ON CONFLICT (id) DO NOTHING", (*row, version, cid))
                if cursor.rowcount == 0:  # another writer inserted it after our SELECT
                    raise StoreError(conflict_message(self.path, cid, None, 1), CONFLICT)
            else:
                cursor.execute(
                    f"UPDATE {TABLE} SET state = %s, original_query = %s, updated_at = %s, "
                    "data = %s, turns = %s, version = %s WHERE id = %s", (*row, version, cid))
        return version

    def delete(self, conversation_id: str) -> bool:
        def work(db: psycopg.Connection) -> bool:
            return db.execute(f"DELETE FROM {TABLE} WHERE id = %s",
                              (conversation_id,)).rowcount > 0

        with self._lock:
            deleted = self._run(work, "deleting")
            self._versions.pop(conversation_id, None)
            return deleted

    # ----------------------------------------------------------------- reading

    def _query(self, sql: str, args: tuple = (), doing: str = "reading") -> list[tuple]:
        return self._run(lambda db: db.execute(sql, args).fetchall(), doing)

    def load(self, conversation_id: str) -> ConversationState | None:
        """The stored conversation, or None when the id is not in the store. Raises
        StoreError (UNREADABLE) for a row whose JSON is broken."""
        with self._lock:
            rows = self._query(f"SELECT data, version FROM {TABLE} WHERE id = %s",
                               (conversation_id,), f"loading conversation {conversation_id!r}")
            if not rows:
                return None
            data, version = rows[0]
            conversation = decode_conversation(self.path, conversation_id, data)
            self._versions[conversation_id] = version
            return conversation

    def __contains__(self, conversation_id: object) -> bool:
        if not isinstance(conversation_id, str):
            return False
        return bool(self._query(f"SELECT 1 FROM {TABLE} WHERE id = %s", (conversation_id,)))

    def list(self) -> list[StoredConversation]:
        """All stored conversations, the most recently changed first."""
        rows = self._query(f"SELECT id, state, original_query, updated_at, version, turns "
                           f'FROM {TABLE} ORDER BY updated_at DESC, id COLLATE "C"',
                           doing="listing")
        return [listed_row(row) for row in rows]

    def check_integrity(self) -> None:
        """Nothing to do: PostgreSQL checks its own pages (a damaged one fails the query)."""

    def close(self) -> None:
        with self._lock:
            if self._db is not None:
                self._db.close()

    def __enter__(self) -> "PostgresConversationStore":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
