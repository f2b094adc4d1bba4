"""Every endpoint of `dialog-agent serve` through FastAPI's test client, good and bad input."""
from __future__ import annotations

import pytest
from fastapi.testclient import TestClient
from serve_support import fake_app

from dialog_agent.stories.runner import FakeClock
from dialog_agent.dialog.store import ConversationStore
from dialog_agent.dialog.transcript import transcript


@pytest.fixture
def store(tmp_path):
    with ConversationStore(tmp_path / "serve.db") as opened:
        yield opened


@pytest.fixture
def clock():
    return FakeClock(1000.0)


@pytest.fixture
def client(store, clock):
    with TestClient(fake_app(store, clock=clock), raise_server_exceptions=False) as test_client:
        yield test_client


def _ok(response, status=200):
    assert "Traceback" not in response.text
    assert response.status_code == status, response.text
    return response.json() if response.content else None


def _error(response, status, *words):
    assert "Traceback" not in response.text and 'File "' not in response.text
    assert response.status_code == status, response.text
    message = response.json()["error"]
    assert "\n" not in message
    for word in words:
        assert word in message, message
    return message


def _scene_conversation(client, cid="robot-7"):
    return _ok(client.post("/conversations", json={"scene": "kitchen_table", "id": cid}), 201)


def test_a_demo_scene_dialog_asks_then_calls(client):
    created = _scene_conversation(client)
    assert created == {"id": "robot-7", "scene": "kitchen_table", "state": "idle"}
    question = _ok(client.post("/conversations/robot-7/messages", json={"text": "bring me that"}))
    assert question == {"kind": "question", "text": "Which cup do you mean?",
                        "state": "awaiting_clarification", "call": None, "candidate": None,
                        "calls": [], "note": None}
    call = _ok(client.post("/conversations/robot-7/messages", json={"text": "the green one"}))
    assert call["kind"] == "api_call" and call["state"] == "resolved"
    assert call["call"] == {"text": "carry #cup", "verb": "carry", "args": ["#cup"],
                            "grounded": {"id": 4, "label": "cup",
                                         "box": [410.0, 270.0, 490.0, 370.0], "score": 1.0},
                            "other": None}
    assert call["calls"] == [call["call"]]  # every call of the reply, in order: here one


def test_a_conversation_without_id_gets_one(client):
    first = _ok(client.post("/conversations"), 201)
    second = _ok(client.post("/conversations", json={}), 201)
    assert first["id"] != second["id"] and first["scene"] is None


def test_the_robots_objects_answer_a_question_within_the_window(client, clock):
    _ok(client.post("/conversations", json={"id": "r1"}), 201)
    cups = [{"id": 30, "label": "cup", "box": [0, 0, 10, 10], "score": 0.6,
             "attributes": {"colour": "red"}},
            {"id": 40, "label": "cup", "box": [20, 0, 30, 10], "score": 0.4}]
    seen = _ok(client.post("/conversations/r1/perception", json={"objects": cups}))
    assert seen == {"state": "idle", "reply": None, "note": None}
    _ok(client.post("/conversations/r1/messages", json={"text": "bring me that"}))
    clock.advance(1.0)
    answer = _ok(client.post("/conversations/r1/perception", json={"objects": cups[1:]}))
    assert answer["reply"]["call"]["grounded"]["id"] == 40
    assert answer["state"] == "resolved"


def test_a_late_gesture_says_why_it_answered_nothing(client, clock):
    _scene_conversation(client)
    _ok(client.post("/conversations/robot-7/messages", json={"text": "bring me that"}))
    clock.advance(10.0)
    late = _ok(client.post("/conversations/robot-7/perception", json={"pointed": [4]}))
    assert late["reply"] is None and late["state"] == "awaiting_clarification"
    assert "10.0" in late["note"]


def test_the_hand_going_down_is_no_answer(client):
    _scene_conversation(client)
    _ok(client.post("/conversations/robot-7/messages", json={"text": "bring me that"}))
    down = _ok(client.post("/conversations/robot-7/perception", json={"pointing": False}))
    assert down["reply"] is None and down["state"] == "awaiting_clarification"


@pytest.mark.parametrize("body, words", [
    ({"objects": [{"id": 1, "label": "cup", "box": [0, 0, 1, "nan"]}]}, ["objects[0].box[3]", "finite"]),
    ({"objects": [{"id": 1, "label": "cup", "box": [0, 0, 1]}]}, ["objects[0].box"]),
    ({"objects": [{"id": 1, "label": "cup | apple", "box": [0, 0, 1, 1]}]}, ["objects[0].label", "|"]),
    ({"objects": [{"id": 1, "label": "cup", "box": [0, 0, 1, 1], "colour": "red"}]}, ["objects[0].colour", "unknown"]),
    ({"objects": [{"id": 1, "label": "cup", "box": [0, 0, 1, 1]}] * 2}, ["objects", "twice"]),
    ({"objects": [{"id": -1, "label": "cup", "box": [0, 0, 1, 1]}]}, ["objects[0].id"]),
    ({"objects": [{"id": 1, "label": "cup", "box": [0, 0, 1, 1], "score": 2}]}, ["objects[0].score"]),
    ({"pointed": [99]}, ["pointed", "99"]),
    ({"pointed": [1], "objects": []}, ["pointed", "not both"]),
    ({"pointing": "yes please"}, ["pointing"]),
    ({"gaze": [1]}, ["gaze", "unknown"]),
])
def test_bad_perception_is_a_422_naming_the_field(client, body, words):
    _scene_conversation(client)
    _error(client.post("/conversations/robot-7/perception", json=body), 422, *words)


