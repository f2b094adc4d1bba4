"""A message as a recording: `POST /conversations/{id}/audio` with a WAV spoken by espeak-ng
in the test, heard by the recognizer and answered like the typed message; nothing heard,
bad recordings and the shared recognizer's loading and locking."""
from __future__ import annotations

import threading
import time

import numpy as np
import pytest
from dialog_fakes import FakeNLU, WordClarifier
from fastapi.testclient import TestClient
from speech_support import recognizer, spoken

import prompts

from dialog_agent.client import DialogClient, DialogClientError
from dialog_agent.serve.app import create_app
from dialog_agent.serve.batching import BatchingNLU
from dialog_agent.serve.factory import manager_factory
from dialog_agent.serve.settings import ServeSettings
from dialog_agent.dialog.store import ConversationStore
from dialog_agent.serve.listening import SharedRecognizer
from dialog_agent.speech.audio import RATE, Audio, encode_wav
from dialog_agent.speech.errors import SpeechUnavailable
from dialog_agent.stories.runner import FakeClock

WAV = {"Content-Type": "audio/wav"}


@pytest.fixture(scope="module")
def shared():
    return SharedRecognizer(recognizer)  # the tests' small domain model, made once


@pytest.fixture
def store(tmp_path):
    with ConversationStore(tmp_path / "serve.db") as opened:
        yield opened


@pytest.fixture
def nlu():
    return FakeNLU()


@pytest.fixture
def client(store, nlu, shared):
    app = _audio_app(store, nlu, shared)
    with TestClient(app, raise_server_exceptions=False) as test_client:
        yield test_client


def _audio_app(store, nlu, recognizer, **settings):
    make = manager_factory(BatchingNLU(nlu), WordClarifier(), store, clock=FakeClock(1000.0))
    return create_app(make, store, ServeSettings(**settings), recognizer=recognizer)


def _wav(text: str) -> bytes:
    return encode_wav(spoken(text))


def _json(response, status=200):
    assert "Traceback" not in response.text
    assert response.status_code == status, response.text
    return response.json()


def test_a_spoken_clarification_dialog_is_heard_and_answered(client, nlu):
    _json(client.post("/conversations", json={"scene": "kitchen_table", "id": "r1"}), 201)
    question = _json(client.post("/conversations/r1/audio", content=_wav("bring me that"),
                                 headers=WAV))
    assert question["heard"] == "bring me that"
    assert question["kind"] == "question" and question["state"] == "awaiting_clarification"
    assert question["text"] == "Which cup do you mean?"
    call = _json(client.post("/conversations/r1/audio", content=_wav("the green one"),
                             headers={"Content-Type": "audio/x-wav"}))
    assert call["heard"].startswith("the green one")  # eSpeak's voice may add a word after it
    assert call["kind"] == "api_call" and call["call"]["grounded"]["id"] == 4
    assert [source.split("|")[-1].strip() for source in nlu.calls][:1] == ["bring me that"]
    shown = _json(client.get("/conversations/r1"))
    assert "you> bring me that" in shown["transcript"]


def test_nothing_heard_is_not_caught_and_never_reaches_the_nlu(client, nlu):
    _json(client.post("/conversations", json={"scene": "kitchen_table", "id": "r2"}), 201)
    _json(client.post("/conversations/r2/messages", json={"text": "bring me that"}))
    calls, turns = len(nlu.calls), len(_json(client.get("/conversations/r2"))["turns"])
    silence = encode_wav(Audio(np.zeros(RATE, np.float32), RATE))
    reply = _json(client.post("/conversations/r2/audio", content=silence, headers=WAV))
    assert reply == {"kind": "not_caught", "text": "Sorry, I did not catch that.",
                     "state": "awaiting_clarification", "call": None, "candidate": None,
                     "calls": [], "note": None, "heard": "", "confidence": 1.0}
    assert len(nlu.calls) == calls
    assert len(_json(client.get("/conversations/r2"))["turns"]) == turns


