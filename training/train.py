"""Training the T5 NLU: scratch (compact config + own vocabulary) or from a pretrained T5.

The loop is deliberately plain: pre-tokenized samples, length-bucketed batches with dynamic
padding, AdamW (or the Adam recipe of Constantin et al.), warm-up then cosine/linear decay, periodic
validation by complete match of the *final rendered target* on a fixed subset, best
checkpoint kept. `accelerate.Accelerator` wraps model/optimizer/batches, so the same code
runs on one CPU, or on several GPUs under `accelerate launch` / `torchrun`.

The schedule's progress is max(step / total_steps, elapsed / max_minutes): with a time
budget the learning rate reaches its floor when the budget ends, not at a step count the
run would never reach on a slow machine.

Resume state lives in OUT/train_state/ (weights, optimizer moments as safetensors, a JSON
of counters): nothing is pickled.
"""
from __future__ import annotations

import json
import math
import random
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

from training.data import DataError, dataset_metadata, file_sha256, read_jsonl, split_file

STATE_DIR = "train_state"
LOG_FILE = "train_log.jsonl"


@dataclass
class TrainOptions:
    data: str
    out: str
    init: str = "scratch"
    target_field: str = "meaning"
    model_input: str = "no-labels"  # or "full": what of the source the model reads
    # compact scratch architecture
    d_model: int = 256
    d_ff: int = 1024
    num_heads: int = 4
    encoder_layers: int = 4
    decoder_layers: int = 3
    vocab_size: int = 2000
    dropout: float = 0.1
    feed_forward_proj: str = "relu"
    # optimisation
    optimizer: str = "adamw"
    lr: float | None = None  # None: 1e-3 scratch, 2.5e-4 pretrained
    weight_decay: float = 0.01
    batch_size: int = 32
    warmup_steps: int = 300
    schedule: str = "cosine"
    min_lr_ratio: float = 0.05
    epochs: float = 10.0
    max_steps: int | None = None
    max_minutes: float | None = None
    freeze_embeddings: bool = False
    freeze_encoder_blocks: int = 0
    grad_clip: float = 1.0
    # validation
    eval_every: int = 500
    eval_samples: int = 1000
    eval_beams: int = 1
    seed: int = 0
    limit_train: int | None = None
    max_source_tokens: int = 128
    max_target_tokens: int = 64
    threads: int | None = None
    resume: bool = False
    progress: bool = True
    extra: dict = field(default_factory=dict)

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


class TrainError(ValueError):
    """A training run that cannot start (bad option, checkpoint, or data)."""


# -- model + tokenizer -------------------------------------------------------------------
def _scratch_model(options: TrainOptions, vocab_size: int):
    from transformers import T5Config, T5ForConditionalGeneration

    if options.d_model % options.num_heads:
        raise TrainError(f"--d-model {options.d_model} is not divisible by --heads {options.num_heads}")
    config = T5Config(
        vocab_size=vocab_size,
        d_model=options.d_model,
        d_kv=options.d_model // options.num_heads,
        d_ff=options.d_ff,
        num_layers=options.encoder_layers,
        num_decoder_layers=options.decoder_layers,
        num_heads=options.num_heads,
        dropout_rate=options.dropout,
        feed_forward_proj=options.feed_forward_proj,
        relative_attention_num_buckets=32,
        relative_attention_max_distance=128,
        decoder_start_token_id=0,
        pad_token_id=0,
        eos_token_id=1,
    )
    return T5ForConditionalGeneration(config)


def _pretrained(name_or_dir: str, out_dir: Path):
    """A pretrained T5 + its spiece.model, from a local directory or a hub name (safetensors only)."""
    from transformers import T5ForConditionalGeneration

    path = Path(name_or_dir)
    try:
        if path.is_dir():
            model = T5ForConditionalGeneration.from_pretrained(name_or_dir, use_safetensors=True)
        else:
            model = _from_hub(T5ForConditionalGeneration, name_or_dir)
    except TrainError:
        raise
    except (OSError, ValueError, EnvironmentError) as error:
        first = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        raise TrainError(f"--init {name_or_dir}: cannot load a T5 safetensors checkpoint ({first})") from None
    if getattr(model.config, "model_type", None) != "t5":
        raise TrainError(f"--init {name_or_dir}: model_type {model.config.model_type!r} is not t5")
    if path.is_dir():
        spiece = path / "spiece.model"
        if not spiece.is_file():
            raise TrainError(f"--init {name_or_dir}: directory holds no spiece.model")
    else:
        try:
            from huggingface_hub import hf_hub_download

            spiece = Path(hf_hub_download(name_or_dir, "spiece.model"))
        except Exception as error:  # network/hub errors come in many types
            raise TrainError(f"--init {name_or_dir}: cannot fetch spiece.model ({type(error).__name__})") from None
    return model, spiece