def test_pointed_needs_a_demo_scene(client):
    _ok(client.post("/conversations", json={"id": "r1"}), 201)
    _error(client.post("/conversations/r1/perception", json={"pointed": [1]}), 422,
           "pointed", "no demo scene")


@pytest.mark.parametrize("body, status, words", [
    ({"scene": "moon_base"}, 422, ["scene", "kitchen_table"]),
    ({"scene": "/etc/passwd"}, 422, ["scene"]),
    ({"id": "has space"}, 422, ["id"]),
    ({"id": "x" * 65}, 422, ["id"]),
    ({"room": "kitchen"}, 422, ["room", "unknown"]),
])
def test_bad_new_conversations(client, body, status, words):
    _error(client.post("/conversations", json=body), status, *words)


def test_a_taken_id_is_a_409(client):
    _scene_conversation(client)
    _error(client.post("/conversations", json={"id": "robot-7"}), 409, "robot-7", "exists")


@pytest.mark.parametrize("body, words", [
    ({"text": "x" * 1001}, ["text", "1000"]),
    ({}, ["text", "missing"]),
    ({"text": 5}, ["text"]),
    ({"text": "hi", "lang": "en"}, ["lang", "unknown"]),
])
def test_bad_messages(client, body, words):
    _scene_conversation(client)
    _error(client.post("/conversations/robot-7/messages", json=body), 422, *words)


def test_broken_json_is_a_422(client):
    _scene_conversation(client)
    _error(client.post("/conversations/robot-7/messages", content=b'{"text": ',
                       headers={"content-type": "application/json"}), 422, "JSON")


def test_unknown_conversations_are_404(client):
    _error(client.post("/conversations/nobody/messages", json={"text": "hi"}), 404, "nobody")
    _error(client.post("/conversations/nobody/perception", json={"pointing": False}), 404)
    _error(client.get("/conversations/nobody"), 404)
    _error(client.delete("/conversations/nobody"), 404)
    _error(client.get("/no/such/route"), 404)
    _error(client.get("/conversations/bad%20id"), 422)


def test_a_big_body_is_a_413(client):
    _scene_conversation(client)
    big = b'{"text": "' + b"a" * 70_000 + b'"}'
    _error(client.post("/conversations/robot-7/messages", content=big,
                       headers={"content-type": "application/json"}), 413, "bytes")

    def chunks():  # no Content-Length: counted as it streams in
        yield b'{"text": "'
        for _ in range(40):
            yield b"a" * 2_000
        yield b'"}'

    _error(client.post("/conversations/robot-7/messages", content=chunks(),
                       headers={"content-type": "application/json"}), 413)


def test_show_list_and_delete(client, store):
    _scene_conversation(client)
    _ok(client.post("/conversations/robot-7/messages", json={"text": "bring me that"}))
    shown = _ok(client.get("/conversations/robot-7"))
    assert shown["state"] == "awaiting_clarification"
    assert shown["original_query"] == "bring me that" and shown["scene"] == "kitchen_table"
    assert [e["id"] for e in shown["cache"]["entries"]] == [3, 4]
    assert "image" not in str(shown)  # the server's file paths stay on the server
    assert [t["text"] for t in shown["turns"]] == ["Which cup do you mean?"]
    assert shown["transcript"] == transcript(store.load("robot-7"))
    assert shown["transcript"][-2:] == ["you> bring me that",
                                        "robot> Which cup do you mean?  [question]"]
    listed = _ok(client.get("/conversations"))["conversations"]
    assert [(c["id"], c["state"], c["turns"]) for c in listed] == [
        ("robot-7", "awaiting_clarification", 1)]
    assert client.delete("/conversations/robot-7").status_code == 204
    assert _ok(client.get("/conversations")) == {"conversations": []}
    assert "robot-7" not in store


def test_the_rasa_rest_webhook(client):
    replies = _ok(client.post("/webhooks/rest/webhook",
                              json={"sender": "user-1", "message": "open the fridge"}))
    call = {"text": "open fridge", "verb": "open", "args": ["fridge"], "grounded": None,
            "other": None}
    assert replies == [{"recipient_id": "user-1", "text": "open fridge",
                        "custom": {"call": call, "calls": [call], "note": None,
                                   "kind": "api_call", "state": "resolved"}}]
    again = _ok(client.post("/webhooks/rest/webhook", json={"sender": "user-1", "message": "hi"}))
    assert again[0]["recipient_id"] == "user-1"
    assert _ok(client.get("/conversations/user-1"))["turns"][0]["text"] == "open fridge"
    _error(client.post("/webhooks/rest/webhook", json={"sender": "u", "text": "x"}), 422)


