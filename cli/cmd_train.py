"""`dialog-agent train --kind minilm|t5 --data DIR --out DIR`: the one trainer of both NLU kinds
(training/train_minilm.py: the default MiniLM pointer decoder; training/train.py: the scratch T5).

The flags are the fields of `training.options.TrainOptions` (one place for each option, its
default, help and checks); only `--paper-recipe`, a preset of several of them, is added here.
"""
from __future__ import annotations

from cli.errors import CliError
from training.options import (OptionsHelpFormatter, TrainError, add_option_arguments, check_options,
                              options_from_args, paper_recipe)


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "train",
        help="train an NLU (MiniLM pointer decoder or scratch T5) on a generated dataset",
        description="Train on DIR/train.jsonl, validate on DIR/validation.jsonl, keep the best model in "
        "--out: --kind minilm (default) a pointer decoder on the frozen MiniLM encoder (config.json + "
        "decoder.safetensors + model_card.json), --kind t5 a T5 checkpoint (safetensors + spiece.model + "
        "config.json + model_card.json).",
        formatter_class=OptionsHelpFormatter,
    )
    add_option_arguments(parser)
    parser.add_argument("--paper-recipe", action="store_true",
                        help="--kind t5: Adam, lr 2.5e-4, batch 32, embeddings + first two encoder blocks frozen")
    parser.set_defaults(func=run)


def _terminate_like_ctrl_c() -> None:
    """`kill PID` (SIGTERM) saves the run like Ctrl-C does, so a stopped job can --resume."""
    import signal

    def handler(signum, frame):
        raise KeyboardInterrupt

    try:
        signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not the main thread (embedded use): leave signals alone
        pass


def run(args) -> int:
    options = options_from_args(args)
    try:
        check_options(options)
    except TrainError as error:
        raise CliError(str(error)) from None
    if args.paper_recipe and options.kind != "t5":
        raise CliError("--paper-recipe is an option of --kind t5 only")
    if options.kind == "minilm":
        return _train_minilm(options)
    _check_t5_domain(options)
    from rich.console import Console

    from dialog_agent.nlu.errors import CheckpointError
    from training.data import DataError
    from training.train import train

    if args.paper_recipe:
        options = paper_recipe(options)
    console = Console(stderr=True)
    _terminate_like_ctrl_c()
    try:
        card = train(options, console=console)
    except (DataError, TrainError, CheckpointError) as error:
        raise CliError(str(error)) from None
    except KeyboardInterrupt:
        console.print(f"interrupted: state saved in {args.out}/train_state (continue with --resume)")
        return 130
    if not card.get("main_process", True):
        return 0  # under torchrun / accelerate launch only the main process reports
    metrics = card.get("metrics", {})
    console.print(
        f"done ({card.get('stop_reason')}): best validation complete match "
        f"{metrics.get('validation_subset_complete')}% at step {card.get('step')}, checkpoint in {args.out}"
    )
    return 0


def _check_t5_domain(options) -> None:
    """--kind t5 writes the kitchen's API (its constrained decoding spells the kitchen's verb
    classes, and its card names no domain), so a run for another domain, asked for or named
    by the dataset, is refused before training rather than read as the kitchen's later."""
    from dialog_agent.domains import domain_reference
    from training.train_minilm import training_domain

    try:
        domain = training_domain(options)
    except TrainError as error:
        raise CliError(str(error)) from None
    if domain_reference(domain) is not None:
        raise CliError(f"--kind t5 trains for the kitchen domain only (its constrained decoding "
                       f"knows the kitchen's verbs), not {domain.name}: train --kind minilm for it")


def _train_minilm(options) -> int:
    from training.data import DataError
    from training.options import command_line
    from training.train_minilm import train

    try:
        train(options, command_line(options))  # reports its progress and the model written
    except (DataError, TrainError, ValueError, OSError) as error:
        raise CliError(str(error)) from None
    return 0
