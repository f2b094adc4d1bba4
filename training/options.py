"""The training options of both model kinds, declared once: the `TrainOptions` dataclass is the CLI too.

Each field carries its command-line flag, help, group, checks and the model kinds it applies
to (`--kind minilm`, the default NLU's pointer decoder on the frozen encoder; `--kind t5`, the
scratch T5) in its metadata, so `dialog-agent train --help` lists every option with its
default, `options_from_args` builds the dataclass from the parsed flags without a
field-by-field copy, and `check_options` gives API callers the same one-line errors as the
CLI. Where the two kinds want different defaults the field defaults to None and
`KIND_DEFAULTS` fills it in.
"""
from __future__ import annotations

import argparse
import typing
from dataclasses import MISSING, Field, dataclass, field, fields

from dialog_agent.flag_ranges import MAX_BEAMS, MAX_COUNT, MAX_SAMPLES, MAX_SEED, Ranged, cores, float_in, int_in

KINDS = ("minilm", "t5")
ARCHITECTURE = "architecture"
MINILM = "minilm pointer decoder (--kind minilm)"
OPTIMISATION = "optimisation"
VALIDATION = "validation"
FEED_FORWARD = ("relu", "gelu", "gated-gelu", "gated-silu")
T5_ONLY = ("t5",)
MINILM_ONLY = ("minilm",)
# Per kind, the defaults of the fields that default to None (None there: no limit / torch's own).
KIND_DEFAULTS = {
    "minilm": {"batch_size": 128, "decoder_layers": 2, "eval_samples": 600, "eval_beams": 4,
               "max_minutes": 30.0, "threads": 1},
    "t5": {"batch_size": 32, "decoder_layers": 3, "eval_samples": 1000, "eval_beams": 1,
           "max_minutes": None, "threads": None},
}


# The most each numeric option may be; the least is its `at_least`, above 0 when `positive`,
# 1 for a count that may be unset (None), else 0. argparse refuses a value outside, naming
# the range (dialog_agent.flag_ranges), and `check_options` does the same for API callers.
AT_MOST: dict[str, int | float] = {
    "d_model": 8192, "d_ff": 65536, "num_heads": 256, "encoder_layers": 64, "decoder_layers": 64,
    "vocab_size": 1_000_000, "dropout": 0.9, "lr": 10.0, "weight_decay": 10.0, "batch_size": 65536,
    "warmup_steps": MAX_COUNT, "min_lr_ratio": 1.0, "epochs": 10_000.0, "max_steps": MAX_COUNT,
    "max_minutes": 10.0**6, "freeze_encoder_blocks": 64, "adapter_layers": 64, "grad_clip": 10.0**6,
    "eval_every": MAX_COUNT, "eval_samples": MAX_SAMPLES, "eval_beams": MAX_BEAMS, "seed": MAX_SEED,
    "limit_train": MAX_COUNT, "max_source_tokens": 4096, "max_target_tokens": 4096,
    "threads": cores(),
}


class TrainError(ValueError):
    """A training run that cannot start (bad option, checkpoint, or data)."""


def option(default=MISSING, help: str | None = None, *, flag: str | None = None,
           group: str | None = None, choices: tuple[str, ...] | None = None,
           allowed: tuple[str, ...] | None = None, at_least: int | None = None,
           why: str | None = None, positive: bool = False, kinds: tuple[str, ...] = KINDS) -> Field:
    """A `TrainOptions` field and how the CLI shows and checks it.

    `choices` are enforced by argparse; `allowed`, `at_least` (with `why` in the message),
    `positive` and `kinds` (the model kinds that read it: setting it for another is an
    error, not a silent no-op) by `check_options`, so a wrong value is one line naming the flag.
    """
    metadata = {"help": help, "flag": flag, "group": group, "choices": choices, "allowed": allowed,
                "at_least": at_least, "why": why, "positive": positive, "kinds": kinds}
    return field(default=default, metadata=metadata)


