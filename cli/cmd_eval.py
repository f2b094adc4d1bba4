"""`dialog-agent eval --model DIR --data DIR|FILE|PREFIX` (or `--source F --target F`): the
Table 4 metrics of Constantin et al. (2022) on a generated split, a JSONL of source/target
pairs, or their parallel `.source`/`.target` files."""
from __future__ import annotations

import json

from cli.domain_option import add_domain_option, load_domain_option, model_label
from cli.errors import CliError
from cli.progress import Progress, add_progress_option, status, wanted
from dialog_agent.flag_ranges import BEAMS, count, threads
from dialog_agent.nlu.precision import add_precision_flag
from dialog_agent.paths import MODEL_HELP


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "eval",
        help="evaluate an NLU checkpoint (complete / action / 1st / 2nd object accuracy)",
        description="Complete match, action, first and second object accuracy for all samples, "
        "pointing yes/no and API call/clarification, plus the number of malformed outputs.",
    )
    parser.add_argument("--model", default=None, metavar="DIR|NAME", help=MODEL_HELP)
    add_domain_option(parser, default_help="the model's own")
    parser.add_argument("--data", default=None,
                        help="dataset directory (uses --split), a JSONL file with source and target, "
                        "or a PREFIX of the paper's parallel files PREFIX.source / PREFIX.target")
    parser.add_argument("--source", default=None, help="parallel format: one source line per sample")
    parser.add_argument("--target", default=None, help="parallel format: the reference target on the same line")
    parser.add_argument("--split", default="validation", help="split file name inside a dataset directory")
    parser.add_argument("--beams", type=BEAMS, default=4, help="beam size (1 = greedy)")
    parser.add_argument("--limit", type=count(), default=None, help="evaluate the first N samples only")
    parser.add_argument("--json", action="store_true", help="print the metrics as JSON")
    parser.add_argument("--json-out", default=None, help="also write the metrics as JSON to this file")
    parser.add_argument("--threads", type=threads(), default=2, help="torch CPU threads")
    parser.add_argument("--no-fit-checks", action="store_true",
                        help="take the best hypothesis that parses, without the fit re-ranking and "
                        "whole-phrase mending (dialog_agent/nlu/consistency.py): to measure what they add")
    add_precision_flag(parser)
    add_progress_option(parser)
    parser.set_defaults(func=run)


def run(args) -> int:
    if args.beams < 1:
        raise CliError("--beams must be at least 1")
    if args.limit is not None and args.limit < 1:
        raise CliError("--limit must be at least 1")
    import torch
    from rich.console import Console

    from dialog_agent.nlu.errors import CheckpointError
    from dialog_agent.nlu.loading import load_nlu
    from training.data import DataError
    from training.eval_data import load_eval_set
    from training.evaluate import evaluate, report_table

    torch.set_num_threads(args.threads)
    show = wanted(args.progress)
    bar: Progress | None = None

    def progress(done: int, total: int) -> None:
        nonlocal bar
        if bar is None:
            bar = Progress("eval", total, show, unit="samples")
        bar.advance(done - bar.done)

    try:
        with status(f"loading the NLU model ({model_label(args.model, args.domain)})...", show):
            nlu = load_nlu(args.model, args.encoder_precision, domain=load_domain_option(args.domain)
                           if args.domain is not None else None)
        data = load_eval_set(args.data, source=args.source, target=args.target, split=args.split,
                             limit=args.limit)
        if args.no_fit_checks:
            nlu.fit_checks = False
        try:
            report, info = evaluate(nlu, data, num_beams=args.beams,
                                    progress=progress if show else None)
        finally:
            if bar is not None:
                bar.close()
    except (CheckpointError, DataError) as error:
        raise CliError(str(error)) from None
    info["fit_checks"] = nlu.fit_checks
    result = {**report.as_dict(), "run": info, "model": model_label(args.model, args.domain)}
    if args.json_out:
        with open(args.json_out, "w", encoding="utf-8") as handle:
            json.dump(result, handle, indent=2)
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    console = Console()
    ranking = "" if nlu.fit_checks else ", no fit checks"
    console.print(report_table(report, f"NLU {model_label(args.model, args.domain)} on {info['file']} (beam {args.beams}{ranking})"))
    console.print(
        f"malformed outputs: {report.malformed} of {report.total}; "
        f"{info['seconds']} s ({1000 * info['seconds'] / max(info['samples'], 1):.1f} ms/sample)"
    )
    if report.off_grammar_references:
        console.print(f"references outside the target grammar: {report.off_grammar_references} "
                      "(scored as written: verb = first word, objects = the comma-separated rest)")
    return 0
