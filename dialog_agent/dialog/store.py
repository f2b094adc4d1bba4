"""Conversations on disk: one SQLite file (`--store FILE`), one row per conversation.

Why SQLite and a JSON column: it is in the standard library, safe for a chat and a test
runner to share one file, and the JSON is exactly `ConversationState.to_dict()`, so an
export is the same data a reload continues from. `dialog-agent conversations` lists, shows
and exports what is stored.

What the store promises:
- every `save` is one transaction (WAL journal, a busy timeout), so a killed process loses
  at most the save in flight;
- a locked, broken or foreign file is a `StoreError` with a one-line message (its `kind`
  says which), raised on the call where it happens;
- two writers to one conversation are refused: each row has a version, and a save only
  replaces the version this store last read or wrote (an optimistic check);
- every row is checked when read (`store_rows.py`): a bad row is named by its id, the
  others are still listed; an export first runs `PRAGMA quick_check`, so a damaged file is
  reported instead of exported as fewer (or no) conversations;
- `read_only=True` (the reading tools) opens the file read-only: it reads in a folder
  without write access and never upgrades or otherwise writes the file.
"""
from __future__ import annotations

import json
import os
import sqlite3
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from urllib.parse import quote

from dialog_agent.dialog.state import ConversationState
from dialog_agent.dialog.store_rows import is_utf8, listed_row_problem, version_problem

MEMORY = ":memory:"  # the path of an in-memory store (`ConversationStore(None)`)
SCHEMA_VERSION = 2  # 1: no version column (still read, and upgraded on open)
DEFAULT_BUSY_TIMEOUT_S = 2.0
TABLE = "conversations"
COLUMNS = ("id", "state", "original_query", "updated_at", "data", "version")

_CREATE = f"""
CREATE TABLE IF NOT EXISTS {TABLE} (
    id TEXT PRIMARY KEY,
    state TEXT NOT NULL,
    original_query TEXT,
    updated_at REAL NOT NULL,
    data TEXT NOT NULL,
    version INTEGER NOT NULL DEFAULT 0
)
"""

# StoreError.kind values
LOCKED = "locked"
BROKEN = "broken"
FOREIGN = "foreign"
CONFLICT = "conflict"
MISSING = "missing"
UNREADABLE = "unreadable"


class StoreError(ValueError):
    """A store that cannot be used for this call; one line, `kind` says why (LOCKED,
    BROKEN, FOREIGN, CONFLICT, MISSING, UNREADABLE)."""

    def __init__(self, message: str, kind: str = BROKEN) -> None:
        super().__init__(message)
        self.kind = kind


@dataclass(frozen=True)
class StoredConversation:
    """One line of `ConversationStore.list()`."""

    id: str
    state: str
    original_query: str | None
    updated_at: float  # wall-clock seconds since the epoch
    version: int = 0
    turns: int = 0
    problem: str | None = None  # why the row cannot be read (its other fields are blanks)


class PartialExport(ValueError):
    """An export of all conversations that could not read some rows: `exported` holds the
    readable ones, `problems` one line per unreadable row (its id and why)."""

    def __init__(self, path: Path | str, exported: dict[str, Any], problems: list[str]) -> None:
        super().__init__(f"{path}: {len(problems)} of {len(problems) + len(exported['conversations'])} "
                         f"conversations cannot be read: {problems[0]}")
        self.exported = exported
        self.problems = problems


def _one_line(error: BaseException) -> str:
    """SQLite quotes a damaged schema's SQL in its message: one line, cut."""
    text = " ".join(str(error).split())
    return text if len(text) <= 160 else text[:160] + "..."


def _text(data: bytes) -> str:
    """TEXT as str; bytes that are not UTF-8 (only a damaged file has them) become lone
    surrogates, which the row checks report (`store_rows.is_utf8`)."""
    return data.decode("utf-8", "surrogateescape")


def _is_locked(error: sqlite3.Error) -> bool:
    code = getattr(error, "sqlite_errorcode", None)
    if code is not None:
        return code & 0xFF in (sqlite3.SQLITE_BUSY, sqlite3.SQLITE_LOCKED)
    return "locked" in str(error) or "busy" in str(error)