@dataclass
class TrainOptions:
    data: str = option(help="dataset directory (train.jsonl, validation.jsonl)")
    out: str = option(help="output model directory")
    domain: str | None = option(None, "the robot's domain: a shipped one or a domain file; its skills are "
                                "the decoder's verbs and it is copied into --out (default: the domain "
                                "the dataset's meta.json names, else kitchen)", kinds=MINILM_ONLY)
    kind: str = option("minilm", "the model kind: 'minilm' (frozen MiniLM encoder + pointer decoder, "
                       "the default NLU) or 't5' (compact T5 from scratch, or a fine-tuned pretrained T5)",
                       choices=KINDS)
    init: str = option("scratch", "'scratch' (compact config, own vocabulary) or a pretrained T5 "
                       "name/directory", kinds=T5_ONLY)
    target_field: str = option("meaning", "train on the short meaning (rendered by code) or the "
                               "full target", choices=("meaning", "target"), kinds=T5_ONLY)
    # None: from target_field ("no-labels" with meaning, "full" with target)
    model_input: str | None = option(None, "what the model reads: 'p | utterance' (default with "
                                     "meaning) or the full source 'p | labels | utterance' "
                                     "(default and required with --target-field target)",
                                     choices=("no-labels", "full"), kinds=T5_ONLY)
    # architecture (of the scratch T5, or of the pointer decoder)
    d_model: int = option(256, "hidden size", group=ARCHITECTURE, at_least=1)
    d_ff: int = option(1024, "feed-forward size", group=ARCHITECTURE, at_least=1)
    num_heads: int = option(4, "attention heads", flag="--heads", group=ARCHITECTURE, at_least=1)
    encoder_layers: int = option(4, "encoder blocks", group=ARCHITECTURE, at_least=1, kinds=T5_ONLY)
    decoder_layers: int | None = option(None, "decoder blocks (default 2 minilm, 3 t5)",
                                        group=ARCHITECTURE, at_least=1)
    vocab_size: int = option(2000, "sentencepiece vocabulary size", group=ARCHITECTURE,
                             at_least=300, why="byte fallback needs 256 pieces", kinds=T5_ONLY)
    dropout: float = option(0.1, "dropout rate", group=ARCHITECTURE)
    feed_forward_proj: str = option("relu", "relu or gated-gelu", flag="--ff-proj",
                                    group=ARCHITECTURE, allowed=FEED_FORWARD, kinds=T5_ONLY)
    # the pointer decoder on the frozen encoder
    feature_layers: str = option("3,6", "MiniLM hidden layers to concatenate (0 = embeddings)",
                                 group=MINILM, kinds=MINILM_ONLY)
    adapter_layers: int = option(1, "adapter blocks over the encoder features", group=MINILM,
                                 kinds=MINILM_ONLY)
    cache_dir: str = option("/tmp/minilm-cache", "feature cache directory", group=MINILM,
                            kinds=MINILM_ONLY)
    cached_only: bool = option(False, "train on the training chunks already cached (do not encode "
                               "the rest); chunks finished meanwhile by another process join at each "
                               "epoch", group=MINILM, kinds=MINILM_ONLY)
    train_chunks: str | None = option(None, "train on these cache chunks only, e.g. 0-23,25 (each "
                                      "2,048 samples of a fixed shuffle)", group=MINILM, kinds=MINILM_ONLY)
    cache_only: str | None = option(None, "only encode training chunk K, K+N, K+2N, ... (run N such "
                                    "processes side by side) and exit; K/N", group=MINILM,
                                    kinds=MINILM_ONLY)
    # optimisation
    optimizer: str = option("adamw", "optimizer", group=OPTIMISATION, choices=("adamw", "adam"),
                            kinds=T5_ONLY)
    lr: float | None = option(None, "default 1e-3 scratch T5 and minilm, 2.5e-4 pretrained T5",
                              group=OPTIMISATION, positive=True)
    weight_decay: float = option(0.01, "AdamW weight decay", group=OPTIMISATION)
    batch_size: int | None = option(None, "samples per step and process (default 128 minilm, 32 t5)",
                                    group=OPTIMISATION, at_least=1)
    warmup_steps: int = option(300, "steps of linear warm-up", group=OPTIMISATION)
    schedule: str = option("cosine", "decay after the warm-up", group=OPTIMISATION,
                           choices=("cosine", "linear", "constant"), kinds=T5_ONLY)
    min_lr_ratio: float = option(0.05, "the decay's floor, as a share of --lr", group=OPTIMISATION)
    epochs: float = option(10.0, "passes over the training set (unless --max-steps)",
                           group=OPTIMISATION, kinds=T5_ONLY)
    max_steps: int | None = option(None, "optimizer steps (None: from --epochs, or the time budget)",
                                   group=OPTIMISATION)
    max_minutes: float | None = option(None, "training time budget (default 30 minilm, none t5)",
                                       group=OPTIMISATION, positive=True)
    freeze_embeddings: bool = option(False, "do not train the shared embeddings",
                                     group=OPTIMISATION, kinds=T5_ONLY)
    freeze_encoder_blocks: int = option(0, "do not train the first N encoder blocks",
                                        group=OPTIMISATION, kinds=T5_ONLY)
    grad_clip: float = option(1.0, "gradient norm clip (0: none)", group=OPTIMISATION)
    # validation
    eval_every: int = option(500, "validate every N steps", group=VALIDATION, at_least=1)
    eval_samples: int | None = option(None, "fixed validation subset size (default 600 minilm, 1000 t5)",
                                      group=VALIDATION, at_least=1)
    eval_beams: int | None = option(None, "beam size of the validation (default 4 minilm, 1 t5)",
                                    group=VALIDATION, at_least=1)
    seed: int = option(0, "seed of the tokenizer, initialisation, batches and validation subset")
    limit_train: int | None = option(None, "use only the first N training samples", kinds=T5_ONLY)
    max_source_tokens: int = option(128, "source tokens kept per sample", kinds=T5_ONLY)
    max_target_tokens: int = option(64, "target tokens kept per sample", kinds=T5_ONLY)
    threads: int | None = option(None, "torch CPU threads (default 1 minilm, torch's own t5)")
    resume: bool = option(False, "continue the run saved in --out", kinds=T5_ONLY)
    progress: bool = option(True, "no progress bar (log file only)", flag="--no-progress")

    def __post_init__(self) -> None:
        if self.model_input is None and self.kind == "t5":  # the pointer decoder reads no labels
            self.model_input = "no-labels" if self.target_field == "meaning" else "full"
        for name, default in KIND_DEFAULTS.get(self.kind, {}).items():
            if getattr(self, name) is None:
                setattr(self, name, default)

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


