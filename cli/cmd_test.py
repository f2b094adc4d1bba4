"""`dialog-agent test PATH...`: run dialog stories and print a pass/fail report.

Stories are the dialog tests of this project (see `dialog_agent/stories/loader.py` for the
format). The exit code is 0 only when every story passed, so CI can call it directly;
`--junit FILE` writes the results as JUnit XML for a CI test page.
"""
from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from cli.domain_option import add_domain_option, load_domain_option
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
    add_domain_option(parser, default_help="each story's own (its domain: key), else kitchen; "
                      "without --model each domain runs on its own model")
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


def load_nlu_for(model_dir: str | None, threads: int = 1, domain: Any = None) -> Any:
    """The NLU the stories run against (of `domain` when no model is named); a missing or
    broken model is a one-line error."""
    from dialog_agent.nlu.loading import load_nlu
    from dialog_agent.nlu.threads import set_threads

    set_threads(threads)
    try:
        return load_nlu(model_dir, domain=domain)
    except (OSError, ValueError) as error:
        where = model_name(model_dir) if model_dir is not None or domain is None else f"the {domain.name} model"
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

    chosen = load_domain_option(args.domain) if args.domain is not None else None
    stories, results = [], []
    default_domain = chosen if chosen is not None or args.model is None else _model_domain(args.model)
    for path in files:
        try:
            stories.append(load_story(path, default_domain))
        except StoryError as error:
            results.append(load_error_result(path, str(error)))
    show_progress = wanted(args.progress)
    loaded: dict[Any, Any] = {}

    def nlu_for(story: Any) -> Any:
        """One NLU per domain (one for all with --model), loaded when first needed."""
        domain = chosen if args.model is not None else (story.domain or chosen)
        key = None if args.model is not None else (domain.path if domain is not None else None)
        if key not in loaded:
            what = model_name(args.model) if args.model is not None or domain is None else f"{domain.name} model"
            with status(f"loading the NLU model ({what})...", show_progress):
                loaded[key] = load_nlu_for(args.model, args.threads, domain)
        return loaded[key]

    def factory_for(nlu: Any) -> Any:
        factory = default_clarifier_factory(getattr(nlu, "domain", None))
        if args.clarifier:
            forced = args.clarifier
            return lambda _kind: factory(forced)
        return factory

    console = Console()
    results.extend(_run_all(stories, nlu_for, factory_for, show_progress))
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


def _model_domain(model: str) -> Any:
    """The domain of `--model`, read from its card before its weights: the stories that name
    no domain are checked against it (a model of another domain has other verbs and labels)."""
    from dialog_agent.nlu.errors import CheckpointError
    from dialog_agent.nlu.loading import served_domain

    try:
        return served_domain(model)
    except CheckpointError as error:
        raise CliError(f"cannot load the NLU model ({model_name(model)}): {error}") from None


def _run_all(stories: list, nlu_for: Any, factory_for: Any, show_progress: bool) -> list:
    """Run the stories, each on the NLU of its domain, with a progress bar on stderr when
    wanted (a real model on a busy CPU takes a while; stdout keeps only the report)."""
    from dialog_agent.stories.runner import run_story

    results = []
    factories: dict[int, Any] = {}
    with Progress("stories", len(stories), show_progress) as progress:
        for story in stories:
            progress.advance(0, note=story.test_id)
            nlu = nlu_for(story)
            factory = factories.setdefault(id(nlu), factory_for(nlu))
            results.append(run_story(story, nlu, factory))
            progress.advance()
    return results
