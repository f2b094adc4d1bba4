"""The training options, declared once: the `TrainOptions` dataclass is the CLI too.

Each field carries its command-line flag, help, group and checks in its metadata, so
`dialog-agent train --help` lists every option with its default, `options_from_args` builds
the dataclass from the parsed flags without a field-by-field copy, and `check_options` gives
API callers the same one-line errors as the CLI.
"""
from __future__ import annotations

import argparse
import typing
from dataclasses import MISSING, Field, dataclass, field, fields

from dialog_agent.flag_ranges import MAX_BEAMS, MAX_COUNT, MAX_SAMPLES, MAX_SEED, Ranged, cores, float_in, int_in

ARCHITECTURE = "scratch architecture"
OPTIMISATION = "optimisation"
VALIDATION = "validation"
FEED_FORWARD = ("relu", "gelu", "gated-gelu", "gated-silu")


# The most each numeric option may be; the least is its `at_least`, above 0 when `positive`,
# 1 for a count that may be unset (None), else 0. argparse refuses a value outside, naming
# the range (dialog_agent.flag_ranges), and `check_options` does the same for API callers.
AT_MOST: dict[str, int | float] = {
    "d_model": 8192, "d_ff": 65536, "num_heads": 256, "encoder_layers": 64, "decoder_layers": 64,
    "vocab_size": 1_000_000, "dropout": 0.9, "lr": 10.0, "weight_decay": 10.0, "batch_size": 65536,
    "warmup_steps": MAX_COUNT, "min_lr_ratio": 1.0, "epochs": 10_000.0, "max_steps": MAX_COUNT,
    "max_minutes": 10.0**6, "freeze_encoder_blocks": 64, "grad_clip": 10.0**6,
    "eval_every": MAX_COUNT, "eval_samples": MAX_SAMPLES, "eval_beams": MAX_BEAMS, "seed": MAX_SEED,
    "limit_train": MAX_COUNT, "max_source_tokens": 4096, "max_target_tokens": 4096,
    "threads": cores(),
}


class TrainError(ValueError):
    """A training run that cannot start (bad option, checkpoint, or data)."""


def option(default=MISSING, help: str | None = None, *, flag: str | None = None,
           group: str | None = None, choices: tuple[str, ...] | None = None,
           allowed: tuple[str, ...] | None = None, at_least: int | None = None,
           why: str | None = None, positive: bool = False) -> Field:
    """A `TrainOptions` field and how the CLI shows and checks it.

    `choices` are enforced by argparse; `allowed`, `at_least` (with `why` in the message) and
    `positive` by `check_options`, so a wrong value is one line naming the flag.
    """
    metadata = {"help": help, "flag": flag, "group": group, "choices": choices, "allowed": allowed,
                "at_least": at_least, "why": why, "positive": positive}
    return field(default=default, metadata=metadata)


@dataclass
class TrainOptions:
    data: str = option(help="dataset directory (train.jsonl, validation.jsonl)")
    out: str = option(help="output checkpoint directory")
    init: str = option("scratch", "'scratch' (compact config, own vocabulary) or a pretrained T5 "
                       "name/directory")
    target_field: str = option("meaning", "train on the short meaning (rendered by code) or the "
                               "full target", choices=("meaning", "target"))
    # None: from target_field ("no-labels" with meaning, "full" with target)
    model_input: str | None = option(None, "what the model reads: 'p | utterance' (default with "
                                     "meaning) or the full source 'p | labels | utterance' "
                                     "(default and required with --target-field target)",
                                     choices=("no-labels", "full"))
    # compact scratch architecture
    d_model: int = option(256, "hidden size", group=ARCHITECTURE, at_least=1)
    d_ff: int = option(1024, "feed-forward size", group=ARCHITECTURE, at_least=1)
    num_heads: int = option(4, "attention heads", flag="--heads", group=ARCHITECTURE, at_least=1)
    encoder_layers: int = option(4, "encoder blocks", group=ARCHITECTURE, at_least=1)
    decoder_layers: int = option(3, "decoder blocks", group=ARCHITECTURE, at_least=1)
    vocab_size: int = option(2000, "sentencepiece vocabulary size", group=ARCHITECTURE,
                             at_least=300, why="byte fallback needs 256 pieces")
    dropout: float = option(0.1, "dropout rate", group=ARCHITECTURE)
    feed_forward_proj: str = option("relu", "relu or gated-gelu", flag="--ff-proj",
                                    group=ARCHITECTURE, allowed=FEED_FORWARD)
    # optimisation
    optimizer: str = option("adamw", "optimizer", group=OPTIMISATION, choices=("adamw", "adam"))
    lr: float | None = option(None, "default 1e-3 scratch, 2.5e-4 pretrained", group=OPTIMISATION,
                              positive=True)
    weight_decay: float = option(0.01, "AdamW weight decay", group=OPTIMISATION)
    batch_size: int = option(32, "samples per step and process", group=OPTIMISATION, at_least=1)
    warmup_steps: int = option(300, "steps of linear warm-up", group=OPTIMISATION)
    schedule: str = option("cosine", "decay after the warm-up", group=OPTIMISATION,
                           choices=("cosine", "linear", "constant"))
    min_lr_ratio: float = option(0.05, "the decay's floor, as a share of --lr", group=OPTIMISATION)
    epochs: float = option(10.0, "passes over the training set (unless --max-steps)",
                           group=OPTIMISATION)
    max_steps: int | None = option(None, "optimizer steps (None: from --epochs)",
                                   group=OPTIMISATION)
    max_minutes: float | None = option(None, "training time budget", group=OPTIMISATION,
                                       positive=True)
    freeze_embeddings: bool = option(False, "do not train the shared embeddings",
                                     group=OPTIMISATION)
    freeze_encoder_blocks: int = option(0, "do not train the first N encoder blocks",
                                        group=OPTIMISATION)
    grad_clip: float = option(1.0, "gradient norm clip (0: none)", group=OPTIMISATION)
    # validation
    eval_every: int = option(500, "validate every N steps", group=VALIDATION, at_least=1)
    eval_samples: int = option(1000, "fixed validation subset size", group=VALIDATION, at_least=1)
    eval_beams: int = option(1, "beam size of the validation", group=VALIDATION, at_least=1)
    seed: int = option(0, "seed of the tokenizer, initialisation, batches and validation subset")
    limit_train: int | None = option(None, "use only the first N training samples")
    max_source_tokens: int = option(128, "source tokens kept per sample")
    max_target_tokens: int = option(64, "target tokens kept per sample")
    threads: int | None = option(None, "torch CPU threads")
    resume: bool = option(False, "continue the run saved in --out")
    progress: bool = option(True, "no progress bar (log file only)", flag="--no-progress")

    def __post_init__(self) -> None:
        if self.model_input is None:
            self.model_input = "no-labels" if self.target_field == "meaning" else "full"

    def resolved_lr(self) -> float:
        if self.lr is not None:
            return self.lr
        return 1e-3 if self.init == "scratch" else 2.5e-4


