"""Seeded fuzzing of the conversation store as it is read back: rows and pages.

Made from a small real store (conversations with turns, saved by the real manager): a
column of a row set to a hostile value (text in `updated_at` or `version`, a blob, nan, a
huge number, a mutated `data` JSON), a page overwritten (zeros, an empty leaf, random
bytes), the file cut short or grown, header bytes changed, or the store replaced by a
special file. Each input goes through what `conversations list/export` and `chat
--conversation` do: open read-only, list, export all, load each id, then open for writing,
load and save one conversation. An export that succeeds must hold every conversation the
file still has (`misaligned` counts a conversation silently dropped).
"""
from __future__ import annotations

import copy
import json
import random
import sqlite3
import tempfile
from pathlib import Path

from tools.fuzz.mutations import HOSTILE_VALUES, dump_json, make_special, mutate_data, mutate_text
from tools.fuzz.tally import FuzzTally, judge

COLUMNS = ("state", "original_query", "updated_at", "version", "data")
ROW_VALUES = [v for v in HOSTILE_VALUES if not isinstance(v, (list, dict))] + [
    "yesterday", "two", "1.5", b"\x00\x01", -5, 2**63 - 1, "idle", "resolved", 1e300]
SPECIAL = ("/dev/zero", "/dev/null", "fifo", "folder", "dangling")
UTTERANCES = ["bring me the cup", "the green one", "open the fridge", "put that in the sink", "yes"]


def _base_store(path: Path) -> list[str]:
    """A store with five conversations of a few turns each (the real manager, a stand-in NLU)."""
    from dialog_agent.clarifiers import make_clarifier
    from dialog_agent.dialog.manager import DialogManager
    from dialog_agent.dialog.store import ConversationStore
    from dialog_agent.perception.scene_file import SceneFileProvider
    from dialog_agent.scenes import demo_scene_path
    from tools.fuzz.chat import FuzzNLU

    ids = [f"c{n}" for n in range(5)]
    with ConversationStore(path) as store:
        manager = DialogManager(FuzzNLU(), make_clarifier("attribute"),
                                SceneFileProvider(demo_scene_path("kitchen_table")), store=store)
        for n, cid in enumerate(ids):
            manager.start(cid)
            for utterance in UTTERANCES[: n + 1]:
                manager.say(cid, utterance)
    return ids


def _set_column(rng: random.Random, path: Path, ids: list[str]) -> str:
    cid, column = rng.choice(ids), rng.choice(COLUMNS)
    with sqlite3.connect(str(path)) as db:
        if column == "data" and rng.random() < 0.7:
            try:
                data = json.loads(db.execute("SELECT data FROM conversations WHERE id = ?", (cid,)).fetchone()[0])
            except (ValueError, TypeError):  # already mutated by this input
                data = {"id": cid}
            value = dump_json(mutate_data(rng, data)) if rng.random() < 0.6 else \
                mutate_text(rng, json.dumps(data), 50_000)
        else:
            value = copy.deepcopy(rng.choice(ROW_VALUES))
            if isinstance(value, float) and value != value:
                value = None  # sqlite stores nan as NULL
            elif isinstance(value, int) and not -2**63 <= value < 2**63:
                value = str(value)  # what another program could have written: its digits
        try:
            db.execute(f"UPDATE conversations SET {column} = ? WHERE id = ?", (value, cid))
        except sqlite3.IntegrityError:  # NOT NULL: a NULL cannot be stored there
            value = "null"
            db.execute(f"UPDATE conversations SET {column} = ? WHERE id = ?", (value, cid))
    db.close()
    return f"row {cid} {column}={str(value)[:60]}"


def _damage_pages(rng: random.Random, path: Path) -> str:
    data = bytearray(path.read_bytes())
    page = 4096
    pages = len(data) // page
    roll = rng.randrange(5)
    if roll == 0:
        number = rng.randrange(1, pages)
        fill = rng.choice([bytes(page), b"\x0d" + bytes(page - 1), b"\x0a" + bytes(page - 1),
                           bytes(rng.randrange(256) for _ in range(page))])
        data[number * page:(number + 1) * page] = fill
        what = f"page {number + 1} overwritten"
    elif roll == 1:
        data = data[: rng.randrange(len(data))]
        what = "cut short"
    elif roll == 2:
        data += bytes(rng.randrange(256) for _ in range(rng.randint(1, 5000)))
        what = "grown"
    elif roll == 3:
        for _ in range(rng.randint(1, 4)):
            data[rng.randrange(100)] = rng.randrange(256)
        what = "header bytes"
    else:
        for _ in range(rng.randint(1, 20)):
            data[rng.randrange(len(data))] = rng.randrange(256)
        what = "bytes anywhere"
    path.write_bytes(bytes(data))
    return what


def _special(rng: random.Random, path: Path) -> str:
    kind = rng.choice(SPECIAL)
    make_special(path, kind)
    return f"store is {kind}"


def _read_everything(path: Path, ids: list[str], tally: FuzzTally, what: str) -> None:
    """What the reading tools and a resumed chat do; StoreError/PartialExport are refusals."""
    from dialog_agent.dialog.stores import open_store

    with open_store(str(path), read_only=True) as store:
        store.check_integrity()
        listed = store.list()
        exported = store.export_json()  # PartialExport when a row is unreadable
        found = [c["id"] for c in exported["conversations"]]
        if sorted(found) != sorted(item.id for item in listed):
            tally.misaligned += 1
            tally.fail("export differs from list", (what, found))
        for item in listed:
            store.load(item.id)
    with open_store(str(path)) as store:  # `chat --conversation ID`: load, then save again
        conversation = store.load(ids[0])
        if conversation is not None:
            store.save(conversation)


def fuzz_store_rows(count: int, seed: int = 0) -> FuzzTally:
    """The store's rows and pages, mutated (see the module doc)."""
    from dialog_agent.dialog.store import PartialExport, StoreError

    rng = random.Random(seed)
    tally = FuzzTally("store rows")
    with tempfile.TemporaryDirectory() as tmp:
        base = Path(tmp) / "base.db"
        ids = _base_store(base)
        original = base.read_bytes()
        path = Path(tmp) / "store.db"
        for _ in range(count):
            for leftover in (path, path.with_name(path.name + "-wal"), path.with_name(path.name + "-shm")):
                if leftover.is_dir() and not leftover.is_symlink():
                    leftover.rmdir()
                elif leftover.is_symlink() or leftover.exists():
                    leftover.unlink()
            path.write_bytes(original)
            roll = rng.random()
            if roll < 0.55:
                what = _set_column(rng, path, ids)
                if rng.random() < 0.3:
                    what += "; " + _set_column(rng, path, ids)
            elif roll < 0.92:
                what = _damage_pages(rng, path)
            else:
                what = _special(rng, path)
            judge(tally, lambda: _read_everything(path, ids, tally, what), (StoreError, PartialExport),
                  what, len(str(path)) + 40)
    return tally