class AnsweringRecognizer:
    """Hears 'the green one'; records whether it was asked to hear an answer."""

    calls: list = []

    def add_labels(self, labels):
        return []

    def transcribe(self, audio, answering=False):
        from dialog_agent.serve.listening import Hearing

        type(self).calls.append(answering)
        return Hearing("the green one")


def test_a_recording_is_heard_as_an_answer_while_a_question_is_open(store, nlu):
    AnsweringRecognizer.calls = []
    app = _audio_app(store, nlu, SharedRecognizer(AnsweringRecognizer))
    with TestClient(app) as client:
        for cid in ("q1", "q2"):
            _json(client.post("/conversations", json={"scene": "kitchen_table", "id": cid}), 201)
        _json(client.post("/conversations/q1/messages", json={"text": "bring me that"}))  # asks
        _json(client.post("/conversations/q1/audio", content=_wav("the green one"), headers=WAV))
        _json(client.post("/conversations/q2/audio", content=_wav("the green one"), headers=WAV))
    assert AnsweringRecognizer.calls == [True, False]


class FixedHearing:
    """Hears every recording as the same words, with the same confidence."""

    def __init__(self, text: str, confidence: float, unsure: bool) -> None:
        self.text, self.confidence, self.unsure = text, confidence, unsure

    def add_labels(self, labels):
        return []

    def transcribe(self, audio, answering=False):
        from dialog_agent.serve.listening import Hearing

        return Hearing(self.text, self.confidence, self.unsure)


def test_words_heard_unsure_are_asked_again_and_never_reach_the_nlu(store, nlu):
    app = _audio_app(store, nlu, SharedRecognizer(lambda: FixedHearing("bring me the cup", 0.04, True)))
    with TestClient(app) as client:
        _json(client.post("/conversations", json={"scene": "kitchen_table", "id": "r5"}), 201)
        reply = _json(client.post("/conversations/r5/audio", content=_wav("bring me that"), headers=WAV))
        assert reply["kind"] == "not_sure" and reply["heard"] == "bring me the cup"
        assert reply["confidence"] == 0.04 and reply["text"] == prompts.sentence("speech", "unsure")
        assert reply["state"] == "idle" and not nlu.calls
        assert _json(client.get("/conversations/r5"))["turns"] == []


def test_small_talk_heard_unsure_is_answered_not_asked_again(store, nlu):
    """Small talk changes nothing, so the gate lets it through (speech/gate.py)."""
    app = _audio_app(store, nlu, SharedRecognizer(lambda: FixedHearing("thank you", 0.03, True)))
    with TestClient(app) as client:
        _json(client.post("/conversations", json={"scene": "kitchen_table", "id": "r6"}), 201)
        reply = _json(client.post("/conversations/r6/audio", content=_wav("thank you"), headers=WAV))
        assert reply["kind"] != "not_sure" and reply["heard"] == "thank you"
        assert reply["text"] == prompts.load("dialog")["social"]["thanks"] and reply["confidence"] == 0.03
        assert not nlu.calls


def _error(response, status, *words):
    assert "Traceback" not in response.text and 'File "' not in response.text
    assert response.status_code == status, response.text
    message = response.json()["error"]
    assert "\n" not in message and all(word in message for word in words), message
    return message


