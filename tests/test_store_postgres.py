"""The PostgreSQL store beyond the shared contract (tests/test_store.py runs that on both
stores): processes writing one conversation at once, row locks, lost connections, schemas
of other programs, and the one-line errors of `--store` values."""
from __future__ import annotations

import multiprocessing
import socket

import psycopg
import pytest

from dialog_agent.dialog.state import ConversationState
from dialog_agent.dialog.store import StoreError
from dialog_agent.dialog.store_postgres import PostgresConversationStore, display_url
from dialog_agent.dialog.stores import open_store
from pg_writers import CID, lockstep_writer, retrying_writer


def _run_writers(target, url, count, *args):
    context = multiprocessing.get_context("spawn")
    sync = context.Barrier(2)
    results = context.Queue()
    writers = [context.Process(target=target, args=(url, name, count, sync, results))
               for name in ("a", "b")]
    for writer in writers:
        writer.start()
    got = [results.get(timeout=60) for _ in writers]
    for writer in writers:
        writer.join(timeout=30)
        assert writer.exitcode == 0
    return {item[0]: item[1:] for item in got}


def test_two_processes_saving_one_version_at_once_one_is_refused(postgres_url):
    PostgresConversationStore(postgres_url).save(ConversationState(id=CID))
    rounds = 12
    got = _run_writers(lockstep_writer, postgres_url, rounds)
    saved = sorted(got["a"][0] + got["b"][0])
    refused = sorted(got["a"][1] + got["b"][1])
    assert [index for index, _ in saved] == list(range(rounds))  # one winner each round
    assert [index for index, *_ in refused] == list(range(rounds))  # and one stale writer
    assert all(is_conflict for _, is_conflict, _ in refused), refused
    assert all("changed by another chat" in message for *_, message in refused)
    stored = PostgresConversationStore(postgres_url).load(CID)
    assert [t.text for t in stored.turns] == [text for _, text in saved]  # none lost or mixed


def test_two_processes_appending_with_retries_lose_and_repeat_no_turn(postgres_url):
    PostgresConversationStore(postgres_url).save(ConversationState(id=CID))
    turns = 25
    _run_writers(retrying_writer, postgres_url, turns)
    texts = [t.text for t in PostgresConversationStore(postgres_url).load(CID).turns]
    assert len(texts) == 2 * turns
    for name in ("a", "b"):  # each writer's turns, all there, once each, in its order
        assert [t for t in texts if t.startswith(name)] == [f"{name}-{i}" for i in range(turns)]


def test_a_row_locked_by_another_connection_is_locked_then_saved(postgres_url):
    store = PostgresConversationStore(postgres_url, busy_timeout_s=0.05)
    store.save(ConversationState(id="x"))
    with psycopg.connect(postgres_url) as other:
        other.execute("SELECT 1 FROM conversations WHERE id = 'x' FOR UPDATE")
        with pytest.raises(StoreError, match="locked by another program") as caught:
            store.save(store.load("x"))
        assert caught.value.kind == "locked"
    store.save(store.load("x"))  # the lock is gone: saving works again
    assert store.list()[0].version == 2


def test_a_lost_connection_is_one_error_and_the_next_call_reconnects(postgres_url):
    store = PostgresConversationStore(postgres_url)
    store.save(ConversationState(id="x"))
    with psycopg.connect(postgres_url, autocommit=True) as admin:
        admin.execute("SELECT pg_terminate_backend(pid) FROM pg_stat_activity "
                      "WHERE application_name = 'dialog-agent'")
    with pytest.raises(StoreError, match="lost the connection|store error") as caught:
        store.load("x")
    assert caught.value.kind == "broken" and "\n" not in str(caught.value)
    conversation = store.load("x")  # connected again; the version it knew still holds
    store.save(conversation)
    assert store.list()[0].version == 2


def test_text_postgres_cannot_hold_is_kept_exactly_in_the_json(postgres_url):
    store = PostgresConversationStore(postgres_url)
    query = "wash\x00 that \ud800 cup"
    store.save(ConversationState(id="odd", original_query=query))
    assert PostgresConversationStore(postgres_url).load("odd").original_query == query
    assert store.list()[0].original_query == "wash\ufffd that ? cup"


