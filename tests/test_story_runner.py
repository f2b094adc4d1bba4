"""Story loader, runner, JUnit writer and `dialog-agent test`, with a fake NLU.

The fake NLU knows a few utterances' meanings (what the T5 model is trained to write) and
renders them with the real DESIGN §3 decision, so these tests check the story machinery and
the real dialog manager, not a model. The clarifier is a fake that keeps candidates whose
scene colour is said, so the tests do not depend on pixel colours.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Sequence

import pytest

from cli import cmd_test
from cli.main import main
from dialog_agent.clarifiers.base import ClarifierResult
from dialog_agent.nlu.base import MeaningNLU
from dialog_agent.stories.junit import write_junit
from dialog_agent.stories.loader import StoryError, find_story_files, load_story
from dialog_agent.stories.results import ERROR, FAILED, PASSED
from dialog_agent.stories.runner import load_error_result, run_story

MEANINGS = {
    "bring me that": "carry #",
    "bring me that cup": "carry #cup",
    "open the fridge": "open fridge",
    "put this in the bowl": "insert #, bowl",
}


class FakeNLU(MeaningNLU):
    """Meaning by table lookup, decision by the real decision; unknown text is malformed."""

    def __init__(self) -> None:
        self.sources: list[str] = []

    def predict_detailed(self, sources: Sequence[str], *, num_beams: int = 4):
        self.sources.extend(sources)
        return super().predict_detailed(sources, num_beams=num_beams)

    def meaning(self, source) -> str | None:
        return MEANINGS.get(source.utterance)


class ColourClarifier:
    name = "fake-colour"

    def clarify(self, text, candidates, image_path):
        words = text.lower().split()
        scores = {c.id: float(c.attributes.get("colour") in words) for c in candidates}
        return ClarifierResult(scores=scores, kept=tuple(i for i, s in scores.items() if s))


def fake_factory(kind: str) -> ColourClarifier:
    return ColourClarifier()


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


WHICH_CUP = """\
name: which cup
scene: kitchen_table
turns:
  - point: [3, 4]
  - user: "bring me that"
    expect: "Which cup do you mean?"
    expect_kind: question
    expect_state: awaiting_clarification
  - user: "the green one"
    expect_call: "carry #cup"
    expect_grounded: 4
    expect_state: resolved
"""


def test_a_clarification_story_passes_with_the_real_manager(tmp_path):
    nlu = FakeNLU()
    result = run_story(load_story(write(tmp_path, "which.yaml", WHICH_CUP)), nlu, fake_factory)
    assert result.status == PASSED, result.message()
    assert [o.state for o in result.outcomes] == [
        "idle", "awaiting_clarification", "resolved"]
    final = result.outcomes[-1].reply
    assert (final.call, final.grounded_id, final.grounded_bbox) == (
        "carry #cup", 4, (410.0, 270.0, 490.0, 370.0))
    # the clarification re-ran the NLU on the ORIGINAL query with the narrowed cache
    assert nlu.sources[-1] == "yes | cup | bring me that"


def test_a_wrong_expectation_fails_and_names_the_turn_line_and_field(tmp_path):
    text = WHICH_CUP.replace("expect_grounded: 4", "expect_grounded: 3")
    result = run_story(load_story(write(tmp_path, "wrong.yaml", text)), FakeNLU(), fake_factory)
    assert result.status == FAILED
    message = result.message()
    assert message.startswith("turn 3, line 9 (user: \"the green one\"):")
    assert "expect_grounded: expected object #3, got #4 cup" in message
    assert "FAIL" in result.transcript()


def test_the_run_stops_at_the_first_failing_turn(tmp_path):
    text = WHICH_CUP.replace('expect: "Which cup do you mean?"', 'expect: "Which bowl?"')
    result = run_story(load_story(write(tmp_path, "stop.yaml", text)), FakeNLU(), fake_factory)
    assert result.status == FAILED
    assert len(result.outcomes) == 2
    assert "expect: expected 'Which bowl?', got question 'Which cup do you mean?'" in result.message()


@pytest.mark.parametrize("after, kind, state", [
    (2.5, "api_call", "resolved"),  # inside the 3 s window: the gesture answers
    (3.5, "none", "awaiting_clarification"),  # too late: no answer, still waiting
])
def test_a_pointing_gesture_answers_only_within_the_window(tmp_path, after, kind, state):
    text = f"""\