def paper_recipe(options: TrainOptions) -> TrainOptions:
    """Constantin et al., Sect. 3.2: Adam, lr 2.5e-4, batch 32, embeddings + 2 encoder blocks frozen."""
    options.optimizer = "adam"
    options.lr = 2.5e-4
    options.batch_size = 32
    options.weight_decay = 0.0
    options.freeze_embeddings = True
    options.freeze_encoder_blocks = 2
    options.schedule = "constant"
    options.warmup_steps = 0
    return options


def flag_of(item: Field) -> str:
    """The command-line flag of a field (`--d-model` for `d_model`, unless it names another)."""
    return item.metadata.get("flag") or "--" + item.name.replace("_", "-")


def _value_type(item: Field) -> type:
    """int, float, str or bool: the field's annotation without its `| None`."""
    hint = typing.get_type_hints(TrainOptions)[item.name]
    kinds = [kind for kind in typing.get_args(hint) if kind is not type(None)] or [hint]
    return kinds[0]


class OptionsHelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Defaults in the help, except on a `--no-X` flag, whose default (X on) reads backwards."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        if isinstance(action, argparse._StoreFalseAction):
            return action.help
        return super()._get_help_string(action)


def value_range(item: Field) -> Ranged | None:
    """The argparse type of a numeric field: its range (see AT_MOST); None for the others
    (and for a numeric field AT_MOST forgot, which tests/test_flag_ranges.py then names)."""
    kind, meta = _value_type(item), item.metadata
    if kind not in (int, float) or item.name not in AT_MOST:
        return None
    lo = meta["at_least"] if meta["at_least"] is not None else int(item.default is None)
    if kind is float:
        return float_in(0 if meta["positive"] else lo, AT_MOST[item.name], above=meta["positive"])
    return int_in(lo, AT_MOST[item.name], why=meta["why"] or "")


def add_option_arguments(parser: argparse.ArgumentParser) -> None:
    """One flag per `TrainOptions` field, in its group, with the field's default and help."""
    groups: dict[str, argparse._ArgumentGroup] = {}
    for item in fields(TrainOptions):
        meta = item.metadata
        group = meta["group"]
        target = parser if group is None else groups.setdefault(group, parser.add_argument_group(group))
        kind = _value_type(item)
        names = dict(dest=item.name, help=meta["help"])
        if kind is bool:
            action = "store_false" if item.default else "store_true"
            target.add_argument(flag_of(item), action=action, **names)
        elif item.default is MISSING:
            target.add_argument(flag_of(item), type=value_range(item) or kind, required=True,
                                metavar=flag_of(item)[2:].upper().replace("-", "_"), **names)
        else:
            metavar = None if meta["choices"] else flag_of(item)[2:].upper().replace("-", "_")
            target.add_argument(flag_of(item), type=value_range(item) or kind, default=item.default,
                                choices=meta["choices"], metavar=metavar, **names)


def options_from_args(args: argparse.Namespace) -> TrainOptions:
    """The options the parsed flags of `add_option_arguments` stand for."""
    return TrainOptions(**{item.name: getattr(args, item.name) for item in fields(TrainOptions)})


def check_options(options: TrainOptions) -> None:
    """Raise a `TrainError` naming the flag of the first option out of its range."""
    for item in fields(options):
        meta, value, flag = item.metadata, getattr(options, item.name), flag_of(item)
        if meta["at_least"] is not None and value < meta["at_least"]:
            why = f" ({meta['why']})" if meta["why"] else ""
            raise TrainError(f"{flag} must be at least {meta['at_least']}{why}")
        if meta["positive"] and value is not None and not value > 0:
            raise TrainError(f"{flag} must be positive")
        if item.name in AT_MOST and value is not None and not value <= AT_MOST[item.name]:
            raise TrainError(f"{flag} must be at most {AT_MOST[item.name]:g}")
        for values, show in ((meta["allowed"], str), (meta["choices"], repr)):
            if values and value not in values:
                names = ", ".join(show(v) for v in values[:-1]) + f" or {show(values[-1])}"
                raise TrainError(f"{flag} must be {names}, got {value!r}")
    if options.target_field == "target" and options.model_input == "no-labels":
        raise TrainError("--target-field target needs --model-input full "
                         "(the targets name the candidate labels)")
