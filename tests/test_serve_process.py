"""The service as a real uvicorn process on 127.0.0.1: a robot's client against it, a clean
SIGTERM stop, a SIGKILL mid-load (no acknowledged turn lost), and two servers sharing one
PostgreSQL store (a throwaway cluster; skipped without PostgreSQL binaries)."""
from __future__ import annotations

import os
import threading
import time

import pytest
from serve_support import fake_server

from dialog_agent.client import DialogClient, DialogClientError
from dialog_agent.dialog.state import USER_SAID
from dialog_agent.dialog.store import ConversationStore


def _user_texts(conv) -> list[str]:
    return [e.data["text"] for e in conv.events if e.kind == USER_SAID]


def test_a_robot_client_against_a_real_server_then_a_clean_stop(tmp_path):
    store = tmp_path / "served.db"
    server = fake_server(str(store))
    with server:
        with DialogClient(server.url, timeout_s=10) as client:
            cid = client.start(scene="kitchen_table")
            events: list[dict] = []
            stream = client.events(cid)  # subscribed when it returns
            listening = threading.Thread(
                target=lambda: events.extend(_until_api_call(stream)), daemon=True)
            listening.start()
            assert client.say(cid, "bring me that")["kind"] == "question"
            answer = client.perceive(cid, pointed=[4])
            assert answer["reply"]["call"]["grounded"]["id"] == 4
            listening.join(10)
            stream.close()
            assert [e["kind"] for e in events if e["kind"] in ("user_said", "api_call")] == [
                "user_said", "api_call"]
            with pytest.raises(DialogClientError) as missing:
                client.say("nobody", "hi")
            assert missing.value.status == 404
            with pytest.raises(DialogClientError) as refused:
                client.events("nobody")
            assert refused.value.status == 403
        assert server.stop() == 0
    assert "fake server stopped" in server.output
    with ConversationStore(store, create=False) as saved:
        assert _user_texts(saved.load(cid)) == ["bring me that"]


def _until_api_call(events):
    for event in events:
        yield event
        if event["kind"] == "api_call":
            return


def _load(url: str, cid: str, acknowledged: list[str], stop: threading.Event) -> None:
    with DialogClient(url, timeout_s=10) as client:
        i = 0
        while not stop.is_set():
            text = f"bring me that cup number {i}"
            try:
                client.say(cid, text)
            except DialogClientError:
                return  # the server is gone
            acknowledged.append(text)
            i += 1


def test_sigkill_mid_load_loses_no_acknowledged_turn(tmp_path):
    store = str(tmp_path / "killed.db")
    acknowledged: dict[str, list[str]] = {}
    with fake_server(store, "--slow-ms", "15") as server:
        with DialogClient(server.url, timeout_s=10) as client:
            cids = [client.start(scene="two_cups") for _ in range(4)]
        stop = threading.Event()
        threads = []
        for cid in cids:
            acknowledged[cid] = []
            threads.append(threading.Thread(target=_load, args=(server.url, cid, acknowledged[cid], stop)))
        for thread in threads:
            thread.start()
        time.sleep(1.5)
        server.kill()  # SIGKILL, mid-turn
        stop.set()
        for thread in threads:
            thread.join(15)
    assert sum(map(len, acknowledged.values())) > 10
    with fake_server(store) as restarted:
        with DialogClient(restarted.url, timeout_s=10) as client:
            for cid, said in acknowledged.items():
                stored = [t["text"] for t in client.conversation(cid)["turns"]]
                conv_texts = _stored_user_texts(store, cid)
                assert conv_texts[:len(said)] == said  # every answered turn, in order
                assert len(conv_texts) - len(said) <= 1  # at most the one in flight
                assert len(stored) == len(conv_texts)
                assert client.say(cid, "the red one")["state"]  # it goes on
        assert restarted.stop() == 0


def _stored_user_texts(store: str, cid: str) -> list[str]:
    with ConversationStore(store, create=False) as opened:
        return _user_texts(opened.load(cid))


def test_two_servers_on_one_postgresql_never_lose_or_interleave_turns(postgres_url):
    url = postgres_url  # a throwaway cluster (tests/conftest.py); skipped without PostgreSQL
    with fake_server(url, "--slow-ms", "5") as first, fake_server(url, "--slow-ms", "5") as second:
        with DialogClient(first.url, timeout_s=30) as client:
            cid = client.start(scene="kitchen_table")
        said: list[list[str]] = [[], []]

        def write(url: str, mine: list[str], tag: str) -> None:
            with DialogClient(url, timeout_s=30) as client:
                for i in range(10):
                    text = f"bring me that cup {tag} {i}"
                    for attempt in range(20):  # 409 says "retry": the other server won the row
                        try:
                            client.say(cid, text)
                            break
                        except DialogClientError as error:
                            if error.status != 409 or attempt == 19:
                                raise
                            time.sleep(0.05)
                    mine.append(text)

        threads = [threading.Thread(target=write, args=(first.url, said[0], "a")),
                   threading.Thread(target=write, args=(second.url, said[1], "b"))]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join(60)
        with DialogClient(second.url, timeout_s=30) as client:
            shown = client.conversation(cid)
        assert first.stop() == 0 and second.stop() == 0
    lines = [line for line in shown["transcript"] if line.startswith(("you>", "robot>"))]
    users = [line[5:] for line in lines if line.startswith("you>")]
    assert sorted(users) == sorted(said[0] + said[1])  # none lost, none twice
    assert [u for u in users if " a " in u] == said[0]  # each server's turns in its order
    assert [u for u in users if " b " in u] == said[1]
    assert all(lines[i].startswith("you>") and lines[i + 1].startswith("robot>")
               for i in range(0, len(lines), 2))  # never two turns interleaved
    assert len(shown["turns"]) == 20


def test_sigterm_finishes_and_saves_the_turn_in_flight(tmp_path):
    store = str(tmp_path / "graceful.db")
    answers: list[dict] = []
    with fake_server(store, "--slow-ms", "800") as server:
        with DialogClient(server.url, timeout_s=10) as client:
            cid = client.start(scene="two_cups")
            asking = threading.Thread(target=lambda: answers.append(client.say(cid, "bring me that")))
            asking.start()
            time.sleep(0.3)  # the turn is in the (slow) NLU now
            assert server.stop() == 0
            asking.join(10)
    assert answers and answers[0]["kind"] == "question"
    assert _stored_user_texts(store, cid) == ["bring me that"]


def test_the_serve_command_on_the_embedded_model(tmp_path):
    import sys

    from dialog_agent.serve.process import ServerProcess

    command = [sys.executable, "-m", "cli.main", "serve", "--port", "0", "--store",
               str(tmp_path / "cli.db")]
    with ServerProcess(command, env={"OMP_NUM_THREADS": "1"}) as server:
        with DialogClient(server.url, timeout_s=30) as client:
            cid = client.start(scene="two_cups")
            assert client.say(cid, "get me that")["text"] == "Which cup do you mean?"
        assert server.stop() == 0
    assert "  model: embedded minilm model" in server.output
    assert "dialog-agent serve: stopped" in server.output