scene: kitchen_table
turns:
  - point: [3, 4]
  - user: "bring me that"
    expect: "Which cup do you mean?"
  - point: [4]
    after: {after}
    expect_kind: {kind}
    expect_state: {state}
"""
    result = run_story(load_story(write(tmp_path, "late.yaml", text)), FakeNLU(), fake_factory)
    assert result.status == PASSED, result.message()
    assert result.outcomes[-1].at == pytest.approx(after)


def test_turns_at_one_clock_time_apply_in_the_story_order(tmp_path):
    """Both gestures are at t = 0: each utterance must see the gesture written before it,
    not a later one at the same time."""
    text = """\
scene: kitchen_table
turns:
  - point: [3]
  - user: "bring me that"
    expect_call: "carry #cup"
    expect_grounded: 3
  - point: [1]
    expect_kind: none
  - user: "bring me that"
    expect_call: "carry #apple"
    expect_grounded: 1
"""
    nlu = FakeNLU()
    result = run_story(load_story(write(tmp_path, "order.yaml", text)), nlu, fake_factory)
    assert result.passed, result.message()
    assert [o.at for o in result.outcomes] == [0.0, 0.0, 0.0, 0.0]
    assert nlu.sources == ["yes | cup | bring me that", "yes | apple | bring me that"]


def test_no_gesture_and_two_entity_calls(tmp_path):
    text = """\
scene: fruit_bowl
turns:
  - point: none
  - user: "open the fridge"
    expect_call: "open fridge"
    expect_grounded: none
  - point: [1]
    after: 10
  - user: "put this in the bowl"
    expect_call: "insert #apple, bowl"
    expect_grounded: 1
"""
    result = run_story(load_story(write(tmp_path, "plain.yaml", text)), FakeNLU(), fake_factory)
    assert result.status == PASSED, result.message()


def test_the_round_limit_gives_up(tmp_path):
    text = """\
scene: kitchen_table
config: {max_rounds: 1}
turns:
  - point: [3, 4]
  - user: "bring me that"
    expect: "Which cup do you mean?"
  - user: "the cup"
    expect_kind: gave_up
    expect_state: gave_up
"""
    result = run_story(load_story(write(tmp_path, "limit.yaml", text)), FakeNLU(), fake_factory)
    assert result.status == PASSED, result.message()


def test_scene_overrides_change_the_initial_gesture(tmp_path):
    text = """\
scene: {name: kitchen_table, pointed: [2]}
turns:
  - user: "bring me that"
    expect_call: "carry #banana"
    expect_grounded: 2
