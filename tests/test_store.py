"""Conversations saved to a store: reload in a new manager and continue; list; JSON export.

The contract tests take `backend` and run on both stores (SQLite and PostgreSQL, the latter
on the test session's throwaway cluster); the rest are about SQLite files."""
import json

import pytest

from dialog_agent.dialog.manager import DialogManager, DialogState
from dialog_agent.perception.timeline import TimelineProvider
from dialog_agent.dialog.state import ConversationState
from dialog_agent.dialog.store import ConversationStore, StoreError
from dialog_fakes import FakeClock, FakeNLU, WordClarifier, entry
from store_backends import PostgresBackend, SqliteBackend

OBJECTS = (entry(1, "cup", "red", x=0), entry(2, "cup", "green", x=100))


@pytest.fixture(params=["sqlite", "postgresql"])
def backend(request, tmp_path):
    if request.param == "sqlite":
        return SqliteBackend(tmp_path / "conversations.db")
    return PostgresBackend(request.getfixturevalue("postgres_url"))


def manager_with(store, clock=None):
    provider = TimelineProvider(OBJECTS, [(0.0, [1, 2])])
    return DialogManager(FakeNLU(), WordClarifier(), provider, clock=clock or FakeClock(10.0),
                         store=store)


def test_save_reload_and_continue_in_a_new_manager(backend):
    first = manager_with(backend.open())
    cid = first.start("kitchen-1")
    assert first.say(cid, "bring me that cup").kind == "question"

    # A new process: new store object, new manager, same store.
    second = manager_with(backend.open())
    assert second.start("kitchen-1") == "kitchen-1"
    resumed = second.state("kitchen-1")
    assert resumed.state is DialogState.AWAITING_CLARIFICATION
    assert resumed.original_query == "bring me that cup"
    assert [e.id for e in resumed.cache.entries] == [1, 2]
    turn = second.say("kitchen-1", "the green one")
    assert (turn.kind, turn.text, turn.grounded.id) == ("api_call", "carry #cup", 2)
    assert second.say("kitchen-1", "open the fridge").text == "open fridge"

    # The saved copy includes the continuation.
    third = backend.open().load("kitchen-1")
    assert [t.text for t in third.turns][-2:] == ["carry #cup", "open fridge"]
    assert third.state is DialogState.RESOLVED


def test_list_delete_and_unknown_ids(backend):
    store = backend.open()
    manager = manager_with(store)
    a, b = manager.start("a"), manager.start("b")
    manager.say(b, "wash that cup")
    listed = {item.id: item for item in store.list()}
    assert set(listed) == {"a", "b"}
    assert listed["b"].state == "awaiting_clarification"
    assert listed["b"].original_query == "wash that cup"
    assert (listed["b"].turns, listed["b"].version) == (1, 2)
    assert [item.id for item in store.list()] == ["b", "a"]  # the most recently changed first
    assert "a" in store and "zzz" not in store
    assert store.load("zzz") is None
    assert store.delete("a") and not store.delete("a")
    assert [item.id for item in store.list()] == ["b"]


def test_json_export_matches_the_state_and_is_valid_json(tmp_path, backend):
    store = backend.open()
    manager = manager_with(store)
    cid = manager.start("x")
    manager.say(cid, "bring me that cup")
    manager.say(cid, "the red one")
    one = store.export_json("x")
    assert one == manager.export_json("x")
    out = store.write_json(tmp_path / "x.json", "x")
    loaded = json.loads(out.read_text(encoding="utf-8"))
    again = ConversationState.from_dict(loaded)
    assert again.turns[-1].grounded.id == 1
    assert [e.kind for e in again.events][:2] == ["perception", "user_said"]
    everything = store.export_json()
    assert [c["id"] for c in everything["conversations"]] == ["x"]
    with pytest.raises(StoreError, match="no conversation 'nope'"):
        store.export_json("nope")


def test_a_file_that_is_not_a_database_is_a_one_line_error(tmp_path):
    bad = tmp_path / "notes.db"
    bad.write_text("this is not sqlite " * 100)
    with pytest.raises(StoreError, match="notes.db: not a conversation store"):
        ConversationStore(bad)


def test_a_missing_folder_is_named(tmp_path):
    with pytest.raises(StoreError, match="does not exist"):
        ConversationStore(tmp_path / "missing" / "c.db")


def test_a_narrowed_cache_survives_the_reload(backend):
    """Mid-clarification, the clarifier's narrowing is part of the saved state."""
    objects = OBJECTS + (entry(3, "apple", "red", x=200),)

    def manager(store):
        provider = TimelineProvider(objects, [(0.0, [1, 2, 3])])
        return DialogManager(FakeNLU(), WordClarifier(), provider, clock=FakeClock(), store=store)

    first = manager(backend.open())
    cid = first.start("n")
    first.say(cid, "bring me that")  # cup, cup, apple -> point or describe
    assert first.say(cid, "the red one").kind == "question"  # red cup + red apple left
    second = manager(backend.open())
    second.start("n")
    assert [e.id for e in second.state("n").cache.entries] == [1, 3]
    turn = second.say("n", "the cup")  # only the red cup is a cup among [1, 3]
    assert (turn.kind, turn.grounded.id) == ("api_call", 1)