def test_bad_recordings_are_one_line_errors(store, nlu, shared):
    app = _audio_app(store, nlu, shared, max_audio_bytes=200_000)
    with TestClient(app, raise_server_exceptions=False) as client:
        _json(client.post("/conversations", json={"id": "r3"}), 201)
        _error(client.post("/conversations/r3/audio", content=b"RIFF1234WAVEjunk", headers=WAV),
               422, "body", "broken WAV")
        _error(client.post("/conversations/r3/audio", content=b"hello", headers=WAV),
               422, "not a WAV file")
        _error(client.post("/conversations/r3/audio", content=_wav("hello"),
                           headers={"Content-Type": "application/json"}), 415, "audio/wav")
        _error(client.post("/conversations/r3/audio", content=b"x" * 200_001, headers=WAV),
               413, "200000 bytes")
        long = encode_wav(Audio(np.zeros(31 * 2000, np.float32), 2000))  # 124 kB
        _error(client.post("/conversations/r3/audio", content=long, headers=WAV), 422, "31.0 s")
        _error(client.post("/conversations/nobody/audio", content=_wav("hello"), headers=WAV),
               404, "nobody")
        # a JSON body keeps its own (smaller) limit
        _error(client.post("/conversations/r3/messages", content=b"x" * 70_000,
                           headers={"Content-Type": "application/json"}), 413, "65536 bytes")
    assert nlu.calls == []


class _CountingRecognizer:
    """Records the labels it is taught and fails when two threads decode at once."""

    made = 0

    def __init__(self) -> None:
        type(self).made += 1
        self.labels: list[str] = []
        self.inside = 0

    def add_labels(self, labels):
        self.labels += list(labels)
        return []

    def transcribe(self, audio, answering=False):
        self.inside += 1
        assert self.inside == 1, "two decodes at once"
        time.sleep(0.05)
        self.inside -= 1
        return type("T", (), {"text": "bring me that"})()


def test_recognizer_is_loaded_once_lazily_taught_the_labels_and_serialised(store, nlu):
    _CountingRecognizer.made = 0
    made: list[_CountingRecognizer] = []

    def make():
        made.append(_CountingRecognizer())
        return made[-1]

    app = _audio_app(store, nlu, SharedRecognizer(make))
    with TestClient(app, raise_server_exceptions=False) as client:
        for cid in ("a", "b", "c"):
            _json(client.post("/conversations", json={"id": cid}), 201)
        assert made == []  # nothing loaded before the first recording
        _json(client.post("/conversations/a/perception", json={"objects": [
            {"id": 1, "label": "zxq lamp", "box": [0, 0, 10, 10]}]}))
        wav = _wav("bring me that")
        errors: list[BaseException] = []

        def post(cid: str) -> None:
            try:
                assert client.post(f"/conversations/{cid}/audio", content=wav,
                                   headers=WAV).json()["heard"] == "bring me that"
            except BaseException as error:  # noqa: BLE001 (reported below)
                errors.append(error)

        threads = [threading.Thread(target=post, args=(cid,)) for cid in ("a", "b", "c")]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join(30)
    assert errors == [] and _CountingRecognizer.made == 1
    assert "zxq lamp" in made[0].labels


def test_no_recognizer_is_503_in_one_line(store, nlu):
    def missing():
        raise SpeechUnavailable("pocketsphinx is not installed (pip install pocketsphinx)")

    app = _audio_app(store, nlu, SharedRecognizer(missing))
    with TestClient(app, raise_server_exceptions=False) as client:
        _json(client.post("/conversations", json={"id": "r4"}), 201)
        _error(client.post("/conversations/r4/audio", content=_wav("hello"), headers=WAV),
               503, "pocketsphinx is not installed")


def test_python_client_says_audio(client):
    with DialogClient("http://testserver") as robot:
        robot._http = client  # the TestClient is an httpx.Client on the app
        cid = robot.start(scene="kitchen_table", conversation_id="r5")
        reply = robot.say_audio(cid, _wav("bring me that"))
        assert reply["heard"] == "bring me that" and reply["kind"] == "question"
        with pytest.raises(DialogClientError) as bad:
            robot.say_audio(cid, b"not a wav")
        assert bad.value.status == 422 and "not a WAV file" in bad.value.message


def test_openapi_describes_the_wav_body(client):
    schema = _json(client.get("/openapi.json"))
    operation = schema["paths"]["/conversations/{cid}/audio"]["post"]
    assert "audio/wav" in operation["requestBody"]["content"]
    assert "heard" in schema["components"]["schemas"]["HeardOut"]["properties"]
