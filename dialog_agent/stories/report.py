"""The pass/fail report of `dialog-agent test`: readable at 80 columns, on a terminal or piped.

One row per story (result, story id and name, turns, time), then, for every story that did
not pass, why and its transcript: what the user said, what the robot answered and which
expectation broke. The transcript is the quickest way to tell a wrong model output from a
wrong story.

On a terminal the rows are a rich table that never grows wider than the terminal (cells are
cut with an ellipsis; the long "why" lines go below the table, where they can wrap). Piped
into a file or another program the report is plain text lines, none longer than the width
(COLUMNS, else 80), without box characters or colour codes, so `grep FAIL` works. Story
names, paths, utterances and replies come from files and a model: every control character
in them is shown escaped (`\x1b`), never sent to the terminal (clear screen, OSC-8 links).
"""
from __future__ import annotations

import textwrap
from typing import Sequence

from rich.console import Console
from rich.table import Table
from rich.text import Text

from dialog_agent.escaped_text import clean
from dialog_agent.stories.results import ERROR, FAILED, PASSED, StoryResult

STATUS_STYLE = {PASSED: ("PASS", "bold green"), FAILED: ("FAIL", "bold red"),
                ERROR: ("ERROR", "bold magenta")}
INDENT = "      "  # under a row: past "ERROR "
MIN_WIDTH = 40  # narrower than this, lines are still cut at this width
TABLE_FIXED = 31  # the table's borders, padding and result/turns/time columns


def summary_line(results: Sequence[StoryResult]) -> str:
    passed = sum(r.status == PASSED for r in results)
    failed = sum(r.status == FAILED for r in results)
    errors = sum(r.status == ERROR for r in results)
    seconds = sum(r.seconds for r in results)
    return (f"{len(results)} stories: {passed} passed, {failed} failed, {errors} errors "
            f"in {seconds:.2f} s")


def _turns(result: StoryResult) -> int:
    return len(result.story.turns) if result.story is not None else 0


def _cut(text: str, width: int) -> str:
    """`text` in at most `width` characters ("..." marks a cut)."""
    return text if len(text) <= width else text[: max(0, width - 3)] + "..."


def _wrapped(text: str, width: int, indent: str) -> list[str]:
    """Wrap one paragraph under `indent`; words longer than the line are broken."""
    return textwrap.wrap(text, width=width, initial_indent=indent, subsequent_indent=indent + "  ",
                         break_long_words=True, break_on_hyphens=False) or [indent.rstrip()]


def _transcript_lines(result: StoryResult, width: int, indent: str) -> list[str]:
    """The transcript, each line wrapped under its own indentation."""
    lines = []
    for line in result.transcript().splitlines():
        line = clean(line)
        body = line.lstrip()
        lines.extend(_wrapped(body, width, indent + " " * (len(line) - len(body))))
    return lines


def plain_lines(results: Sequence[StoryResult], width: int = 80) -> list[str]:
    """The whole report as plain text lines, each at most `width` characters."""
    width = max(MIN_WIDTH, width)
    id_width = min(max((len(clean(r.test_id)) for r in results), default=5), width // 2)
    lines = ["dialog stories",
             _cut(f"{'result':<6} {'story':<{id_width}} turns {'time':>7}  name", width)]
    for result in results:
        label = STATUS_STYLE[result.status][0]
        row = (f"{label:<6} {_cut(clean(result.test_id), id_width):<{id_width}} "
               f"{_turns(result):>5} {result.seconds * 1000:>4.0f} ms")
        if result.name and result.name != result.test_id:
            row += "  " + clean(result.name)
        lines.append(_cut(row, width))
    for result in results:
        if result.passed:
            continue
        lines.append("")
        lines.extend(_wrapped(f"{STATUS_STYLE[result.status][0]} {clean(result.test_id)}: "
                              f"{clean(result.path)}", width, ""))
        lines.extend(_wrapped(clean(result.message()), width, INDENT))
        lines.extend(_transcript_lines(result, width, INDENT))
    lines.append(summary_line(results))
    return [line[:width] for line in lines]


def results_table(results: Sequence[StoryResult], width: int = 80) -> Table:
    """The rich table for a terminal `width` wide: story names are cut (never folded over
    many lines), and the short columns always keep their room."""
    story_width = max(MIN_WIDTH, width) - TABLE_FIXED
    table = Table(title="dialog stories", title_justify="left", expand=False)
    table.add_column("result", no_wrap=True, min_width=5)
    table.add_column("story", no_wrap=True, overflow="ellipsis", max_width=story_width)
    table.add_column("turns", justify="right", no_wrap=True, min_width=5)
    table.add_column("time", justify="right", no_wrap=True, min_width=7)
    for result in results:
        label, style = STATUS_STYLE[result.status]
        story = Text(clean(result.test_id), style="bold" if not result.passed else "")
        if result.name and result.name != result.test_id:
            story.append("\n" + _cut(clean(result.name), story_width), style="dim")
        table.add_row(Text(label, style=style), story, str(_turns(result)),
                      f"{result.seconds * 1000:.0f} ms")
    return table


def print_report(results: Sequence[StoryResult], console: Console | None = None,
                 plain: bool | None = None) -> None:
    """Print the report; `plain` defaults to "the console is not a terminal"."""
    console = console or Console()
    if console.is_terminal if plain is None else not plain:
        _print_rich(results, console)
        return
    for line in plain_lines(results, console.width):
        console.print(line, markup=False, highlight=False, soft_wrap=True)


def _print_rich(results: Sequence[StoryResult], console: Console) -> None:
    console.print(results_table(results, console.width))
    for result in results:
        if result.passed:
            continue
        label, style = STATUS_STYLE[result.status]
        console.rule(Text(f"{clean(result.test_id)}: {clean(result.path)}", style="bold"),
                     align="left")
        console.print(Text(f"{label} ", style=style) + Text(clean(result.message())))
        for line in _transcript_lines(result, max(MIN_WIDTH, console.width), ""):
            console.print(Text(line, style="red" if line.startswith("FAIL") else ""),
                          soft_wrap=True)
    style = "bold green" if all(r.passed for r in results) else "bold red"
    console.print(Text(summary_line(results), style=style))


def print_quiet(results: Sequence[StoryResult], console: Console) -> None:
    """`test -q`: one (wrapped) line per story that did not pass, then the summary."""
    plain = not console.is_terminal
    for result in results:
        if result.passed:
            continue
        label, style = STATUS_STYLE[result.status]
        text = f"{label} {clean(result.path)}: {clean(result.message())}"
        if plain:
            for line in _wrapped(text, max(MIN_WIDTH, console.width), ""):
                console.print(line, markup=False, highlight=False, soft_wrap=True)
        else:
            console.print(Text(label, style=style) + Text(text[len(label):]), overflow="fold")
    console.print(summary_line(results), highlight=False, soft_wrap=plain)
