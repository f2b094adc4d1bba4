"""Training the T5 NLU: scratch (compact config + own vocabulary) or from a pretrained T5.

The loop is deliberately plain: pre-tokenized samples, length-bucketed batches with dynamic
padding, AdamW (or the Adam recipe of Constantin et al.), warm-up then cosine/linear decay, periodic
validation by complete match of the *final rendered target* on a fixed subset, best
checkpoint kept. `accelerate.Accelerator` wraps model/optimizer/batches, so the same code
runs on one CPU, or on several GPUs under `accelerate launch` / `torchrun`.

The schedule's progress is max(step / total_steps, elapsed / max_minutes): with a time
budget the learning rate reaches its floor when the budget ends, not at a step count the
run would never reach on a slow machine.

The options, their defaults and checks are declared once, in `training/options.py`.

Resume state lives in OUT/train_state/ (weights, optimizer moments as safetensors, a JSON
of counters): nothing is pickled.
"""
from __future__ import annotations

import json
import math
import random
import time
from dataclasses import dataclass
from pathlib import Path

from training.data import DataError, dataset_metadata, file_sha256, read_jsonl, split_file
from training.options import TrainError, TrainOptions, check_options, paper_recipe, recorded_options  # noqa: F401 (re-exported)

STATE_DIR = "train_state"
LOG_FILE = "train_log.jsonl"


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


def _pretrained(name_or_dir: str):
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
    """Train, validate, keep the best checkpoint in `options.out`. Returns the final card.

    The steps, in order: check the options, seed, read the data, claim the output directory,
    start accelerate, build the model and tokenizer, tokenize, build the optimizer (and
    restore a saved run), then loop over batches, validating and saving as it goes.
    """
    import torch
    from accelerate import Accelerator

    check_options(options)
    if options.threads:
        torch.set_num_threads(options.threads)
    torch.manual_seed(options.seed)
    random.seed(options.seed)
    data = _read_data(options)
    out_dir = _claim_out_dir(options)
    # On a machine without CUDA, `cpu=True` lets accelerate see a `torchrun`/`accelerate launch`
    # world as MULTI_CPU (gloo): two 1-thread processes train ~1.8x faster than one 2-thread one.
    accelerator = Accelerator(cpu=not torch.cuda.is_available())
    sources, targets = _model_texts(options, data)
    spiece = out_dir / "spiece.model"
    model, tokenizer = _model_and_tokenizer(options, sources + targets, spiece, accelerator)
    _freeze(options, model)
    src_ids = tokenizer.encode(sources, max_length=options.max_source_tokens)
    tgt_ids = tokenizer.encode(targets, max_length=options.max_target_tokens)
    trainable = [p for p in model.parameters() if p.requires_grad]
    optimizer = _optimizer(options, trainable)
    counters = {"step": 0, "epoch": 0, "batch_in_epoch": 0, "elapsed_s": 0.0, "best": None, "best_step": None}
    if options.resume:
        counters = _load_state(out_dir, model, optimizer)
    steps_per_epoch = math.ceil(len(src_ids) / (options.batch_size * accelerator.num_processes))
    total_steps = options.max_steps or max(1, int(options.epochs * steps_per_epoch))
    model, optimizer = accelerator.prepare(model, optimizer)
    run = _Run(options, accelerator, model, optimizer, trainable, tokenizer, spiece, out_dir,
               data, counters, total_steps, _card_base(options, data, accelerator))
    stop_reason, interrupted = _loop(run, src_ids, tgt_ids, console)
    card = _finish(run, stop_reason)
    if interrupted:
        raise KeyboardInterrupt
    return card


@dataclass
class _Data:
    """The samples of a run and where they come from."""

    path: Path
    train_file: Path
    val_file: Path
    train_set: list
    val_set: list
    val_subset: list  # the fixed validation subset (seeded)