"""
    result = run_story(load_story(write(tmp_path, "override.yaml", text)), FakeNLU(), fake_factory)
    assert result.status == PASSED, result.message()


def test_a_crash_during_the_run_is_an_error_result(tmp_path):
    class BrokenNLU:
        def predict_detailed(self, sources, *, num_beams=4):
            raise RuntimeError("model exploded")

    result = run_story(load_story(write(tmp_path, "boom.yaml", WHICH_CUP)), BrokenNLU(), fake_factory)
    assert result.status == ERROR
    assert "RuntimeError: model exploded" in result.message()


@pytest.mark.parametrize("text, expected", [
    ("scene: kitchen_table\n", "turns: missing"),
    ("turns: []\n", "scene: missing"),
    ("scene: kitchen_table\nturns: []\n", "turns: expected a non-empty list"),
    ("scene: kitchen_table\nturn: []\n", "turn: unknown field; expected one of name"),
    ("scene: no_such_scene\nturns: [{user: hi}]\n", "unknown demo scene 'no_such_scene'"),
    ("scene: missing.json\nturns: [{user: hi}]\n", "missing.json does not exist"),
    ("scene: kitchen_table\nturns:\n  - user: hi\n    point: [1]\n",
     ":3: turns[0]: expected exactly one of user:"),
    ("scene: kitchen_table\nturns:\n  - user: hi\n  - point: [1, 42]\n",
     ":4: turns[1].point: no object with id 42 in the scene; expected ids among 1, 2, 3"),
    ("scene: kitchen_table\nturns:\n  - point: two\n",
     "turns[0].point: expected a list of object ids like [2, 5]"),
    ("scene: kitchen_table\nturns:\n  - user: hi\n    expect_state: done\n",
     ":4: turns[0].expect_state: expected one of idle, awaiting_clarification"),
    ("scene: kitchen_table\nturns:\n  - user: hi\n    expect_call: Which cup do you mean?\n",
     "turns[0].expect_call: expected an API call, got one of the responses"),
    ("scene: kitchen_table\nturns:\n  - user: hi\n    expect_call: fly #cup\n",
     "turns[0].expect_call: expected an API call like 'carry #cup' (unknown verb 'fly'"),
    ("scene: kitchen_table\nturns:\n  - user: hi\n    after: -1\n",
     "turns[0].after: expected a number of seconds >= 0"),
    ("scene: kitchen_table\nturns:\n  - user: hi\n    expect_grounded: cup\n",
     "turns[0].expect_grounded: expected an object id or none"),
    ("scene: kitchen_table\nturns:\n  - user: hi\n    exepct: x\n",
     ":4: turns[0].exepct: unknown field; expected one of user, point"),
    ("scene: kitchen_table\nconfig: {max_rounds: 0}\nturns: [{user: hi}]\n",
     "config.max_rounds: expected a whole number >= 1"),
    ("scene: kitchen_table\nconfig: {clarifier: magic}\nturns: [{user: hi}]\n",
     "config.clarifier: expected one of attribute, clip"),
    ("scene: {name: kitchen_table, pointed: [99]}\nturns: [{user: hi}]\n",
     "scene.pointed: no object with id 99"),
    ("scene: kitchen_table\nturns: [{user: hi\n", "not valid YAML"),
    ("- just a list\n", "story: expected a mapping"),
])
def test_bad_story_files_get_one_line_errors_naming_file_and_field(tmp_path, text, expected):
    path = write(tmp_path, "bad.yaml", text)
    with pytest.raises(StoryError) as caught:
        load_story(path)
    message = str(caught.value)
    assert message.startswith(str(path)), message
    assert expected in message, message
    assert "\n" not in message


def test_scene_paths_are_relative_to_the_story_file(tmp_path):
    from dialog_agent.scenes import demo_scene_path

    (tmp_path / "scenes").mkdir()
    scene = tmp_path / "scenes" / "mine.json"
    scene.write_text(demo_scene_path("two_cups").read_text().replace('"image": "two_cups.png",', ""))
    story_dir = tmp_path / "suite"
    story_dir.mkdir()
    path = write(story_dir, "s.yaml", "scene: ../scenes/mine.json\nturns: [{user: bring me that}]\n")
    story = load_story(path)
    assert story.scene.path == scene.resolve()
    assert story.name == "s"


def test_find_story_files_walks_directories_in_order(tmp_path):
    (tmp_path / "b").mkdir()
    write(tmp_path / "b", "2.yaml", WHICH_CUP)
    write(tmp_path, "1.yml", WHICH_CUP)
    write(tmp_path, "notes.txt", "not a story")
    assert [p.name for p in find_story_files([tmp_path])] == ["1.yml", "2.yaml"]
    with pytest.raises(StoryError, match="no such story file or directory"):
        find_story_files([tmp_path / "nope"])


def test_junit_xml_lists_passes_failures_and_errors(tmp_path):
    good = run_story(load_story(write(tmp_path, "good.yaml", WHICH_CUP)), FakeNLU(), fake_factory)
    bad_text = WHICH_CUP.replace("carry #cup", "take #cup")
    bad = run_story(load_story(write(tmp_path, "bad.yaml", bad_text)), FakeNLU(), fake_factory)
    broken = load_error_result(tmp_path / "broken.yaml", "broken.yaml: turns: missing")
    path = write_junit([good, bad, broken], tmp_path / "out" / "junit.xml")
    root = ET.parse(path).getroot()
    suite = root.find("testsuite")
    assert (suite.get("tests"), suite.get("failures"), suite.get("errors")) == ("3", "1", "1")
    cases = {case.get("classname"): case for case in suite.findall("testcase")}
    assert list(cases) == ["stories.good", "stories.bad", "stories.broken"]
    assert cases["stories.good"].find("failure") is None
    failure = cases["stories.bad"].find("failure")
    assert "expect_call: expected 'take #cup', got 'carry #cup'" in failure.get("message")
    assert 'user: "the green one"' in failure.text
    assert cases["stories.broken"].find("error").get("message") == "broken.yaml: turns: missing"


def test_cli_reports_and_exits_non_zero_on_failure(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(cmd_test, "load_nlu_for", lambda model, threads, domain=None: FakeNLU())
    monkeypatch.setattr("dialog_agent.stories.runner.default_clarifier_factory",
                        lambda domain=None: fake_factory)
    suite = tmp_path / "suite"
    suite.mkdir()
    write(suite, "a_good.yaml", WHICH_CUP)
    assert main(["test", str(suite)]) == 0
    out = capsys.readouterr().out
    assert "PASS" in out and "1 stories: 1 passed, 0 failed, 0 errors" in out

    write(suite, "b_bad.yaml", WHICH_CUP.replace("expect_grounded: 4", "expect_grounded: 3"))
    write(suite, "c_broken.yaml", "scene: kitchen_table\n")
    junit = tmp_path / "junit.xml"
    assert main(["test", str(suite), "--junit", str(junit)]) == 1
    out = capsys.readouterr().out
    assert "3 stories: 1 passed, 1 failed, 1 errors" in out
    assert ET.parse(junit).getroot().get("failures") == "1"


def test_cli_missing_path_is_a_one_line_error(tmp_path, capsys):
    assert main(["test", str(tmp_path / "nothing_here")]) == 2
    err = capsys.readouterr().err
    assert err.strip() == f"dialog-agent test: error: {tmp_path / 'nothing_here'}: no such story file or directory"


def test_a_broken_scene_file_is_reported_at_load_time(tmp_path):
    (tmp_path / "bad.json").write_text('{"objects": [{"id": 1, "label": "cup", "bbox": [1, 2]}]}')
    path = write(tmp_path, "s.yaml", "scene: bad.json\nturns: [{user: bring me that}]\n")
    with pytest.raises(StoryError) as caught:
        load_story(path)
    assert str(caught.value).startswith(f"{path}:1: scene: ")
    assert "objects[0].bbox: expected 4 numbers x1 y1 x2 y2" in str(caught.value)


ALIAS_BOMB = (
    "scene: kitchen_table\nturns:\n  - user: hi\n    expect_state: &a [x,x,x,x,x,x,x,x,x]\n"
    "    expect: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a]\n    expect_kind: [*b,*b,*b,*b,*b,*b,*b,*b,*b]\n"
)


@pytest.mark.parametrize("text, expected", [
    (ALIAS_BOMB, ":5: not valid YAML (aliases (*a) are not allowed)"),
    ("scene: kitchen_table\nturns:\n  - user: " + "[" * 20000 + "]" * 20000 + "\n",
     "nested more than 32 levels deep"),
    ("scene: kitchen_table\nturns:\n  - point: [" + "9" * 5000 + "]\n",
     ":3: not valid YAML (a number with more than 100 digits)"),
    ("scene: kitchen_table\nturns:\n  - point: [" + "9" * 60 + "]\n",
     "turns[0].point: expected a list of object ids"),
    ("scene: kitchen_table\nturns:\n  - user: hi\n    after: .nan\n",
     ":4: turns[0].after: expected a number of seconds >= 0"),
    ("scene: kitchen_table\nturns:\n  - user: hi\n    after: .inf\n", "turns[0].after: expected"),
    ("scene: kitchen_table\nconfig: {pointing_window_s: .inf}\nturns: [{user: hi}]\n",
     "config.pointing_window_s: expected a number of seconds > 0"),
    ("scene: kitchen_table\nconfig: {max_rounds: 1000000}\nturns: [{user: hi}]\n",
     "config.max_rounds: expected a whole number >= 1 (at most 100)"),
    ("scene: kitchen_table\nturns:\n  - user: " + "x" * 20000 + "\n", "turns[0].user: expected"),
    ("scene: kitchen_table\nturns:\n  - 5\n", ":3: turns[0]: expected a mapping with user:"),
    ("scene: kitchen_table\nturns:\n  - user: !!" + "!" * 5000 + " hi\n", ":3: not valid YAML"),
    ("scene: kitchen_table\nturns:\n  - user: h\x19i\n", ":3: not valid YAML (the character U+0019"),
    ("scene: {file: \"a\\0b.json\"}\nturns: [{user: hi}]\n", "scene: "),
])
def test_hostile_story_files_fail_fast_with_one_line(tmp_path, text, expected):
    import time

    path = write(tmp_path, "hostile.yaml", text)
    start = time.perf_counter()
    with pytest.raises(StoryError) as caught:
        load_story(path)
    assert time.perf_counter() - start < 2.0
    message = str(caught.value)
    assert message.startswith(str(path)) and expected in message, message
    assert "\n" not in message and len(message) < len(str(path)) + 400


def test_a_story_that_is_not_utf8_is_one_error_and_the_others_still_run(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(cmd_test, "load_nlu_for", lambda model, threads, domain=None: FakeNLU())
    monkeypatch.setattr("dialog_agent.stories.runner.default_clarifier_factory",
                        lambda domain=None: fake_factory)
    (tmp_path / "a_utf16.yaml").write_text(WHICH_CUP, encoding="utf-16")
    (tmp_path / "b_latin1.yaml").write_bytes(WHICH_CUP.replace("cup", "c\xfcp").encode("latin-1"))
    (tmp_path / "c_bom.yaml").write_bytes("\ufeff".encode() + WHICH_CUP.encode())
    with pytest.raises(StoryError, match="a_utf16.yaml: expected a UTF-8 text file.*UTF-16"):
        load_story(tmp_path / "a_utf16.yaml")
    assert main(["test", str(tmp_path)]) == 1
    out = capsys.readouterr().out
    assert "3 stories: 1 passed, 0 failed, 2 errors" in out


# ----------------------------------------------------------------- issue 19 item 4

@pytest.mark.parametrize("text, expected", [
    ("scene: kitchen_table\nturns:\n  - user: hi\n    expect: one\n    expect: two\n",
     ":5: not valid YAML (duplicate key 'expect' (first at line 4))"),
    ("scene: kitchen_table\nturns: [{user: hi}]\nturns: [{user: ho}]\n",
     ":3: not valid YAML (duplicate key 'turns' (first at line 2))"),
    ("scene: kitchen_table\nturns:\n  - {user: hi, user: ho}\n", ":3: not valid YAML (duplicate key 'user'"),
    ("scene: kitchen_table\nturns:\n  - point: [3, 3]\n", ":3: turns[0].point: id 3 is listed twice"),
    ("scene: {name: kitchen_table, pointed: [2, 1, 2]}\nturns: [{user: hi}]\n",
     ":1: scene.pointed: id 2 is listed twice"),
    ("scene: kitchen_table\nturns:\n  - user: hi\n  - user: bring me that\n    expect_grounded: 99\n",
     ":5: turns[1].expect_grounded: no object with id 99 in the scene; expected ids among 1, 2, 3"),
])
def test_duplicate_keys_repeated_ids_and_unknown_grounded_ids_are_refused_at_load(tmp_path, text, expected):
    path = write(tmp_path, "story.yaml", text)
    with pytest.raises(StoryError) as caught:
        load_story(path)
    message = str(caught.value)
    assert message.startswith(str(path)) and expected in message, message


def test_expect_grounded_none_is_still_fine(tmp_path):
    story = load_story(write(tmp_path, "s.yaml", "scene: kitchen_table\nturns:\n"
                                                 "  - user: hi\n    expect_grounded: none\n"))
    assert story.turns[0].expect.grounded == "none"


@pytest.mark.parametrize("body, expected", [
    ("turns:\n" + "  - user: hi\n" * 90_000, "story file is 1170028 bytes; at most 65536 are accepted"),
    ("turns:\n  - point: [" + "1," * 25_000 + "1]\n", "not valid YAML (more than 20000 values)"),
], ids=["bytes", "values"])
def test_a_huge_story_is_refused_before_it_is_built(tmp_path, body, expected):
    import time

    path = write(tmp_path, "big.yaml", "scene: kitchen_table\n" + body)
    start = time.perf_counter()
    with pytest.raises(StoryError) as caught:
        load_story(path)
    assert expected in str(caught.value)
    assert time.perf_counter() - start < 5.0  # a 1 MB story took 12-22 s of CPU


HOSTILE_NAME = "evil \x1b[2J\x1b]8;;http://x.example\x1b\\link\x1b]8;;\x1b\\ \x07\x9b"


def test_control_characters_are_escaped_in_every_report(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(cmd_test, "load_nlu_for", lambda model, threads, domain=None: FakeNLU())
    monkeypatch.setattr("dialog_agent.stories.runner.default_clarifier_factory",
                        lambda domain=None: fake_factory)
    suite = tmp_path / "suite"
    suite.mkdir()
    text = WHICH_CUP.replace("name: which cup", f"name: {HOSTILE_NAME!r}".replace("'", '"'))
    text = text.replace('"the green one"', '"the green one \\e[31m"').replace(
        "expect_grounded: 4", "expect_grounded: 3")
    write(suite, "a_\x1b[2J.yaml", text)
    write(suite, "b.yaml", "name: \"broken \\e]0;title\\a\"\nscene: kitchen_table\n")
    junit = tmp_path / "junit.xml"
    for extra in ([], ["-q"]):
        assert main(["test", str(suite), "--junit", str(junit), *extra]) == 1
        out = capsys.readouterr().out
        assert not {c for c in out if ord(c) < 32 and c != "\n" or 0x7f <= ord(c) < 0xa0}, repr(out)
        assert "\\x1b" in out
    xml = junit.read_text(encoding="utf-8")
    assert "\x1b" not in xml and "\x07" not in xml and "\\x1b[2J" in xml
    cases = ET.parse(junit).getroot().find("testsuite").findall("testcase")
    assert any("\\x1b]8;;" in case.get("name") for case in cases)
    from rich.console import Console
    import io

    from dialog_agent.stories.report import print_report

    result = run_story(load_story(suite / "a_\x1b[2J.yaml"), FakeNLU(), fake_factory)
    console = Console(file=io.StringIO(), width=100, force_terminal=True, color_system=None)
    print_report([result], console)
    shown = console.file.getvalue()
    assert "\x1b[2J" not in shown and "\x1b]8" not in shown and "\\x1b[2J" in shown