def _from_hub(model_class, name: str):
    """A hub checkpoint from the local cache, else from the hub, but only when the hub answers:
    offline, `from_pretrained` would retry for minutes before failing."""
    try:
        return model_class.from_pretrained(name, use_safetensors=True, local_files_only=True)
    except (OSError, ValueError, EnvironmentError):
        pass
    why = hub_unreachable()
    if why:
        raise TrainError(
            f"--init {name}: not a local directory, not in the Hugging Face cache, and {why}; "
            "download the checkpoint elsewhere (config.json, model.safetensors, spiece.model) and pass its directory"
        )
    return model_class.from_pretrained(name, use_safetensors=True)


def hub_unreachable(timeout_s: float = 3.0) -> str | None:
    """Why the Hugging Face hub cannot be used now (None when it answers a TCP connect)."""
    import os
    import socket
    from urllib.parse import urlparse

    if os.environ.get("HF_HUB_OFFLINE", "").strip().lower() in ("1", "true", "yes", "on"):
        return "HF_HUB_OFFLINE is set"
    endpoint = urlparse(os.environ.get("HF_ENDPOINT", "https://huggingface.co"))
    host = endpoint.hostname or "huggingface.co"
    port = endpoint.port or (443 if endpoint.scheme == "https" else 80)
    try:
        with socket.create_connection((host, port), timeout=timeout_s):
            return None
    except OSError as error:
        return f"the hub ({host}:{port}) cannot be reached ({type(error).__name__})"


# -- batches -------------------------------------------------------------------------------
def _batches(lengths: list[int], batch_size: int, seed: int) -> list[list[int]]:
    """Shuffled batches of similar source length (less padding), in shuffled order."""
    rng = random.Random(seed)
    order = list(range(len(lengths)))
    rng.shuffle(order)
    group = batch_size * 50
    batches = []
    for start in range(0, len(order), group):
        chunk = sorted(order[start : start + group], key=lambda i: lengths[i])
        batches.extend(chunk[i : i + batch_size] for i in range(0, len(chunk), batch_size))
    rng.shuffle(batches)
    return batches


def _collate(indices, sources, targets):
    import torch

    width = max(len(sources[i]) for i in indices)
    out_width = max(len(targets[i]) for i in indices)
    input_ids = torch.zeros((len(indices), width), dtype=torch.long)
    mask = torch.zeros((len(indices), width), dtype=torch.long)
    labels = torch.full((len(indices), out_width), -100, dtype=torch.long)
    for row, i in enumerate(indices):
        input_ids[row, : len(sources[i])] = torch.tensor(sources[i])
        mask[row, : len(sources[i])] = 1
        labels[row, : len(targets[i])] = torch.tensor(targets[i])
    return {"input_ids": input_ids, "attention_mask": mask, "labels": labels}


# -- optimizer state as safetensors ----------------------------------------------------------
def _save_state(out_dir: Path, model, optimizer, counters: dict) -> None:
    from safetensors.torch import save_file

    state_dir = out_dir / STATE_DIR
    state_dir.mkdir(parents=True, exist_ok=True)
    weights = {k: v.detach().cpu().contiguous().clone() for k, v in model.state_dict().items()
               if k not in ("encoder.embed_tokens.weight", "decoder.embed_tokens.weight", "lm_head.weight")}
    save_file(weights, str(state_dir / "model.safetensors.tmp"))
    opt = optimizer.state_dict()
    tensors, scalars = {}, {}
    for index, entry in opt["state"].items():
        for name, value in entry.items():
            if hasattr(value, "detach"):
                tensors[f"{index}.{name}"] = value.detach().cpu().contiguous().clone()
            else:
                scalars[f"{index}.{name}"] = value
    save_file(tensors, str(state_dir / "optimizer.safetensors.tmp"))
    (state_dir / "state.json.tmp").write_text(
        json.dumps({"counters": counters, "param_groups": opt["param_groups"], "scalars": scalars}, indent=1)
    )
    for name in ("model.safetensors", "optimizer.safetensors", "state.json"):
        (state_dir / (name + ".tmp")).replace(state_dir / name)