def _read_data(options: TrainOptions) -> _Data:
    data_path = Path(options.data)
    train_file = split_file(data_path, "train")
    val_file = split_file(data_path, "validation") if data_path.is_dir() else train_file
    train_set = read_jsonl(train_file, limit=options.limit_train)
    val_set = read_jsonl(val_file)
    rng = random.Random(options.seed)
    val_subset = rng.sample(val_set, min(options.eval_samples, len(val_set)))
    return _Data(data_path, train_file, val_file, train_set, val_set, val_subset)


def _claim_out_dir(options: TrainOptions) -> Path:
    """The output directory, refusing to overwrite a run unless it is resumed."""
    out_dir = Path(options.out)
    if options.resume:
        if not (out_dir / STATE_DIR / "state.json").is_file():
            raise TrainError(f"--resume: {out_dir / STATE_DIR} holds no saved training state")
    elif (out_dir / STATE_DIR).exists() or (out_dir / "model.safetensors").exists():
        raise TrainError(f"--out {out_dir} already holds a training run (use --resume, or another directory)")
    out_dir.mkdir(parents=True, exist_ok=True)
    return out_dir


def _model_texts(options: TrainOptions, data: _Data) -> tuple[list[str], list[str]]:
    """Training sources and targets as the model sees them."""
    from dialog_agent.nlu.model_input import normalize_source
    from dialog_agent.nlu.t5.encoding import output_to_model_text

    try:
        sources = [normalize_source(s.source, options.model_input) for s in data.train_set]
    except ValueError as error:
        raise DataError(f"{data.train_file}: bad source ({error})") from None
    targets = [output_to_model_text(s.meaning if options.target_field == "meaning" else s.target)
               for s in data.train_set]
    return sources, targets


def _model_and_tokenizer(options: TrainOptions, texts: list[str], spiece: Path, accelerator):
    """A scratch model with a vocabulary trained on `texts`, or a pretrained T5 and its own.

    Only the main process writes `spiece`; the others wait for it."""
    from dialog_agent.nlu.t5.encoding import Tokenizer
    from training.tokenizer import train_tokenizer

    if options.init == "scratch":
        if not spiece.is_file():
            if accelerator.is_main_process:
                train_tokenizer(texts, spiece, options.vocab_size, options.seed)
            accelerator.wait_for_everyone()
        tokenizer = Tokenizer(spiece)
        return _scratch_model(options, tokenizer.vocab_size), tokenizer
    model, pretrained_spiece = _pretrained(options.init)
    if not spiece.is_file() and accelerator.is_main_process:
        spiece.write_bytes(Path(pretrained_spiece).read_bytes())
    accelerator.wait_for_everyone()
    model.config.dropout_rate = options.dropout
    return model, Tokenizer(spiece)


def _freeze(options: TrainOptions, model) -> None:
    if options.freeze_embeddings:
        model.shared.weight.requires_grad_(False)
    for block in model.encoder.block[: options.freeze_encoder_blocks]:
        for parameter in block.parameters():
            parameter.requires_grad_(False)


def _optimizer(options: TrainOptions, trainable: list):
    import torch

    lr = options.resolved_lr()
    if options.optimizer == "adam":
        return torch.optim.Adam(trainable, lr=lr)
    return torch.optim.AdamW(trainable, lr=lr, weight_decay=options.weight_decay)


def lr_factor(options: TrainOptions, total_steps: int, step: int, elapsed: float) -> float:
    """The learning rate at `step` as a share of --lr: warm-up, then decay to min_lr_ratio by
    max(step / total_steps, elapsed / max_minutes)."""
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


