"""The recognizer hears the words of the domain it serves: the workbench's language model
(built from the generator writing for the workbench) and its objects' names, through
`transcribe --domain`, `chat --domain X --audio` and serve's audio endpoint."""
from __future__ import annotations

import pytest
from dialog_fakes import FakeNLU
from fastapi.testclient import TestClient
from rich.console import Console
from speech_support import recognizer, small_model, spoken, write_spoken

from dialog_agent.domains import load_domain
from dialog_agent.speech import asr as asr_module
from dialog_agent.speech.audio import encode_wav
from dialog_agent.speech.domain_lm import read_cmu
from dialog_agent.speech.scene_slot import PLURAL_SLOT, SLOT, scene_names, slot_line

REQUEST = "put the pliers in the toolbox"  # "pliers" and "toolbox": workbench words only


@pytest.fixture
def small_models(monkeypatch):
    """Recognizers made without a model get the tests' small models of their domain; the
    list holds the names of the domains whose models were asked for."""
    asked: list[str] = []

    def models(announce=None, domain=None):
        asked.append(load_domain(domain).name)
        return small_model(domain), small_model(domain, answers=True)

    monkeypatch.setattr(asr_module, "domain_models", models)
    return asked


@pytest.fixture(scope="module")
def workbench_asr():
    return recognizer("workbench")


def test_the_workbench_model_is_its_own_and_knows_its_words():
    kitchen, workbench = small_model(), small_model("workbench")
    assert kitchen.directory != workbench.directory  # cached side by side
    words = read_cmu(workbench.dictionary)
    assert {"pliers", "toolbox", "screwdriver", "recharge"} <= set(words)
    assert "toolbox" not in read_cmu(kitchen.dictionary)


def test_a_workbench_request_is_heard_with_the_workbench_domain(workbench_asr):
    assert workbench_asr.transcribe(spoken(REQUEST)).text == REQUEST
    workbench_asr.add_labels(["drill", "battery"])
    assert workbench_asr.transcribe(spoken("charge the drill")).text == "charge the drill"


def test_the_scene_slot_names_the_workbench_synonyms():
    workbench = load_domain("workbench")
    names = scene_names(["cable"], workbench)
    assert names[SLOT][0] == "cable" and {"wire", "cord"} <= set(names[SLOT])
    assert {"cables", "wires"} <= set(names[PLURAL_SLOT])
    assert slot_line("hand me the spanner", workbench) == f"hand me the {SLOT}"
    assert slot_line("hand me the spanner") is None  # no kitchen object


def test_transcribe_takes_the_domain(tmp_path, small_models, capsys):
    from cli.main import main

    wav = write_spoken(tmp_path / "request.wav", REQUEST)
    assert main(["transcribe", str(wav), "--domain", "workbench"]) == 0
    assert capsys.readouterr().out.splitlines() == [REQUEST] and small_models == ["workbench"]
    assert main(["transcribe", str(wav), "--domain", "no-such-robot"]) == 2
    err = capsys.readouterr().err.strip()
    assert "--domain" in err and "no-such-robot" in err and "\n" not in err


def test_chat_hears_with_the_domain_it_serves(tmp_path, small_models):
    from dialog_agent.chat.options import ChatOptions
    from dialog_agent.chat.session import ChatSession
    from dialog_agent.chat.speech_io import speech_front
    from dialog_agent.clarifiers import make_clarifier
    from dialog_agent.scenes import demo_scene_path

    workbench = load_domain("workbench")
    nlu = FakeNLU()
    nlu.domain = workbench
    session = ChatSession(Console(record=True, width=120, color_system=None),
                          demo_scene_path("drill_and_screwdrivers", workbench), nlu,
                          make_clarifier("attribute", domain=workbench))
    files = (str(write_spoken(tmp_path / "1.wav", "charge the drill")),)
    read = speech_front(session, ChatOptions(audio=files))
    assert read() == "charge the drill" and small_models == ["workbench"]


def test_serve_hears_with_the_served_domain(tmp_path, small_models):
    from dialog_fakes import WordClarifier

    from dialog_agent.dialog.store import ConversationStore
    from dialog_agent.serve.app import create_app
    from dialog_agent.serve.batching import BatchingNLU
    from dialog_agent.serve.factory import manager_factory
    from dialog_agent.serve.settings import ServeSettings

    workbench = load_domain("workbench")
    with ConversationStore(tmp_path / "serve.db") as store:
        make = manager_factory(BatchingNLU(FakeNLU()), WordClarifier(), store)
        app = create_app(make, store, ServeSettings(domain=workbench))  # its own recognizer
        with TestClient(app, raise_server_exceptions=False) as client:
            made = client.post("/conversations", json={"scene": "drill_and_screwdrivers", "id": "w1"})
            assert made.status_code == 201, made.text
            reply = client.post("/conversations/w1/audio", content=encode_wav(spoken("charge the drill")),
                                headers={"Content-Type": "audio/wav"})
            assert reply.status_code == 200, reply.text
            assert reply.json()["heard"] == "charge the drill" and small_models == ["workbench"]