def _load_state(out_dir: Path, model, optimizer) -> dict:
    from safetensors.torch import load_file

    state_dir = out_dir / STATE_DIR
    if not (state_dir / "state.json").is_file():
        raise TrainError(f"--resume: {state_dir} holds no saved training state")
    meta = json.loads((state_dir / "state.json").read_text())
    weights = load_file(str(state_dir / "model.safetensors"))
    model.load_state_dict(weights, strict=False)
    model.tie_weights()
    tensors = load_file(str(state_dir / "optimizer.safetensors"))
    state: dict = {}
    for key, value in tensors.items():
        index, name = key.split(".", 1)
        state.setdefault(int(index), {})[name] = value
    for key, value in meta["scalars"].items():
        index, name = key.split(".", 1)
        state.setdefault(int(index), {})[name] = value
    optimizer.load_state_dict({"state": state, "param_groups": meta["param_groups"]})
    return meta["counters"]


# -- the run ---------------------------------------------------------------------------------
def train(options: TrainOptions, console=None) -> dict:
    """Train, validate, keep the best checkpoint in `options.out`. Returns the final card."""
    import torch
    from accelerate import Accelerator

    from dialog_agent.nlu.checkpoint import read_card, save_checkpoint
    from dialog_agent.nlu.encoding import Tokenizer, normalize_source, output_to_model_text
    from dialog_agent.nlu.t5 import T5NLU
    from training.metrics import complete_match
    from training.tokenizer import train_tokenizer

    if options.target_field not in ("meaning", "target"):
        raise TrainError(f"--target-field must be 'meaning' or 'target', got {options.target_field!r}")
    if options.model_input not in ("no-labels", "full"):
        raise TrainError(f"--model-input must be 'no-labels' or 'full', got {options.model_input!r}")
    if options.target_field == "target" and options.model_input == "no-labels":
        raise TrainError("--target-field target needs --model-input full (the targets name the candidate labels)")
    if options.threads:
        torch.set_num_threads(options.threads)
    torch.manual_seed(options.seed)
    random.seed(options.seed)
    out_dir = Path(options.out)
    data_path = Path(options.data)
    train_file = split_file(data_path, "train")
    val_file = split_file(data_path, "validation") if data_path.is_dir() else train_file
    train_set = read_jsonl(train_file, limit=options.limit_train)
    val_set = read_jsonl(val_file)
    rng = random.Random(options.seed)
    val_subset = rng.sample(val_set, min(options.eval_samples, len(val_set)))

    if options.resume:
        if not (out_dir / STATE_DIR / "state.json").is_file():
            raise TrainError(f"--resume: {out_dir / STATE_DIR} holds no saved training state")
    elif (out_dir / STATE_DIR).exists() or (out_dir / "model.safetensors").exists():
        raise TrainError(f"--out {out_dir} already holds a training run (use --resume, or another directory)")
    out_dir.mkdir(parents=True, exist_ok=True)

    # On a machine without CUDA, `cpu=True` lets accelerate see a `torchrun`/`accelerate launch`
    # world as MULTI_CPU (gloo): two 1-thread processes train ~1.8x faster than one 2-thread one.
    accelerator = Accelerator(cpu=not torch.cuda.is_available())
    main = accelerator.is_main_process
    spiece = out_dir / "spiece.model"

    # Sources and targets as the model sees them.
    def target_text(sample):
        return output_to_model_text(sample.meaning if options.target_field == "meaning" else sample.target)

    try:
        train_sources = [normalize_source(s.source, options.model_input) for s in train_set]
    except ValueError as error:
        raise DataError(f"{train_file}: bad source ({error})") from None
    train_targets = [target_text(s) for s in train_set]

    if options.init == "scratch":
        if not spiece.is_file():
            if main:
                train_tokenizer(train_sources + train_targets, spiece, options.vocab_size, options.seed)
            accelerator.wait_for_everyone()
        tokenizer = Tokenizer(spiece)
        model = _scratch_model(options, tokenizer.vocab_size)
    else:
        model, pretrained_spiece = _pretrained(options.init, out_dir)
        if not spiece.is_file() and main:
            spiece.write_bytes(Path(pretrained_spiece).read_bytes())
        accelerator.wait_for_everyone()
        tokenizer = Tokenizer(spiece)
        model.config.dropout_rate = options.dropout

    if options.freeze_embeddings:
        model.shared.weight.requires_grad_(False)
    for block in model.encoder.block[: options.freeze_encoder_blocks]:
        for parameter in block.parameters():
            parameter.requires_grad_(False)

    src_ids = tokenizer.encode(train_sources, max_length=options.max_source_tokens)
    tgt_ids = tokenizer.encode(train_targets, max_length=options.max_target_tokens)
    trainable = [p for p in model.parameters() if p.requires_grad]
    lr = options.resolved_lr()
    if options.optimizer == "adam":
        optimizer = torch.optim.Adam(trainable, lr=lr)
    elif options.optimizer == "adamw":
        optimizer = torch.optim.AdamW(trainable, lr=lr, weight_decay=options.weight_decay)
    else:
        raise TrainError(f"--optimizer must be adam or adamw, got {options.optimizer!r}")

    counters = {"step": 0, "epoch": 0, "batch_in_epoch": 0, "elapsed_s": 0.0, "best": None, "best_step": None}
    if options.resume:
        counters = _load_state(out_dir, model, optimizer)

    steps_per_epoch = math.ceil(len(src_ids) / (options.batch_size * accelerator.num_processes))
    total_steps = options.max_steps or max(1, int(options.epochs * steps_per_epoch))

    def lr_factor(step: int, elapsed: float) -> float:
        if step < options.warmup_steps:
            return (step + 1) / options.warmup_steps
        progress = (step - options.warmup_steps) / max(1, total_steps - options.warmup_steps)
        if options.max_minutes:
            progress = max(progress, elapsed / (options.max_minutes * 60))
        progress = min(progress, 1.0)
        if options.schedule == "constant":
            return 1.0
        if options.schedule == "linear":
            decay = 1.0 - progress
        else:
            decay = 0.5 * (1.0 + math.cos(math.pi * progress))
        return options.min_lr_ratio + (1.0 - options.min_lr_ratio) * decay

    model, optimizer = accelerator.prepare(model, optimizer)
    data_meta = dataset_metadata(data_path) if data_path.is_dir() else {}
    card_base = {
        "target_field": options.target_field,
        "model_input": options.model_input,
        "decoding": "span-constrained" if options.target_field == "meaning" else "free",
        "length_penalty": 1.0,
        "init": options.init,
        "options": {k: v for k, v in asdict(options).items() if k not in ("extra", "progress")},
        "data": {
            "path": str(data_path),
            "train_file": train_file.name,
            "train_sha256": file_sha256(train_file),
            "validation_sha256": file_sha256(val_file),
            "train_samples": len(train_set),
            "validation_samples": len(val_set),
            "seed": data_meta.get("seed"),
            "generator": data_meta,
        },
        "source_normalization": "parse_source, canonical separators, utterance lower-cased"
        + ("; candidate labels left out" if options.model_input == "no-labels" else ""),
        "output_encoding": "'#' split from its hint noun ('carry # apple')",
        "processes": accelerator.num_processes,
        "batch_per_step": options.batch_size * accelerator.num_processes,
    }

    def validate() -> float:
        unwrapped = accelerator.unwrap_model(model)
        unwrapped.eval()
        nlu = T5NLU(unwrapped, tokenizer, {"target_field": options.target_field, "model_input": options.model_input})
        predictions = nlu.predict([s.source for s in val_subset], num_beams=options.eval_beams)
        unwrapped.train()
        return complete_match([s.target for s in val_subset], predictions)

    def save_best(score: float | None) -> None:
        card = dict(card_base)
        card["metrics"] = {
            "validation_subset_complete": score,
            "validation_subset_size": len(val_subset),
            "validation_beams": options.eval_beams,
        }
        card["step"] = counters["step"]
        card["train_seconds"] = round(counters["elapsed_s"], 1)
        card["parameters"] = sum(p.numel() for p in accelerator.unwrap_model(model).parameters())
        save_checkpoint(accelerator.unwrap_model(model), spiece, card, out_dir)

    log_path = out_dir / LOG_FILE
    log = log_path.open("a", encoding="utf-8") if main else None

    def record(**entry) -> None:
        if log:
            log.write(json.dumps(entry) + "\n")
            log.flush()

    progress = _progress(console) if (main and options.progress) else None
    task = progress.add_task("train", total=total_steps, completed=counters["step"], loss=float("nan"),
                             rate=0.0, best="-") if progress else None
    started = time.monotonic() - counters["elapsed_s"]
    window_loss, window_steps, window_start = 0.0, 0, time.monotonic()
    stop_reason = "steps"
    model.train()
    interrupted = False
    try:
        if progress:
            progress.start()
        while counters["step"] < total_steps:
            batches = _batches([len(s) for s in src_ids], options.batch_size * accelerator.num_processes,
                               options.seed * 1000 + counters["epoch"])
            for batch_no in range(counters["batch_in_epoch"], len(batches)):
                indices = batches[batch_no]
                indices = indices[accelerator.process_index :: accelerator.num_processes] or indices[:1]
                batch = {k: v.to(accelerator.device) for k, v in _collate(indices, src_ids, tgt_ids).items()}
                elapsed = time.monotonic() - started
                factor = lr_factor(counters["step"], elapsed)
                for group in optimizer.param_groups:
                    group["lr"] = lr * factor
                loss = model(**batch).loss
                accelerator.backward(loss)
                if options.grad_clip:
                    accelerator.clip_grad_norm_(trainable, options.grad_clip)
                optimizer.step()
                optimizer.zero_grad(set_to_none=True)
                counters["step"] += 1
                counters["batch_in_epoch"] = batch_no + 1
                counters["elapsed_s"] = time.monotonic() - started
                window_loss += float(loss.detach())
                window_steps += 1
                if window_steps >= 10 or counters["step"] == 1:
                    rate = window_steps / max(time.monotonic() - window_start, 1e-9)
                    if progress:
                        progress.update(task, completed=counters["step"], loss=window_loss / window_steps, rate=rate)
                    record(step=counters["step"], loss=window_loss / window_steps, lr=lr * factor,
                           steps_per_s=rate, elapsed_s=round(counters["elapsed_s"], 1))
                    window_loss, window_steps, window_start = 0.0, 0, time.monotonic()
                done = counters["step"] >= total_steps
                out_of_time = bool(options.max_minutes and counters["elapsed_s"] >= options.max_minutes * 60)
                if accelerator.num_processes > 1:  # all processes must stop at the same step
                    flag = torch.tensor([float(out_of_time)], device=accelerator.device)
                    out_of_time = bool(accelerator.reduce(flag, reduction="max").item())
                if counters["step"] % options.eval_every == 0 or done or out_of_time:
                    _evaluate_and_keep(accelerator, validate, save_best, counters, record, progress, task)
                    if main:
                        _save_state(out_dir, accelerator.unwrap_model(model), optimizer, counters)
                if done or out_of_time:
                    stop_reason = "time budget" if out_of_time and not done else "steps"
                    break
            else:
                counters["epoch"] += 1
                counters["batch_in_epoch"] = 0
                continue
            break
    except KeyboardInterrupt:
        interrupted = True
        stop_reason = "interrupted"
    finally:
        if progress:
            progress.stop()
    if main:
        _save_state(out_dir, accelerator.unwrap_model(model), optimizer, counters)
        try:
            read_card(out_dir)
        except ValueError:
            save_best(None)  # interrupted before the first validation: keep what we have
        record(event="end", reason=stop_reason, step=counters["step"], best=counters["best"])
    if log:
        log.close()
    accelerator.wait_for_everyone()  # the other processes read the card the main one wrote
    card = json.loads((out_dir / "model_card.json").read_text())
    card["stop_reason"] = stop_reason
    card["main_process"] = main  # under torchrun / accelerate launch only the main one reports
    if interrupted:
        raise KeyboardInterrupt
    return card


def _evaluate_and_keep(accelerator, validate, save_best, counters, record, progress, task) -> None:
    if accelerator.is_main_process:
        score = validate()
        record(step=counters["step"], validation_complete=score)
        if counters["best"] is None or score > counters["best"]:
            counters["best"] = score
            counters["best_step"] = counters["step"]
            save_best(score)
        if progress:
            progress.update(task, best=f"{counters['best']:.2f}% @{counters['best_step']}")
    accelerator.wait_for_everyone()


def _progress(console):
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    return Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("loss {task.fields[loss]:.4f}"),
        TextColumn("{task.fields[rate]:.2f} steps/s"),
        TextColumn("val {task.fields[best]}"),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        console=console,
        transient=False,
    )
