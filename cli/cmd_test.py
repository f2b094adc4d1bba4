"""`dialog-agent test PATH...`: run dialog stories and print a pass/fail report.

Stories are the dialog tests of this project (see `dialog_agent/stories/loader.py` for the
format). The exit code is 0 only when every story passed, so CI can call it directly;
`--junit FILE` writes the results as JUnit XML for a CI test page.
"""
from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from cli.errors import CliError
from cli.progress import Progress, add_progress_option, status, wanted
from dialog_agent.clarifiers import CLARIFIER_KINDS
from dialog_agent.flag_ranges import threads
from dialog_agent.paths import MODEL_HELP, model_name

DEFAULT_STORIES = Path(__file__).resolve().parents[1] / "stories"


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "test",
        help="run dialog stories (YAML) and report pass/fail",
        description="Run dialog stories: scripted conversations with expected replies. "
        "Exits non-zero when any story fails.",
    )
    parser.add_argument("paths", nargs="*", metavar="PATH",
                        help="story files or directories (default: the shipped stories/)")
    parser.add_argument("--model", default=None, metavar="DIR|NAME", help=MODEL_HELP)
    parser.add_argument("--junit", metavar="FILE", help="also write the results as JUnit XML")
    parser.add_argument("--clarifier", choices=CLARIFIER_KINDS,
                        help="use this clarifier for every story (default: each story's config)")
    parser.add_argument("--threads", type=threads(), default=1, metavar="N",
                        help="CPU threads of the NLU (default 1: one short sentence at a time "
                        "decodes fastest on one thread)")
    parser.add_argument("-q", "--quiet", action="store_true",
                        help="print only failures and the summary line")
    add_progress_option(parser)
    parser.set_defaults(func=run)


def load_nlu_for(model_dir: str | None, threads: int = 1) -> Any:
    """The NLU the stories run against; a missing or broken model is a one-line error."""
    from dialog_agent.nlu.loading import load_nlu
    from dialog_agent.nlu.threads import set_threads

    set_threads(threads)
    try:
        return load_nlu(model_dir)
    except (OSError, ValueError) as error:
        where = model_name(model_dir)
        raise CliError(f"cannot load the NLU model ({where}): {error}") from None


def run(args: argparse.Namespace) -> int:
    from rich.console import Console

    from dialog_agent.stories.junit import write_junit
    from dialog_agent.stories.loader import StoryError, find_story_files, load_story
    from dialog_agent.stories.report import print_quiet, print_report
    from dialog_agent.stories.runner import default_clarifier_factory, load_error_result

    paths = args.paths or [DEFAULT_STORIES]
    try:
        files = find_story_files(paths)
    except StoryError as error:
        raise CliError(str(error)) from None
    if not files:
        raise CliError(f"no story files (*.yaml, *.yml) under {', '.join(map(str, paths))}")

    stories, results = [], []
    for path in files:
        try:
            stories.append(load_story(path))
        except StoryError as error:
            results.append(load_error_result(path, str(error)))
    show_progress = wanted(args.progress)
    nlu = None
    if stories:
        with status(f"loading the NLU model ({model_name(args.model)})...", show_progress):
            nlu = load_nlu_for(args.model, args.threads)
    factory = default_clarifier_factory()
    if args.clarifier:
        forced = args.clarifier
        base = factory
        factory = lambda _kind: base(forced)  # noqa: E731 - one-line override
    console = Console()
    results.extend(_run_all(stories, nlu, factory, show_progress))
    results.sort(key=lambda r: str(r.path))

    if args.quiet:
        print_quiet(results, console)
    else:
        print_report(results, console)
    if args.junit:
        try:
            written = write_junit(results, args.junit)
        except OSError as error:
            raise CliError(f"--junit {args.junit}: cannot write ({error.strerror or error})") from None
        console.print(f"JUnit XML: {written}", highlight=False)
    return 0 if all(result.passed for result in results) else 1


def _run_all(stories: list, nlu: Any, factory: Any, show_progress: bool) -> list:
    """Run the stories, with a progress bar on stderr when wanted (a real model on a busy
    CPU takes a while; stdout keeps only the report)."""
    from dialog_agent.stories.runner import run_story

    results = []
    with Progress("stories", len(stories), show_progress) as progress:
        for story in stories:
            progress.advance(0, note=story.test_id)
            results.append(run_story(story, nlu, factory))
            progress.advance()
    return results
