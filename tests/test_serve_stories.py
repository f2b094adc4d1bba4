"""Every shipped story played through the HTTP API gives the replies `dialog-agent test`
gives it (the story runner, same embedded model, same clarifier, same settings). The app's
clock is a test clock the test advances by each turn's `after:`."""
from __future__ import annotations

from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from one_thread_nlu import load_one_thread_nlu
from dialog_agent.paths import EMBEDDED_NLU_DIR
from dialog_agent.scenes import SCENES_DIR
from dialog_agent.serve.app import create_app
from dialog_agent.serve.batching import BatchingNLU
from dialog_agent.serve.factory import manager_factory
from dialog_agent.stories.loader import load_story
from dialog_agent.stories.results import Reply
from dialog_agent.stories.runner import FakeClock, run_story
from dialog_agent.dialog.store import ConversationStore

STORY_FILES = sorted((Path(__file__).resolve().parents[1] / "stories").glob("*.yaml"))


@pytest.fixture(scope="module")
def embedded_nlu():
    if not (EMBEDDED_NLU_DIR / "model.safetensors").is_file():
        pytest.skip("embedded NLU model not built yet")
    return load_one_thread_nlu()


@pytest.fixture(scope="module")
def clarifier_factory():
    from dialog_agent.stories.runner import default_clarifier_factory

    return default_clarifier_factory()


def _reply(data: dict | None) -> Reply | None:
    if data is None:
        return None
    call = data["call"]
    grounded = call["grounded"] if call else data["candidate"]
    return Reply(kind=data["kind"], text=data["text"], call=call["text"] if call else None,
                 grounded_id=grounded["id"] if grounded else None,
                 grounded_label=grounded["label"] if grounded else None,
                 grounded_bbox=tuple(grounded["box"]) if grounded else None,
                 note=data["note"], calls=tuple(call["text"] for call in data["calls"]))


def _over_http(story, nlu, clarifier, tmp_path) -> list[tuple[Reply | None, str]]:
    assert story.scene.path.parent == SCENES_DIR, "stories of the API test use demo scenes"
    clock = FakeClock()
    with ConversationStore(tmp_path / "story.db") as store:
        make = manager_factory(BatchingNLU(nlu), clarifier, store, clock=clock,
                               max_rounds=story.config.max_rounds,
                               pointing_window_s=story.config.pointing_window_s,
                               confirm=story.config.confirm)
        with TestClient(create_app(make, store)) as client:
            cid = client.post("/conversations", json={"scene": story.scene.path.stem}).json()["id"]
            if story.scene.pointed is not None or story.scene.pointing is not None:
                override = {k: v for k, v in (("pointed", story.scene.pointed),
                                              ("pointing", story.scene.pointing)) if v is not None}
                if "pointed" in override:
                    override["pointed"] = list(override["pointed"])
                assert client.post(f"/conversations/{cid}/perception", json=override).json()[
                    "reply"] is None
            replies = []
            for turn in story.turns:
                clock.advance(turn.after)
                if turn.user is not None:
                    answer = client.post(f"/conversations/{cid}/messages",
                                         json={"text": turn.user})
                    assert answer.status_code == 200, answer.text
                    reply, state = _reply(answer.json()), answer.json()["state"]
                else:
                    body = {"pointed": list(turn.point.ids), "pointing": turn.point.pointing}
                    answer = client.post(f"/conversations/{cid}/perception", json=body)
                    assert answer.status_code == 200, answer.text
                    reply, state = _reply(answer.json()["reply"]), answer.json()["state"]
                replies.append((reply, state))
            return replies


@pytest.mark.parametrize("path", STORY_FILES, ids=lambda p: p.stem)
def test_a_story_over_http_gives_the_replies_of_dialog_agent_test(
        path, embedded_nlu, clarifier_factory, tmp_path):
    story = load_story(path)
    expected = run_story(story, embedded_nlu, clarifier_factory)
    assert expected.outcomes, expected.message()
    served = _over_http(story, embedded_nlu, clarifier_factory(story.config.clarifier), tmp_path)
    for outcome, (reply, state) in zip(expected.outcomes, served):
        where = f"{path.name} turn {outcome.turn.index + 1}"
        assert reply == outcome.reply, where
        assert state == outcome.state, where
    assert len(served) >= len(expected.outcomes)