class ExportsConversations:
    """`export_json` and `write_json`, the same for every store: built on the store's own
    `load`, `list`, `check_integrity` and `path` (`export_conversations`)."""

    def export_json(self, conversation_id: str | None = None) -> dict[str, Any]:
        """One conversation as `ConversationState.to_dict()`, or all of them under
        {"conversations": [...]} when no id is given."""
        return export_conversations(self, conversation_id)

    def write_json(self, out_path: str | Path, conversation_id: str | None = None) -> Path:
        """`export_json` written to a file (UTF-8, indented)."""
        return write_export(out_path, self.export_json(conversation_id))


class ConversationStore(ExportsConversations):
    """Save, load, list and export conversations in one SQLite file.

    `create=False` opens an existing store only (for reading tools). `busy_timeout_s` is how
    long a call waits for another process's lock before it is reported as LOCKED."""

    def __init__(self, path: str | Path | None, *, create: bool = True, read_only: bool = False,
                 busy_timeout_s: float = DEFAULT_BUSY_TIMEOUT_S) -> None:
        self.in_memory = path is None or str(path) == MEMORY  # gone when closed
        self.path = Path(MEMORY if path is None else path)
        self.busy_timeout_s = busy_timeout_s
        self._versions: dict[str, int] = {}  # the version of each row this store last saw
        self._lock = threading.RLock()
        self.read_only = read_only and not self.in_memory
        self._no_table = False  # a read-only store of an empty file: nothing stored
        self._version_sql = "version"  # "0" for a schema-1 store read without upgrading it
        if self.in_memory:
            self._db = sqlite3.connect(MEMORY, isolation_level=None, check_same_thread=False)
            self._open()
            return
        if (not create or self.read_only) and not self.path.is_file():
            raise StoreError(f"{self.path}: no such store file", MISSING)
        if self.path.parent and not self.path.parent.exists():
            raise StoreError(f"{self.path}: the folder {self.path.parent} does not exist",
                             MISSING)
        if self.path.exists() and not self.path.is_file():
            raise StoreError(f"{self.path}: not a file", FOREIGN)
        self._connect_and_open()
        self._inode = os.stat(self.path).st_ino

    def _connect(self, mode: str = "") -> None:
        target, uri = str(self.path), False
        if mode:  # a URI, so SQLite opens the file read-only (or as immutable)
            target, uri = f"file:{quote(str(self.path.resolve()))}?{mode}", True
        try:
            self._db = sqlite3.connect(target, timeout=self.busy_timeout_s, uri=uri,
                                       isolation_level=None, check_same_thread=False)
        except sqlite3.Error as error:
            raise StoreError(f"{self.path}: cannot open the store ({_one_line(error)})", BROKEN) from None
        self._db.text_factory = _text  # a damaged page may hold bytes that are not UTF-8

    def _connect_and_open(self) -> None:
        """Open read-write, or read-only; a WAL store in a folder without write access
        cannot make its `-shm` file, so it is then read as immutable (nobody can be writing
        it there)."""
        modes = ("mode=ro", "immutable=1") if self.read_only else ("",)
        for number, mode in enumerate(modes):
            self._connect(mode)
            try:
                self._open()
                return
            except StoreError as error:
                self._db.close()
                if number + 1 == len(modes) or not any(
                        text in str(error) for text in ("unable to open", "readonly database")):
                    raise

    def _check_file(self) -> None:
        """SQLite would go on writing to a deleted or replaced file: refuse instead."""
        if self.in_memory:
            return
        try:
            same = os.stat(self.path).st_ino == self._inode
        except OSError:
            same = False
        if not same:
            raise StoreError(f"{self.path}: the store file was removed or replaced since it "
                             "was opened", BROKEN)

    # ----------------------------------------------------------------- opening

    def _fail(self, error: sqlite3.Error | UnicodeDecodeError, doing: str) -> StoreError:
        """The one-line StoreError for an sqlite error met while `doing` something."""
        if isinstance(error, UnicodeDecodeError):  # SQLite quoted a damaged schema's bytes
            return StoreError(f"{self.path}: not a conversation store, or a damaged one (bytes "
                              f"that are not UTF-8 while {doing})", BROKEN)
        if _is_locked(error):
            return StoreError(
                f"{self.path}: the store is locked by another program (waited "
                f"{self.busy_timeout_s:g} s while {doing})", LOCKED)
        if isinstance(error, sqlite3.DatabaseError) and (
                "not a database" in str(error) or "malformed" in str(error)):
            return StoreError(f"{self.path}: not a conversation store, or a damaged one "
                              f"({_one_line(error)})", BROKEN)
        return StoreError(f"{self.path}: store error while {doing} ({_one_line(error)})", BROKEN)

    def _open(self) -> None:
        """Check the schema (create it in an empty file, upgrade version 1), turn on WAL."""
        try:
            tables = [row[0] for row in self._db.execute(
                "SELECT name FROM sqlite_master WHERE type = 'table'")]
            user_version = self._db.execute("PRAGMA user_version").fetchone()[0]
        except (sqlite3.Error, UnicodeDecodeError) as error:
            raise self._fail(error, "opening it") from None
        if user_version > SCHEMA_VERSION:
            raise StoreError(f"{self.path}: written by a newer dialog-agent (store schema "
                             f"{user_version}, this one reads up to {SCHEMA_VERSION})", FOREIGN)
        if TABLE not in tables and tables:
            names = ", ".join(sorted(tables)[:5])
            raise StoreError(f"{self.path}: a SQLite database of another program (tables: "
                             f"{names}), not a conversation store", FOREIGN)
        if self.read_only:
            self._open_read_only(tables)
            return
        try:
            if self._db.execute("PRAGMA journal_mode").fetchone()[0].lower() != "wal":
                self._db.execute("PRAGMA journal_mode = WAL")
            if TABLE not in tables:
                self._write(_CREATE, f"PRAGMA user_version = {SCHEMA_VERSION}")
                return
            columns = {row[1] for row in self._db.execute(f"PRAGMA table_info({TABLE})")}
            missing = [c for c in COLUMNS if c not in columns and c != "version"]
            if missing:
                raise StoreError(f"{self.path}: its {TABLE} table has another layout (no "
                                 f"column {', '.join(missing)}), not a conversation store",
                                 FOREIGN)
            if "version" not in columns:  # a schema-1 store: add the row versions
                self._write(f"ALTER TABLE {TABLE} ADD COLUMN version INTEGER NOT NULL "
                            "DEFAULT 0", f"PRAGMA user_version = {SCHEMA_VERSION}")
        except (sqlite3.Error, UnicodeDecodeError) as error:
            raise self._fail(error, "opening it") from None

    def _open_read_only(self, tables: list[str]) -> None:
        """Check the layout without changing it (no WAL switch, no table, no upgrade)."""
        if TABLE not in tables:
            self._no_table = True
            return
        try:
            columns = {row[1] for row in self._db.execute(f"PRAGMA table_info({TABLE})")}
        except (sqlite3.Error, UnicodeDecodeError) as error:
            raise self._fail(error, "opening it") from None
        missing = [c for c in COLUMNS if c not in columns and c != "version"]
        if missing:
            raise StoreError(f"{self.path}: its {TABLE} table has another layout (no column "
                             f"{', '.join(missing)}), not a conversation store", FOREIGN)
        if "version" not in columns:
            self._version_sql = "0"

    def check_integrity(self) -> None:
        """`PRAGMA quick_check`: StoreError (BROKEN) naming the first problem when pages of
        the file are damaged, so a damaged store is never read as fewer conversations."""
        if self._no_table:
            return
        try:
            found = [row[0] for row in self._query("PRAGMA quick_check", doing="checking it")]
        except StoreError as error:
            raise StoreError(f"{self.path}: the store is damaged ({str(error).split(': ', 1)[-1]})",
                             BROKEN) from None
        if found != ["ok"]:
            lines = [line for line in "\n".join(found).splitlines() if not line.startswith("***")]
            raise StoreError(f"{self.path}: the store is damaged (SQLite's quick_check: "
                             f"{(lines or ['?'])[0][:120]}; {len(lines)} problems)", BROKEN)

    def _write(self, *statements: str) -> None:
        self._db.execute("BEGIN IMMEDIATE")
        try:
            for statement in statements:
                self._db.execute(statement)
            self._db.execute("COMMIT")
        except BaseException:
            self._db.execute("ROLLBACK")
            raise

    # ----------------------------------------------------------------- writing

    def save(self, conversation: ConversationState) -> None:
        """Write the conversation in one transaction. Raises StoreError: LOCKED or BROKEN
        when the file cannot be written (nothing was saved), CONFLICT when another writer
        changed this conversation since this store last read or wrote it."""
        data = encode_conversation(conversation)
        cid = conversation.id
        row = (conversation.state.value, conversation.original_query, time.time(), data)
        with self._lock:
            self._check_file()
            try:
                self._db.execute("BEGIN IMMEDIATE")
            except sqlite3.Error as error:
                raise self._fail(error, "saving") from None
            try:
                found = self._db.execute(f"SELECT version FROM {TABLE} WHERE id = ?",
                                         (cid,)).fetchone()
                expected = self._versions.get(cid)
                if found is not None and found[0] != expected:
                    raise StoreError(conflict_message(self.path, cid, expected, found[0]), CONFLICT)
                version = (expected or 0) + 1
                if found is None:
                    self._db.execute(
                        f"INSERT INTO {TABLE} (state, original_query, updated_at, data, "
                        "version, id) VALUES (?, ?, ?, ?, ?, ?)", (*row, version, cid))
                else:
                    self._db.execute(
                        f"UPDATE {TABLE} SET state = ?, original_query = ?, updated_at = ?, "
                        "data = ?, version = ? WHERE id = ?", (*row, version, cid))
                self._db.execute("COMMIT")
            except BaseException as error:
                self._rollback()
                if isinstance(error, (sqlite3.Error, UnicodeDecodeError)):
                    raise self._fail(error, "saving") from None
                raise
            self._versions[cid] = version

    def _rollback(self) -> None:
        try:
            self._db.execute("ROLLBACK")
        except sqlite3.Error:
            pass  # no transaction left (sqlite rolled it back itself)

    def delete(self, conversation_id: str) -> bool:
        with self._lock:
            try:
                cursor = self._db.execute(f"DELETE FROM {TABLE} WHERE id = ?",
                                          (conversation_id,))
            except (sqlite3.Error, UnicodeDecodeError) as error:
                raise self._fail(error, "deleting") from None
            self._versions.pop(conversation_id, None)
            return cursor.rowcount > 0

    # ----------------------------------------------------------------- reading

    def _query(self, sql: str, args: tuple = (), doing: str = "reading") -> list[tuple]:
        with self._lock:
            try:
                return self._db.execute(sql, args).fetchall()
            except (sqlite3.Error, UnicodeDecodeError) as error:
                raise self._fail(error, doing) from None

    def load(self, conversation_id: str) -> ConversationState | None:
        """The stored conversation, or None when the id is not in the store. Raises
        StoreError (UNREADABLE) for a row whose JSON is broken."""
        if self._no_table:
            return None
        rows = self._query(f"SELECT data, {self._version_sql} FROM {TABLE} WHERE id = ?",
                           (conversation_id,), f"loading conversation {conversation_id!r}")
        if not rows:
            self.check_integrity()  # a damaged page hides a row: not "no such conversation"
            return None
        data, version = rows[0]
        problem = version_problem(version)
        if problem is not None:
            raise StoreError(f"{self.path}: conversation {conversation_id!r} cannot be read "
                             f"({problem})", UNREADABLE)
        conversation = decode_conversation(self.path, conversation_id, data)
        self._versions[conversation_id] = version
        return conversation

    def __contains__(self, conversation_id: object) -> bool:
        if self._no_table:
            return False
        return bool(self._query(f"SELECT 1 FROM {TABLE} WHERE id = ?", (conversation_id,)))

    def list(self) -> list[StoredConversation]:
        """All stored conversations, the most recently changed first; a row whose columns
        do not fit is listed with its `problem` (and blanks)."""
        if self._no_table:
            return []
        rows = self._query(
            f"SELECT id, state, original_query, updated_at, {self._version_sql}, "
            f"CASE WHEN json_valid(data) THEN json_array_length(data, '$.turns') END "
            f"FROM {TABLE} "
            "ORDER BY typeof(updated_at) = 'text', updated_at DESC, id", doing="listing")
        return [listed_row(row) for row in rows]

    def close(self) -> None:
        self._db.close()

    def __enter__(self) -> "ConversationStore":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def listed_row(row: tuple) -> StoredConversation:
    """One `list()` row (id, state, query, updated_at, version, turns), checked."""
    cid, state, query, updated, version, turns = row
    problem = listed_row_problem(cid, state, query, updated, version, turns)
    if problem is not None:
        return StoredConversation(str(cid), "?", None, 0.0, 0, 0, problem=problem)
    return StoredConversation(cid, state, query, float(updated), version, int(turns or 0))