@pytest.mark.parametrize("store_first, setup, message", [
    (False, "CREATE TABLE conversations (id TEXT, body TEXT)",
     "another layout (no column state"),
    (True, "UPDATE conversation_store_schema SET version = 99",
     "written by a newer dialog-agent (store schema 99"),
])
def test_a_database_with_another_schema_is_one_line(postgres_url, store_first, setup, message):
    if store_first:
        PostgresConversationStore(postgres_url).close()
    with psycopg.connect(postgres_url, autocommit=True) as db:
        db.execute(setup)
    with pytest.raises(StoreError) as caught:
        PostgresConversationStore(postgres_url)
    assert message in str(caught.value) and caught.value.kind == "foreign"
    assert str(caught.value).startswith(display_url(postgres_url) + ": ")


def test_reading_an_empty_database_creates_no_tables(postgres_url, capsys):
    from cli.main import main

    assert main(["conversations", "list", "--store", postgres_url]) == 2
    assert "no conversation store in this database" in capsys.readouterr().err
    with psycopg.connect(postgres_url) as db:
        assert db.execute("SELECT to_regclass('conversations')").fetchone()[0] is None
    PostgresConversationStore(postgres_url)  # a writer creates the schema on first use
    assert main(["conversations", "list", "--store", postgres_url]) == 0


def test_the_password_is_never_shown(postgres_url):
    url = postgres_url.replace("postgresql://postgres@", "postgresql://postgres:s3cret@")
    store = PostgresConversationStore(url)
    store.save(ConversationState(id="x"))
    with pytest.raises(StoreError) as caught:
        PostgresConversationStore(url).save(ConversationState(id="x"))
    assert "s3cret" not in str(caught.value) and "s3cret" not in str(store.path)
    assert str(caught.value).startswith("postgresql://postgres@127.0.0.1:")


def _closed_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@pytest.mark.parametrize("spec, message", [
    ("mysql://localhost/db", "unknown kind of store 'mysql'; give a SQLite file path or a "
                             "postgresql:// URL"),
    ("", "an empty store name"),
    ("postgresql://127.0.0.1:{port}/db", "cannot connect to the store"),
    ("postgresql://127.0.0.1:notaport/db", "postgresql://127.0.0.1:notaport/db: "),
    ("postgresql://u:s3cret@[bad/db", "cannot connect to the store"),
    ("postgresql://u@127.0.0.1:{port}/db?password=s3cret", "postgresql://u@127.0.0.1:"),
])
def test_a_bad_store_spec_is_a_one_line_error(spec, message):
    spec = spec.replace("{port}", str(_closed_port()))
    with pytest.raises(StoreError) as caught:
        open_store(spec)
    assert message in str(caught.value) and "\n" not in str(caught.value)
    assert "s3cret" not in str(caught.value)


def test_chat_and_conversations_refuse_an_unreachable_server_in_one_line(capsys):
    from cli.main import main

    url = f"postgresql://127.0.0.1:{_closed_port()}/db"
    assert main(["conversations", "show", "--store", url, "x"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "cannot connect to the store" in err
    assert "Traceback" not in err


def test_no_store_spec_is_an_in_memory_sqlite_store(tmp_path):
    store = open_store(None)
    store.save(ConversationState(id="m"))
    assert store.load("m").id == "m" and [item.id for item in store.list()] == ["m"]
    assert open_store(None).load("m") is None  # each one is its own, gone when closed
    file_store = open_store(str(tmp_path / "c.db"))
    assert file_store.path == tmp_path / "c.db"


def test_the_cluster_url_is_exported_to_child_processes(postgres_cluster):
    import os
    import subprocess
    import sys

    url = os.environ["DIALOG_AGENT_TEST_PG"]
    code = ("import os, psycopg; psycopg.connect(os.environ['DIALOG_AGENT_TEST_PG']).close();"
            "print('ok')")
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60).stdout.strip() == "ok"
    assert url.startswith("postgresql://") and url.endswith("/dialog_agent_test")


def test_without_postgresql_binaries_the_reason_is_given(tmp_path):
    from pg_cluster import find_binaries

    (tmp_path / "initdb").write_text("")  # initdb alone is not enough
    folder, reason = find_binaries(search=(str(tmp_path),), path=str(tmp_path / "none"))
    assert folder is None and "no PostgreSQL binaries (initdb, pg_ctl)" in reason
    (tmp_path / "pg_ctl").write_text("")
    assert find_binaries(search=(str(tmp_path),), path="")[0] == tmp_path
