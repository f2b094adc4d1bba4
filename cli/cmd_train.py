"""`dialog-agent train --data DIR --out DIR`: train the T5 NLU (see training/train.py)."""
from __future__ import annotations

import argparse

from cli.errors import CliError


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "train",
        help="train the T5 NLU on a generated dataset",
        description="Train T5 on DIR/train.jsonl, validate on DIR/validation.jsonl, keep the best "
        "checkpoint (safetensors + spiece.model + config.json + model_card.json) in --out.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    parser.add_argument("--data", required=True, help="dataset directory (train.jsonl, validation.jsonl)")
    parser.add_argument("--out", required=True, help="output checkpoint directory")
    parser.add_argument("--init", default="scratch",
                        help="'scratch' (compact config, own vocabulary) or a pretrained T5 name/directory")
    parser.add_argument("--target-field", choices=("meaning", "target"), default="meaning",
                        help="train on the short meaning (rendered by code) or the full target")
    parser.add_argument("--model-input", choices=("no-labels", "full"), default=None,
                        help="what the model reads: 'p | utterance' (default with meaning) or the full "
                        "source 'p | labels | utterance' (default and required with --target-field target)")
    parser.add_argument("--paper-recipe", action="store_true",
                        help="Adam, lr 2.5e-4, batch 32, embeddings + first two encoder blocks frozen")
    arch = parser.add_argument_group("scratch architecture")
    arch.add_argument("--d-model", type=int, default=256)
    arch.add_argument("--d-ff", type=int, default=1024)
    arch.add_argument("--heads", type=int, default=4)
    arch.add_argument("--encoder-layers", type=int, default=4)
    arch.add_argument("--decoder-layers", type=int, default=3)
    arch.add_argument("--vocab-size", type=int, default=2000)
    arch.add_argument("--dropout", type=float, default=0.1)
    arch.add_argument("--ff-proj", default="relu", help="relu or gated-gelu")
    opt = parser.add_argument_group("optimisation")
    opt.add_argument("--optimizer", choices=("adamw", "adam"), default="adamw")
    opt.add_argument("--lr", type=float, default=None, help="default 1e-3 scratch, 2.5e-4 pretrained")
    opt.add_argument("--weight-decay", type=float, default=0.01)
    opt.add_argument("--batch-size", type=int, default=32)
    opt.add_argument("--warmup-steps", type=int, default=300)
    opt.add_argument("--schedule", choices=("cosine", "linear", "constant"), default="cosine")
    opt.add_argument("--epochs", type=float, default=10.0)
    opt.add_argument("--max-steps", type=int, default=None)
    opt.add_argument("--max-minutes", type=float, default=None, help="training time budget")
    opt.add_argument("--freeze-embeddings", action="store_true")
    opt.add_argument("--freeze-encoder-blocks", type=int, default=0)
    val = parser.add_argument_group("validation")
    val.add_argument("--eval-every", type=int, default=500, help="validate every N steps")
    val.add_argument("--eval-samples", type=int, default=1000, help="fixed validation subset size")
    val.add_argument("--eval-beams", type=int, default=1)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--limit-train", type=int, default=None, help="use only the first N training samples")
    parser.add_argument("--threads", type=int, default=None, help="torch CPU threads")
    parser.add_argument("--resume", action="store_true", help="continue the run saved in --out")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar (log file only)")
    parser.set_defaults(func=run)


def _check(args) -> None:
    for name in ("d_model", "d_ff", "heads", "encoder_layers", "decoder_layers", "batch_size", "eval_every",
                 "eval_samples", "eval_beams"):
        if getattr(args, name) < 1:
            raise CliError(f"--{name.replace('_', '-')} must be at least 1")
    if args.vocab_size < 300:
        raise CliError("--vocab-size must be at least 300 (byte fallback needs 256 pieces)")
    if args.lr is not None and not args.lr > 0:
        raise CliError("--lr must be positive")
    if args.ff_proj not in ("relu", "gated-gelu", "gated-silu", "gelu"):
        raise CliError(f"--ff-proj must be relu, gelu, gated-gelu or gated-silu, got {args.ff_proj!r}")
    if args.max_minutes is not None and args.max_minutes <= 0:
        raise CliError("--max-minutes must be positive")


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
    _check(args)
    from rich.console import Console

    from dialog_agent.nlu.checkpoint import CheckpointError
    from training.data import DataError
    from training.train import TrainError, TrainOptions, paper_recipe, train

    options = TrainOptions(
        data=args.data, out=args.out, init=args.init, target_field=args.target_field,
        model_input=args.model_input or ("no-labels" if args.target_field == "meaning" else "full"),
        d_model=args.d_model, d_ff=args.d_ff, num_heads=args.heads, encoder_layers=args.encoder_layers,
        decoder_layers=args.decoder_layers, vocab_size=args.vocab_size, dropout=args.dropout,
        feed_forward_proj=args.ff_proj, optimizer=args.optimizer, lr=args.lr,
        weight_decay=args.weight_decay, batch_size=args.batch_size, warmup_steps=args.warmup_steps,
        schedule=args.schedule, epochs=args.epochs, max_steps=args.max_steps,
        max_minutes=args.max_minutes, freeze_embeddings=args.freeze_embeddings,
        freeze_encoder_blocks=args.freeze_encoder_blocks, eval_every=args.eval_every,
        eval_samples=args.eval_samples, eval_beams=args.eval_beams, seed=args.seed,
        limit_train=args.limit_train, threads=args.threads, resume=args.resume,
        progress=not args.no_progress,
    )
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