def export_conversations(store: Any, conversation_id: str | None) -> dict[str, Any]:
    """What `export_json` gives, for any store with `load`, `list`, `check_integrity` and
    `path`. All conversations: a damaged store is a StoreError (BROKEN) before anything is
    read, unreadable rows a PartialExport that holds the readable ones."""
    if conversation_id is not None:
        conversation = store.load(conversation_id)
        if conversation is None:
            raise StoreError(f"{store.path}: no conversation {conversation_id!r}", MISSING)
        return conversation.to_dict()
    store.check_integrity()
    exported, problems = [], []
    for item in store.list():
        if item.problem is not None:
            problems.append(f"conversation {item.id!r} cannot be read ({item.problem})")
            continue
        try:
            conversation = store.load(item.id)
        except StoreError as error:
            if error.kind != UNREADABLE:
                raise
            problems.append(str(error).split(": ", 1)[-1])
            continue
        if conversation is not None:
            exported.append(conversation.to_dict())
    result = {"conversations": exported}
    if problems:
        raise PartialExport(store.path, result, problems)
    return result


def write_export(out_path: str | Path, exported: dict[str, Any]) -> Path:
    """An export written to a file (UTF-8, indented)."""
    out = Path(out_path)
    out.write_text(json.dumps(exported, indent=2, ensure_ascii=False) + "\n", encoding="utf-8")
    return out


