"""The pass/fail report of `dialog-agent test`, printed with rich.

A table with one row per story, then, for every story that did not pass, its transcript:
what the user said, what the robot answered and which expectation broke. The transcript is
the quickest way to tell a wrong model output from a wrong story.
"""
from __future__ import annotations

from typing import Sequence

from rich.console import Console
from rich.table import Table
from rich.text import Text

from dialog_agent.stories.results import ERROR, FAILED, PASSED, StoryResult

STATUS_STYLE = {PASSED: ("PASS", "bold green"), FAILED: ("FAIL", "bold red"),
                ERROR: ("ERROR", "bold magenta")}


def summary_line(results: Sequence[StoryResult]) -> str:
    passed = sum(r.status == PASSED for r in results)
    failed = sum(r.status == FAILED for r in results)
    errors = sum(r.status == ERROR for r in results)
    seconds = sum(r.seconds for r in results)
    return (f"{len(results)} stories: {passed} passed, {failed} failed, {errors} errors "
            f"in {seconds:.2f} s")


def print_report(results: Sequence[StoryResult], console: Console | None = None) -> None:
    console = console or Console()
    table = Table(title="dialog stories", show_lines=False, expand=False)
    table.add_column("result", no_wrap=True)
    table.add_column("story", no_wrap=True)
    table.add_column("name")
    table.add_column("turns", justify="right")
    table.add_column("time", justify="right", no_wrap=True)
    table.add_column("detail", overflow="fold")
    for result in results:
        label, style = STATUS_STYLE[result.status]
        turns = len(result.story.turns) if result.story is not None else 0
        table.add_row(Text(label, style=style), result.test_id, result.name, str(turns),
                      f"{result.seconds * 1000:.0f} ms", result.message())
    console.print(table)
    for result in results:
        if result.status != PASSED and result.outcomes:
            console.rule(f"[bold]{result.test_id}[/]: {result.path}")
            console.print(Text(result.transcript()))
    style = "bold green" if all(r.passed for r in results) else "bold red"
    console.print(Text(summary_line(results), style=style))