def test_conversations_command_lists_shows_and_exports(tmp_path, capsys, backend):
    from cli.main import main

    path = backend.spec
    manager = manager_with(backend.open())
    manager.start("k1")
    manager.say("k1", "wash that cup")
    assert main(["conversations", "list", "--store", str(path)]) == 0
    listed = capsys.readouterr().out
    assert listed.startswith("k1\tawaiting_clarification\t1 turns\t") and "wash that cup" in listed
    assert main(["conversations", "show", "--store", str(path), "k1"]) == 0
    shown = capsys.readouterr().out
    assert "you> wash that cup" in shown and "robot> I see multiple cups." in shown
    out = tmp_path / "k1.json"
    assert main(["conversations", "export", "--store", str(path), "k1", "--out", str(out)]) == 0
    assert json.loads(out.read_text())["original_query"] == "wash that cup"
    assert capsys.readouterr().out.strip() == f"wrote {out}"
    assert main(["conversations", "export", "--store", str(path)]) == 0
    assert [c["id"] for c in json.loads(capsys.readouterr().out)["conversations"]] == ["k1"]
    assert main(["conversations", "show", "--store", str(path), "zz"]) == 2
    assert "no conversation 'zz'" in capsys.readouterr().err
    manager.say("k1", "the red one")  # a call: show says which object it grounded
    assert main(["conversations", "show", "--store", str(path), "k1"]) == 0
    assert "robot> wash #cup  [api_call]  grounded object: #1 cup (red) box [" in capsys.readouterr().out


def test_listing_a_missing_store_creates_nothing(tmp_path, capsys):
    from cli.main import main

    assert main(["conversations", "list", "--store", str(tmp_path / "none.db")]) == 2
    assert "no such store file" in capsys.readouterr().err
    assert not (tmp_path / "none.db").exists()  # reading never creates a store


def test_the_store_uses_wal_and_a_busy_timeout(tmp_path):
    store = ConversationStore(tmp_path / "c.db", busy_timeout_s=0.5)
    assert store._db.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    assert store._db.execute("PRAGMA busy_timeout").fetchone()[0] == 500


def test_two_writers_to_one_conversation_are_refused_not_overwritten(backend):
    first, second = manager_with(backend.open()), manager_with(backend.open())
    first.start("k")
    first.say("k", "open the fridge")
    second.start("k")  # a second chat resumes the conversation (and saves it)
    second.say("k", "open the door")
    with pytest.raises(StoreError, match="changed by another chat") as caught:
        first.say("k", "wash that cup")
    assert caught.value.kind == "conflict"
    stored = backend.open().load("k")
    assert [t.text for t in stored.turns] == ["open fridge", "open door"]  # nothing lost
    second.say("k", "open the window")  # the newest writer goes on
    assert len(backend.open().load("k").turns) == 3


def test_a_new_conversation_created_twice_is_a_conflict(backend):
    a, b = backend.open(), backend.open()
    a.save(ConversationState(id="same"))
    with pytest.raises(StoreError, match="created by another chat") as caught:
        b.save(ConversationState(id="same"))
    assert caught.value.kind == "conflict"


def test_a_lock_held_by_another_connection_is_named_on_open_and_on_save(tmp_path):
    import sqlite3

    path = tmp_path / "c.db"
    store = ConversationStore(path, busy_timeout_s=0.05)
    store.save(ConversationState(id="x"))
    other = sqlite3.connect(str(path), isolation_level=None)
    other.execute("BEGIN EXCLUSIVE")
    with pytest.raises(StoreError, match="locked by another program") as caught:
        store.save(ConversationState(id="y"))
    assert caught.value.kind == "locked"
    other.execute("COMMIT")
    store.save(ConversationState(id="y"))  # the lock is gone: saving works again
    assert "y" in store


@pytest.mark.parametrize("setup, message", [
    ("CREATE TABLE recipes (name TEXT)", "a SQLite database of another program (tables: recipes)"),
    ("CREATE TABLE conversations (id TEXT, body TEXT)", "another layout (no column state"),
    ("PRAGMA user_version = 99", "written by a newer dialog-agent (store schema 99"),
])
def test_a_database_with_another_schema_is_one_line(tmp_path, setup, message):
    import sqlite3

    path = tmp_path / "other.db"
    with sqlite3.connect(str(path)) as db:
        db.execute(setup)
    with pytest.raises(StoreError, match="^" + str(path).replace(".", "[.]")) as caught:
        ConversationStore(path)
    assert message in str(caught.value) and "\n" not in str(caught.value)


def test_a_schema_1_store_is_upgraded_and_keeps_its_conversations(tmp_path):
    import sqlite3

    path = tmp_path / "old.db"
    data = json.dumps(ConversationState(id="old").to_dict())
    with sqlite3.connect(str(path)) as db:
        db.execute("CREATE TABLE conversations (id TEXT PRIMARY KEY, state TEXT NOT NULL, "
                   "original_query TEXT, updated_at REAL NOT NULL, data TEXT NOT NULL)")
        db.execute("INSERT INTO conversations VALUES ('old', 'idle', NULL, 1.0, ?)", (data,))
    store = ConversationStore(path)
    conversation = store.load("old")
    conversation.original_query = "again"
    store.save(conversation)
    assert ConversationStore(path).load("old").original_query == "again"


@pytest.mark.parametrize("data", ["{broken", "[]", '{"id": "b", "turns": [{"kind": 1}]}', "7"])
def test_a_stored_conversation_with_broken_json_is_one_line(backend, data):
    backend.open().save(ConversationState(id="b"))
    backend.set_data("b", data)
    store = backend.open()
    with pytest.raises(StoreError, match="conversation 'b' cannot be read") as caught:
        store.load("b")
    assert caught.value.kind == "unreadable"
    assert [item.id for item in store.list()] == ["b"]  # listing still works
