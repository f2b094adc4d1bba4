"""The stories report stays readable at 80 columns, on a terminal and piped (issue 13 item 10).

Results are built as plain data (no dialog manager), with a story id, a name and failure
lines longer than a terminal, which is what made the old table unreadable.
"""
from __future__ import annotations

import io
from pathlib import Path

import pytest
from rich.console import Console

from cli import cmd_test
from cli.main import main
from dialog_agent.stories.model import Expectation, SceneSpec, Story, StoryConfig, StoryTurn
from dialog_agent.stories.report import plain_lines, print_quiet, print_report
from dialog_agent.stories.results import ERROR, FAILED, PASSED, Reply, StoryResult, TurnOutcome
from dialog_agent.nlu.base import MeaningNLU

LONG_NAME = ("a pointing gesture at two cups and a colour word in the request picks the one "
             "the user names, with the box of that cup on the result")
LONG_FAILURE = ("expect: expected 'I see a red cup and a green cup. Which one do you mean?', "
                "got question 'I see multiple red cups. Which red cup do you mean?'")
BOX_CHARS = set("┏┓┗┛━┃│─┡┩╇┳┻╋┼")


def _story(test_id: str, turns: int = 2) -> Story:
    path = Path(f"/stories/{test_id}.yaml")
    return Story(name=LONG_NAME, path=path, scene=SceneSpec(path=Path("x.json"), name="x"),
                 config=StoryConfig(),
                 turns=tuple(StoryTurn(index=i, line=3 + i, user="bring me the red cup")
                             for i in range(turns)))


def results() -> list[StoryResult]:
    good = StoryResult(path=Path("/stories/01_single_object_direct.yaml"), name=LONG_NAME,
                       status=PASSED, story=_story("01_single_object_direct"), seconds=0.107)
    bad_story = _story("18_two_entities_second_slot_clarified", 3)
    turn = bad_story.turns[0]
    bad = StoryResult(path=bad_story.path, name=LONG_NAME, status=FAILED, story=bad_story,
                      seconds=0.182)
    bad.outcomes.append(TurnOutcome(
        turn=turn, at=0.0, state="awaiting_clarification", failures=(LONG_FAILURE,),
        reply=Reply(kind="question", text="I see multiple red cups. Which red cup do you mean?")))
    broken = StoryResult(path=Path("/stories/99_broken.yaml"), name="99_broken", status=ERROR,
                         error="/stories/99_broken.yaml:4: turns[0].expect_grounded: expected "
                         "an object id or none, got 'the red one'")
    return [good, bad, broken]


def rendered(width: int, terminal: bool, quiet: bool = False) -> list[str]:
    console = Console(file=io.StringIO(), width=width, force_terminal=terminal,
                      color_system=None, record=True)
    (print_quiet if quiet else print_report)(results(), console)
    return console.export_text().splitlines()


@pytest.mark.parametrize("width", [80, 60])
@pytest.mark.parametrize("terminal", [True, False])
def test_no_line_is_wider_than_the_terminal(width, terminal):
    lines = rendered(width, terminal)
    assert max(len(line) for line in lines) <= width
    text = "\n".join(lines)
    for story_id in ("01_single_object_direct", "18_two_entities_second_slot_clarified",
                     "99_broken"):
        assert story_id in text  # the ids are never cut at 80 columns
    assert lines[-1] == "3 stories: 1 passed, 1 failed, 1 errors in 0.29 s"


@pytest.mark.parametrize("terminal", [True, False])
def test_why_a_story_failed_is_there_in_full(terminal):
    lines = rendered(80, terminal)
    flat = " ".join(" ".join(lines).split())  # undo the wrapping
    assert LONG_FAILURE in flat
    assert "expected an object id or none, got 'the red one'" in flat
    assert 'user: "bring me the red cup"' in flat


def test_the_table_has_one_short_row_per_story_at_80_columns():
    """The old table folded the name into one word per line (8 lines for one story)."""
    lines = rendered(80, terminal=True)
    table = lines[: next(i for i, line in enumerate(lines) if line.startswith("└")) + 1]
    assert len(table) <= 4 + 2 * 3 + 2  # title, header rules, two lines per story, bottom
    row = next(line for line in table if "01_single_object_direct" in line)
    assert row.split()[1] == "PASS" and row.split("│")[3:5] == ["     2 ", "  107 ms "]


def test_piped_output_is_plain_lines_without_boxes():
    lines = rendered(80, terminal=False)
    assert not BOX_CHARS & set("".join(lines))
    rows = [line for line in lines if line.split()[:1] in (["PASS"], ["FAIL"], ["ERROR"])]
    assert [row.split()[1] for row in rows[:3]] == [
        "01_single_object_direct", "18_two_entities_second_slot_clarified", "99_broken"]
    assert rows[0].split()[2:5] == ["2", "107", "ms"]


def test_plain_lines_cut_long_names_and_never_exceed_the_width():
    lines = plain_lines(results(), width=80)
    assert all(len(line) <= 80 for line in lines)
    assert any(line.startswith("PASS") and line.endswith("...") for line in lines)


@pytest.mark.parametrize("terminal", [True, False])
def test_quiet_report_wraps_the_failures(terminal):
    lines = rendered(80, terminal, quiet=True)
    assert max(len(line) for line in lines) <= 80
    assert lines[0].startswith("FAIL /stories/18_two_entities_second_slot_clarified.yaml: ")
    assert LONG_FAILURE in " ".join(" ".join(lines).split())


# ----------------------------------------------------------------- the command, piped

class _NoNLU(MeaningNLU):
    def meaning(self, source):
        return "carry #"


STORY = """name: {name}
scene: two_cups
turns:
  - user: bring me that
    expect_kind: question
"""


@pytest.fixture()
def suite(tmp_path, monkeypatch):
    monkeypatch.setattr(cmd_test, "load_nlu_for", lambda model, threads, domain=None: _NoNLU())
    (tmp_path / "a_story_with_a_rather_long_file_name_for_the_report.yaml").write_text(
        STORY.format(name=LONG_NAME))
    return tmp_path


def test_piped_test_command_stays_within_80_columns_and_shows_no_progress(suite, capsys,
                                                                          monkeypatch):
    monkeypatch.setenv("COLUMNS", "80")
    main(["test", str(suite)])
    captured = capsys.readouterr()
    assert captured.err == ""  # not a terminal, no --progress: stderr stays quiet
    lines = captured.out.splitlines()
    assert lines and max(len(line) for line in lines) <= 80
    assert not BOX_CHARS & set(captured.out)
    assert lines[-1].startswith("1 stories: ")


def test_progress_flag_goes_to_stderr_and_leaves_stdout_alone(suite, capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "80")
    main(["test", str(suite)])
    quiet = capsys.readouterr()
    main(["test", str(suite), "--progress"])
    loud = capsys.readouterr()
    strip = [line for line in loud.out.splitlines() if " ms" not in line and " s" not in line]
    assert strip == [line for line in quiet.out.splitlines()
                     if " ms" not in line and " s" not in line]  # timings differ run to run
    assert "loading the NLU model (embedded minilm model)..." in loud.err
    assert "stories: 1/1 (100%)" in loud.err
