"""Store rows and pages as they are read back: a bad row is named by its id while the
others are still read, a damaged file is reported (never exported as an empty success), a
rescue file is complete or absent, and the reading tools read without write access."""
from __future__ import annotations

import json
import os
import sqlite3
import stat

import pytest

from cli.main import main
from dialog_agent.chat.saving import SaveGuard
from dialog_agent.dialog.state import ConversationState
from dialog_agent.dialog.store import ConversationStore, StoreError


def _store(path, ids=("a", "b", "c")):
    with ConversationStore(path) as store:
        for cid in ids:
            store.save(ConversationState(id=cid, original_query=f"query {cid} " + "x" * 2000))
    return path


def _set(path, cid, column, value):
    with sqlite3.connect(str(path)) as db:
        db.execute(f"UPDATE conversations SET {column} = ? WHERE id = ?", (value, cid))
    db.close()


@pytest.mark.parametrize("column, value", [("updated_at", "yesterday"), ("version", "two"),
                                           ("version", -3), ("state", "dancing")])
def test_a_row_with_text_in_a_number_column_is_named_and_the_others_listed(tmp_path, capsys, column, value):
    path = _store(tmp_path / "s.db")
    _set(path, "b", column, value)
    assert main(["conversations", "list", "--store", str(path)]) == 1
    out, err = capsys.readouterr()
    assert [line.split("\t")[0] for line in out.splitlines()] == ["c", "a"]
    assert "conversation 'b' cannot be read" in err and column in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


def test_an_export_keeps_the_readable_rows_names_the_bad_one_and_fails(tmp_path, capsys):
    path = _store(tmp_path / "s.db")
    _set(path, "a", "updated_at", "soon")
    out = tmp_path / "all.json"
    assert main(["conversations", "export", "--store", str(path), "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert sorted(c["id"] for c in json.loads(out.read_text())["conversations"]) == ["b", "c"]
    assert "conversation 'a' cannot be read (updated_at is 'soon'" in err


def test_resuming_a_row_with_a_text_version_is_one_line_naming_it(tmp_path):
    path = _store(tmp_path / "s.db")
    _set(path, "b", "version", "v2")
    with pytest.raises(StoreError, match=r"conversation 'b' cannot be read \(version is 'v2'") as caught:
        SaveGuard(ConversationStore(path)).load("b")  # what `chat --conversation b` does first
    assert caught.value.kind == "unreadable"
    assert ConversationStore(path).load("a").id == "a"


def _damage_table_root(path, number=2, leaf=b"\x0d"):
    """Page 2 (the table's root) becomes an empty leaf: the rows vanish from a plain scan
    (page 3, the id index, an empty index leaf `\x0a`: a look-up by id finds nothing)."""
    page = sqlite3.connect(str(path)).execute("PRAGMA page_size").fetchone()[0]
    with open(path, "r+b") as handle:
        handle.seek(page * (number - 1))
        handle.write(leaf + bytes(page - 1))


def test_a_damaged_page_is_reported_never_exported_as_an_empty_list(tmp_path, capsys):
    path = _damage_table_root(_store(tmp_path / "s.db")) or tmp_path / "s.db"
    for command in (["export"], ["export", "--out", str(tmp_path / "x.json")], ["list"]):
        code = main(["conversations", *command, "--store", str(path)])
        out, err = capsys.readouterr()
        assert code != 0 and "the store is damaged" in err and '"conversations"' not in out, command
    assert not (tmp_path / "x.json").exists()


def test_resuming_from_a_damaged_store_says_damaged_not_created_by_another_chat(tmp_path):
    path = _damage_table_root(_store(tmp_path / "s.db"), 3, b"\x0a") or tmp_path / "s.db"
    with pytest.raises(StoreError, match="the store is damaged") as caught:
        ConversationStore(path).load("b")
    assert caught.value.kind == "broken"


def test_a_rescue_file_is_complete_or_absent_when_the_disk_is_full(tmp_path, monkeypatch):
    folder, temp = tmp_path / "store", tmp_path / "temp"
    folder.mkdir(), temp.mkdir()
    monkeypatch.setattr("tempfile.tempdir", str(temp))
    guard = SaveGuard(ConversationStore(folder / "s.db"))
    conversation = ConversationState(id="r", original_query="open the fridge")
    guard._unsaved["r"] = conversation  # as after a save that failed
    real_fsync, calls = os.fsync, []

    def full_disk_once(fd):
        calls.append(fd)
        if len(calls) == 1:
            raise OSError(28, "No space left on device")
        real_fsync(fd)

    monkeypatch.setattr(os, "fsync", full_disk_once)
    [rescued] = guard.rescue()
    assert sorted(p.name for p in folder.iterdir() if "unsaved" in p.name or p.suffix == ".tmp") == []
    assert rescued.path is not None and rescued.path.parent == temp
    assert json.loads(rescued.path.read_text())["original_query"] == "open the fridge"
    assert [p.name for p in temp.iterdir()] == [rescued.path.name]


def _schema_1_store(path):
    data = json.dumps(ConversationState(id="old").to_dict())
    with sqlite3.connect(str(path)) as db:
        db.execute("CREATE TABLE conversations (id TEXT PRIMARY KEY, state TEXT NOT NULL, "
                   "original_query TEXT, updated_at REAL NOT NULL, data TEXT NOT NULL)")
        db.execute("INSERT INTO conversations VALUES ('old', 'idle', 'hi', 1.0, ?)", (data,))
    db.close()
    return path


def test_the_reading_tools_never_write_to_the_store(tmp_path, capsys):
    path = _schema_1_store(tmp_path / "old.db")
    before = path.read_bytes()
    assert main(["conversations", "list", "--store", str(path)]) == 0
    assert main(["conversations", "export", "--store", str(path)]) == 0
    assert "old\tidle\t0 turns" in capsys.readouterr().out
    assert path.read_bytes() == before  # not upgraded to schema 2 by a reader
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.db"]


@pytest.mark.skipif(hasattr(os, "geteuid") and os.geteuid() == 0, reason="root may write anywhere")
def test_a_store_in_a_folder_without_write_access_is_listed(tmp_path, capsys):
    folder = tmp_path / "ro"
    folder.mkdir()
    _store(folder / "s.db")
    folder.chmod(stat.S_IRUSR | stat.S_IXUSR)
    try:
        assert main(["conversations", "list", "--store", str(folder / "s.db")]) == 0
        assert [line.split("\t")[0] for line in capsys.readouterr().out.splitlines()] == ["c", "b", "a"]
    finally:
        folder.chmod(stat.S_IRWXU)


def test_bytes_that_are_not_utf8_in_a_row_are_named_and_the_others_listed(tmp_path, capsys):
    path = _store(tmp_path / "s.db")
    with sqlite3.connect(str(path)) as db:
        db.execute("UPDATE conversations SET original_query = CAST(x'6869ff' AS TEXT), "
                   "data = CAST(x'7b91' AS TEXT) WHERE id = 'a'")
    db.close()
    assert main(["conversations", "list", "--store", str(path)]) == 1
    out, err = capsys.readouterr()
    assert [line.split("\t")[0] for line in out.splitlines()] == ["c", "b"]
    assert "conversation 'a' cannot be read (original_query holds bytes that are not UTF-8" in err
    with pytest.raises(StoreError, match="'a' cannot be read .its data holds bytes that are not UTF-8"):
        ConversationStore(path).load("a")