def test_websocket_events_arrive_in_order(client):
    _scene_conversation(client)
    with client.websocket_connect("/conversations/robot-7/events") as socket:
        _ok(client.post("/conversations/robot-7/messages", json={"text": "bring me that"}))
        _ok(client.post("/conversations/robot-7/messages", json={"text": "the red one"}))
        kinds, seqs = [], []
        while "api_call" not in kinds:
            message = socket.receive_json()
            kinds.append(message["kind"])
            seqs.append(message["seq"])
        state = socket.receive_json()
    assert kinds[0] == "user_said" and "nlu" in kinds and "system_said" in kinds
    assert kinds.index("clarifier") < kinds.index("api_call")
    assert seqs == sorted(seqs)
    assert state["kind"] == "state" and state["data"] == {
        "from": "awaiting_clarification", "to": "resolved"}


def test_websocket_of_an_unknown_conversation_is_refused(client):
    from starlette.websockets import WebSocketDisconnect

    with pytest.raises(WebSocketDisconnect) as refused:
        with client.websocket_connect("/conversations/nobody/events") as socket:
            socket.receive_json()
    assert refused.value.code == 4404


def test_deleting_ends_the_event_stream(client):
    from starlette.websockets import WebSocketDisconnect

    _scene_conversation(client)
    with client.websocket_connect("/conversations/robot-7/events") as socket:
        assert client.delete("/conversations/robot-7").status_code == 204
        with pytest.raises(WebSocketDisconnect) as closed:
            socket.receive_json()
    assert closed.value.code == 1000


def test_a_busy_conversation_is_a_409(store, clock):
    app = fake_app(store, clock=clock, lock_timeout_s=0.05)
    with TestClient(app) as client:
        _scene_conversation(client)
        with app.state.service.locks.hold("robot-7", 1.0):
            _error(client.post("/conversations/robot-7/messages", json={"text": "bring me that"}),
                   409, "busy", "retry")
        _ok(client.post("/conversations/robot-7/messages", json={"text": "bring me that"}))


def test_an_internal_error_is_a_500_with_an_id_and_no_traceback(store, caplog):
    class Exploding:
        def predict_detailed(self, sources, *, num_beams=4):
            raise RuntimeError("secret internals at /srv/model.bin")

    with TestClient(fake_app(store, nlu=Exploding()), raise_server_exceptions=False) as client:
        _scene_conversation(client)
        message = _error(client.post("/conversations/robot-7/messages",
                                     json={"text": "bring me that"}), 500, "internal error")
        error_id = client.post("/conversations/robot-7/messages",
                               json={"text": "bring me that"}).json()["error_id"]
    assert "secret" not in message and error_id and error_id in caplog.text
    assert "secret internals" in caplog.text


def test_the_token_is_required_everywhere(store):
    from starlette.websockets import WebSocketDisconnect

    with TestClient(fake_app(store, token="s3cret-token")) as client:
        _error(client.get("/health"), 401, "Authorization")
        _error(client.post("/conversations", json={}), 401)
        _error(client.get("/health", headers={"Authorization": "Bearer wrong-token"}), 401, "wrong")
        _error(client.get("/openapi.json"), 401)
        with pytest.raises(WebSocketDisconnect):
            with client.websocket_connect("/conversations/x/events") as socket:
                socket.receive_json()
        good = {"Authorization": "Bearer s3cret-token"}
        assert _ok(client.get("/health", headers=good))["status"] == "ok"
        _ok(client.post("/conversations", json={"id": "a"}, headers=good), 201)


def test_cors_only_when_asked(store):
    preflight = {"Origin": "http://dash.local", "Access-Control-Request-Method": "POST"}
    with TestClient(fake_app(store)) as client:
        response = client.get("/health", headers={"Origin": "http://dash.local"})
        assert "access-control-allow-origin" not in response.headers
        assert "access-control-allow-origin" not in client.options(
            "/conversations", headers=preflight).headers
    with TestClient(fake_app(store, cors_origins=("http://dash.local",))) as client:
        response = client.get("/health", headers={"Origin": "http://dash.local"})
        assert response.headers["access-control-allow-origin"] == "http://dash.local"


def test_health_version_and_openapi(client):
    assert _ok(client.get("/health"))["status"] == "ok"
    version = _ok(client.get("/version"))
    from dialog_agent import __version__
    assert version["version"] == __version__
    paths = _ok(client.get("/openapi.json"))["paths"]
    assert {"/conversations", "/conversations/{cid}", "/conversations/{cid}/messages",
            "/conversations/{cid}/perception", "/webhooks/rest/webhook"} <= set(paths)