def encode_conversation(conversation: ConversationState) -> str:
    """The JSON text a store keeps for a conversation: UTF-8 where it can be, JSON escapes
    for what cannot (a lone surrogate)."""
    data = json.dumps(conversation.to_dict(), ensure_ascii=False)
    if not data.isascii():
        try:
            data.encode("utf-8")
        except UnicodeEncodeError:
            data = json.dumps(conversation.to_dict())
    return data


def conflict_message(path: Path | str, cid: str, expected: int | None, found: int) -> str:
    """The one line a store says when another writer changed `cid` first."""
    if expected is None:
        return (f"{path}: conversation {cid!r} was created by another chat meanwhile; "
                "not overwritten")
    return (f"{path}: conversation {cid!r} was changed by another chat (stored version "
            f"{found}, this chat has {expected}); not overwritten")


def decode_conversation(path: Path | str, cid: str, data: Any) -> ConversationState:
    """A stored row's JSON as a conversation; StoreError (UNREADABLE) when it is broken."""
    if isinstance(data, str) and not is_utf8(data):
        raise StoreError(f"{path}: conversation {cid!r} cannot be read (its data holds bytes "
                         "that are not UTF-8: a damaged row)", UNREADABLE)
    try:
        conversation = ConversationState.from_dict(json.loads(data))
    except (ValueError, KeyError, TypeError, AttributeError, RecursionError, OverflowError) as error:
        reason = str(error).splitlines()[0][:80] if str(error) else type(error).__name__
        raise StoreError(f"{path}: conversation {cid!r} cannot be read ({reason})",
                         UNREADABLE) from None
    if conversation.id != cid:
        raise StoreError(f"{path}: conversation {cid!r} cannot be read (its data is of "
                         f"conversation {str(conversation.id)[:40]!r})", UNREADABLE)
    return conversation
