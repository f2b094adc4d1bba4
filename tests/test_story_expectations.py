"""The story keys for replies that say more than one thing (issue 22): `expect_calls` (every
API call of the reply, in order) and `expect_note` (the sentence said before the reply)."""
from pathlib import Path

import pytest

from dialog_agent.dialog.state import DialogState, Turn, TurnKind
from dialog_agent.nlu_io import parse_meaning
from dialog_agent.stories.loader import StoryError, load_story
from dialog_agent.stories.model import Expectation
from dialog_agent.stories.results import Reply, check_expectation


def _story(tmp_path: Path, turn: str) -> Path:
    path = tmp_path / "s.yaml"
    path.write_text(f"scene: kitchen_table\nturns:\n  - user: hi\n{turn}", encoding="utf-8")
    return path


def test_expect_calls_and_expect_note_are_read(tmp_path):
    story = load_story(_story(tmp_path, '    expect_calls: ["carry fork", "carry #knife"]\n'
                                        '    expect_note: "OK, I drop my question."\n'))
    assert story.turns[0].expect.calls == ("carry fork", "carry #knife")
    assert story.turns[0].expect.note == "OK, I drop my question."


@pytest.mark.parametrize("value, expected", [
    ("[]", "expect_calls: expected a non-empty list"),
    ("carry fork", "expect_calls: expected a non-empty list"),
    ('["carry fork", "fly #cup"]', "expect_calls: expected an API call like 'carry #cup'"),
    ('["Which cup do you mean?"]', "expect_calls: expected an API call, got one of the responses"),
])
def test_bad_expect_calls_get_a_one_line_error(tmp_path, value, expected):
    with pytest.raises(StoryError) as caught:
        load_story(_story(tmp_path, f"    expect_calls: {value}\n"))
    assert expected in str(caught.value) and "\n" not in str(caught.value)


def _reply(*calls: str, note: str | None = None) -> Reply:
    turns = [Turn(TurnKind.API_CALL, c, DialogState.RESOLVED, api_call=parse_meaning(c))
             for c in calls]
    return Reply.from_turn(Turn(TurnKind.API_CALL, calls[-1], DialogState.RESOLVED,
                                api_call=parse_meaning(calls[-1]), note=note,
                                before=tuple(turns[:-1])))


def test_the_calls_must_match_in_order_and_the_note_exactly():
    reply = _reply("carry fork", "carry knife", note="OK.")
    ok = Expectation(calls=("carry fork", "carry knife"), note="OK.", call="carry knife")
    assert check_expectation(ok, reply, "resolved") == []
    swapped = Expectation(calls=("carry knife", "carry fork"))
    assert check_expectation(swapped, reply, "resolved")[0].startswith("expect_calls:")
    assert check_expectation(Expectation(note="Other."), reply, "resolved")[0].startswith(
        "expect_note:")
    assert "carry fork; carry knife" in reply.describe()