def recorded_options(options: TrainOptions) -> dict:
    """The options a model card records: those its kind reads (the progress bar aside)."""
    return {item.name: getattr(options, item.name) for item in fields(options)
            if options.kind in item.metadata["kinds"] and item.name != "progress"}


def command_line(options: TrainOptions) -> str:
    """`dialog-agent train ...` with the flags that differ from their defaults: what rebuilds
    the run, whatever way it was started (CLI, API, torchrun)."""
    import shlex

    parts = ["dialog-agent", "train", "--kind", options.kind, "--data", str(options.data), "--out", str(options.out)]
    resolved = TrainOptions(data=options.data, out=options.out, kind=options.kind)
    for item in fields(options):
        value = getattr(options, item.name)
        if item.name in ("kind", "data", "out") or value == getattr(resolved, item.name):
            continue
        if isinstance(value, bool):
            parts.append(flag_of(item))
        else:
            parts += [flag_of(item), str(value)]
    return " ".join(shlex.quote(part) for part in parts)


def check_options(options: TrainOptions) -> None:
    """Raise a `TrainError` naming the flag of the first option out of its range, or set for
    a model kind that does not read it."""
    for item in fields(options):
        meta, value, flag = item.metadata, getattr(options, item.name), flag_of(item)
        if options.kind not in meta["kinds"] and value != item.default:
            raise TrainError(f"{flag} is an option of --kind {meta['kinds'][0]} only (this run is --kind {options.kind})")
        if value is None and item.default is None:
            continue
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