def _card_base(options: TrainOptions, data: _Data, accelerator) -> dict:
    """What the model card says about every checkpoint of this run."""
    data_meta = dataset_metadata(data.path) if data.path.is_dir() else {}
    return {
        "target_field": options.target_field,
        "model_input": options.model_input,
        "decoding": "span-constrained" if options.target_field == "meaning" else "free",
        "length_penalty": 1.0,
        "init": options.init,
        "options": recorded_options(options),
        "data": {
            "path": str(data.path),
            "train_file": data.train_file.name,
            "train_sha256": file_sha256(data.train_file),
            "validation_sha256": file_sha256(data.val_file),
            "train_samples": len(data.train_set),
            "validation_samples": len(data.val_set),
            "seed": data_meta.get("seed"),
            "generator": data_meta,
        },
        "source_normalization": "parse_source, canonical separators, utterance lower-cased"
        + ("; candidate labels left out" if options.model_input == "no-labels" else ""),
        "output_encoding": "'#' split from its hint noun ('carry # apple')",
        "processes": accelerator.num_processes,
        "batch_per_step": options.batch_size * accelerator.num_processes,
    }


@dataclass
class _Run:
    """What the loop and its validation share: the prepared model, the counters, the log."""

    options: TrainOptions
    accelerator: object
    model: object
    optimizer: object
    trainable: list
    tokenizer: object
    spiece: Path
    out_dir: Path
    data: _Data
    counters: dict
    total_steps: int
    card_base: dict
    log: object = None  # the open train_log.jsonl (main process only)

    def record(self, **entry) -> None:
        if self.log:
            self.log.write(json.dumps(entry) + "\n")
            self.log.flush()

    def validate(self) -> float:
        """Complete match of the final target on the fixed validation subset."""
        from dialog_agent.nlu.t5.model import T5NLU
        from training.metrics import complete_match

        options, subset = self.options, self.data.val_subset
        unwrapped = self.accelerator.unwrap_model(self.model)
        unwrapped.eval()
        nlu = T5NLU(unwrapped, self.tokenizer, {"target_field": options.target_field,
                                                "model_input": options.model_input})
        predictions = nlu.predict([s.source for s in subset], num_beams=options.eval_beams)
        unwrapped.train()
        return complete_match([s.target for s in subset], predictions)

    def save_best(self, score: float | None) -> None:
        from dialog_agent.nlu.t5.checkpoint import save_checkpoint

        card = dict(self.card_base)
        card["metrics"] = {
            "validation_subset_complete": score,
            "validation_subset_size": len(self.data.val_subset),
            "validation_beams": self.options.eval_beams,
        }
        card["step"] = self.counters["step"]
        card["train_seconds"] = round(self.counters["elapsed_s"], 1)
        unwrapped = self.accelerator.unwrap_model(self.model)
        card["parameters"] = sum(p.numel() for p in unwrapped.parameters())
        save_checkpoint(unwrapped, self.spiece, card, self.out_dir)

    def save_state(self) -> None:
        _save_state(self.out_dir, self.accelerator.unwrap_model(self.model), self.optimizer, self.counters)


def _loop(run: _Run, src_ids: list, tgt_ids: list, console) -> tuple[str, bool]:
    """Optimizer steps over length-bucketed batches until the steps or the time run out (or
    Ctrl-C); validates every --eval-every steps. Returns (stop reason, interrupted)."""
    options, accelerator, counters = run.options, run.accelerator, run.counters
    main = accelerator.is_main_process
    lr = options.resolved_lr()
    run.log = (run.out_dir / LOG_FILE).open("a", encoding="utf-8") if main else None
    progress = _progress(console) if (main and options.progress) else None
    task = progress.add_task("train", total=run.total_steps, completed=counters["step"], loss=float("nan"),
                             rate=0.0, best="-") if progress else None
    started = time.monotonic() - counters["elapsed_s"]
    window_loss, window_steps, window_start = 0.0, 0, time.monotonic()
    stop_reason = "steps"
    run.model.train()
    interrupted = False
    try:
        if progress:
            progress.start()
        while counters["step"] < run.total_steps:
            batches = _batches([len(s) for s in src_ids], options.batch_size * accelerator.num_processes,
                               options.seed * 1000 + counters["epoch"])
            for batch_no in range(counters["batch_in_epoch"], len(batches)):
                lr_now = lr * lr_factor(options, run.total_steps, counters["step"], time.monotonic() - started)
                loss = _optimizer_step(run, batches[batch_no], src_ids, tgt_ids, lr_now)
                counters["step"] += 1
                counters["batch_in_epoch"] = batch_no + 1
                counters["elapsed_s"] = time.monotonic() - started
                window_loss += loss
                window_steps += 1
                if window_steps >= 10 or counters["step"] == 1:
                    rate = window_steps / max(time.monotonic() - window_start, 1e-9)
                    if progress:
                        progress.update(task, completed=counters["step"], loss=window_loss / window_steps, rate=rate)
                    run.record(step=counters["step"], loss=window_loss / window_steps, lr=lr_now,
                               steps_per_s=rate, elapsed_s=round(counters["elapsed_s"], 1))
                    window_loss, window_steps, window_start = 0.0, 0, time.monotonic()
                done = counters["step"] >= run.total_steps
                out_of_time = _out_of_time(run)
                if counters["step"] % options.eval_every == 0 or done or out_of_time:
                    _evaluate_and_keep(run, progress, task)
                    if main:
                        run.save_state()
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
    return stop_reason, interrupted


