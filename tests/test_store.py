"""Conversations saved to SQLite: reload in a new manager and continue; list; JSON export."""
import json

import pytest

from dialog_agent.manager import DialogManager, DialogState
from dialog_agent.perception.timeline import TimelineProvider
from dialog_agent.state import ConversationState
from dialog_agent.store import ConversationStore, StoreError
from dialog_fakes import FakeClock, FakeNLU, WordClarifier, entry

OBJECTS = (entry(1, "cup", "red", x=0), entry(2, "cup", "green", x=100))


def manager_with(store, clock=None):
    provider = TimelineProvider(OBJECTS, [(0.0, [1, 2])])
    return DialogManager(FakeNLU(), WordClarifier(), provider, clock=clock or FakeClock(10.0),
                         store=store)


def test_save_reload_and_continue_in_a_new_manager(tmp_path):
    path = tmp_path / "conversations.db"
    first = manager_with(ConversationStore(path))
    cid = first.start("kitchen-1")
    assert first.say(cid, "bring me that cup").kind == "question"

    # A new process: new store object, new manager, same file.
    second = manager_with(ConversationStore(path))
    assert second.start("kitchen-1") == "kitchen-1"
    resumed = second.state("kitchen-1")
    assert resumed.state is DialogState.AWAITING_CLARIFICATION
    assert resumed.original_query == "bring me that cup"
    assert [e.id for e in resumed.cache.entries] == [1, 2]
    turn = second.say("kitchen-1", "the green one")
    assert (turn.kind, turn.text, turn.grounded.id) == ("api_call", "carry #cup", 2)
    assert second.say("kitchen-1", "open the fridge").text == "open fridge"

    # The saved copy includes the continuation.
    third = ConversationStore(path).load("kitchen-1")
    assert [t.text for t in third.turns][-2:] == ["carry #cup", "open fridge"]
    assert third.state is DialogState.RESOLVED


def test_list_delete_and_unknown_ids(tmp_path):
    store = ConversationStore(tmp_path / "c.db")
    manager = manager_with(store)
    a, b = manager.start("a"), manager.start("b")
    manager.say(b, "wash that cup")
    listed = {item.id: item for item in store.list()}
    assert set(listed) == {"a", "b"}
    assert listed["b"].state == "awaiting_clarification"
    assert listed["b"].original_query == "wash that cup"
    assert "a" in store and "zzz" not in store
    assert store.load("zzz") is None
    assert store.delete("a") and not store.delete("a")
    assert [item.id for item in store.list()] == ["b"]


def test_json_export_matches_the_state_and_is_valid_json(tmp_path):
    store = ConversationStore(tmp_path / "c.db")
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


def test_a_narrowed_cache_survives_the_reload(tmp_path):
    """Mid-clarification, the clarifier's narrowing is part of the saved state."""
    objects = OBJECTS + (entry(3, "apple", "red", x=200),)

    def manager(store):
        provider = TimelineProvider(objects, [(0.0, [1, 2, 3])])
        return DialogManager(FakeNLU(), WordClarifier(), provider, clock=FakeClock(), store=store)

    path = tmp_path / "c.db"
    first = manager(ConversationStore(path))
    cid = first.start("n")
    first.say(cid, "bring me that")  # cup, cup, apple -> point or describe
    assert first.say(cid, "the red one").kind == "question"  # red cup + red apple left
    second = manager(ConversationStore(path))
    second.start("n")
    assert [e.id for e in second.state("n").cache.entries] == [1, 3]
    turn = second.say("n", "the cup")  # only the red cup is a cup among [1, 3]
    assert (turn.kind, turn.grounded.id) == ("api_call", 1)


def test_command_line_lists_and_exports(tmp_path, capsys):
    from dialog_agent.store import main

    path = tmp_path / "c.db"
    manager = manager_with(ConversationStore(path))
    manager.start("k1")
    manager.say("k1", "wash that cup")
    assert main([str(path)]) == 0
    listed = capsys.readouterr().out
    assert listed.startswith("k1\tawaiting_clarification\t") and "wash that cup" in listed
    assert main([str(path), "--export", "k1", "--out", str(tmp_path / "k1.json")]) == 0
    assert json.loads((tmp_path / "k1.json").read_text())["original_query"] == "wash that cup"
    assert main([str(path), "--export", "zz"]) == 2
    assert "no conversation 'zz'" in capsys.readouterr().err
    assert main([str(tmp_path / "none.db")]) == 2
    assert "no such store file" in capsys.readouterr().err