def _optimizer_step(run: _Run, indices: list[int], src_ids: list, tgt_ids: list, lr: float) -> float:
    """One step on this process's share of a batch at learning rate `lr`; returns its loss."""
    accelerator = run.accelerator
    indices = indices[accelerator.process_index :: accelerator.num_processes] or indices[:1]
    batch = {k: v.to(accelerator.device) for k, v in _collate(indices, src_ids, tgt_ids).items()}
    for group in run.optimizer.param_groups:
        group["lr"] = lr
    loss = run.model(**batch).loss
    accelerator.backward(loss)
    if run.options.grad_clip:
        accelerator.clip_grad_norm_(run.trainable, run.options.grad_clip)
    run.optimizer.step()
    run.optimizer.zero_grad(set_to_none=True)
    return float(loss.detach())


def _out_of_time(run: _Run) -> bool:
    """Has the --max-minutes budget run out? All processes agree, so they stop at one step."""
    import torch

    options, accelerator = run.options, run.accelerator
    out_of_time = bool(options.max_minutes and run.counters["elapsed_s"] >= options.max_minutes * 60)
    if accelerator.num_processes > 1:
        flag = torch.tensor([float(out_of_time)], device=accelerator.device)
        out_of_time = bool(accelerator.reduce(flag, reduction="max").item())
    return out_of_time


def _evaluate_and_keep(run: _Run, progress, task) -> None:
    """Validate (main process), keep the checkpoint when it is the best so far."""
    counters = run.counters
    if run.accelerator.is_main_process:
        score = run.validate()
        run.record(step=counters["step"], validation_complete=score)
        if counters["best"] is None or score > counters["best"]:
            counters["best"] = score
            counters["best_step"] = counters["step"]
            run.save_best(score)
        if progress:
            progress.update(task, best=f"{counters['best']:.2f}% @{counters['best_step']}")
    run.accelerator.wait_for_everyone()


def _finish(run: _Run, stop_reason: str) -> dict:
    """Save the final state (and a checkpoint if none was validated yet); return the card."""
    from dialog_agent.nlu.t5.checkpoint import read_card

    main = run.accelerator.is_main_process
    if main:
        run.save_state()
        try:
            read_card(run.out_dir)
        except ValueError:
            run.save_best(None)  # interrupted before the first validation: keep what we have
        run.record(event="end", reason=stop_reason, step=run.counters["step"], best=run.counters["best"])
    if run.log:
        run.log.close()
    run.accelerator.wait_for_everyone()  # the other processes read the card the main one wrote
    card = json.loads((run.out_dir / "model_card.json").read_text())
    card["stop_reason"] = stop_reason
    card["main_process"] = main  # under torchrun / accelerate launch only the main one reports
    return card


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
