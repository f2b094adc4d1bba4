"""Train the MiniLM NLU's pointer decoder on cached frozen-encoder features
(`dialog-agent train --kind minilm`; the options are `training.options.TrainOptions`).

The encoder is frozen, so its features are computed once per dataset split and cached
(`training.minilm_cache`); every step then runs only the small decoder (`nlu/minilm/pointer.py`).
Model selection: complete match on a fixed validation subset, decoded with the full
runtime (span-constrained beam search, fit checks, `decide`), every `--eval-every` steps;
the best decoder is what is written.
"""
from __future__ import annotations

import math
import random
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from training.options import TrainError, TrainOptions, recorded_options


def prepare(encoder, samples, cache, verbs: dict[str, int], fixed: int) -> tuple[list[int], list, list]:
    """Indices of usable samples, their piece views and their target ids."""
    from dialog_agent.nlu.minilm.spans import PieceView, meaning_tokens
    from dialog_agent.nlu_io import parse_meaning, parse_source

    keep, views, targets = [], [], []
    cached = sorted(i for i in range(len(samples)) if i in cache)
    for start in range(0, len(cached), 1024):
        index = cached[start : start + 1024]
        chunk = [parse_source(samples[i].source) for i in index]
        encoded = encoder.tokenize([s.pointing for s in chunk], [s.utterance for s in chunk])
        for row, source in enumerate(chunk):
            i = index[row]
            n = int(encoded.attention_mask[row].sum())
            if n != cache.rows(i).shape[0]:
                raise ValueError(f"sample {i}: cache holds another tokenization; delete the cache")
            view = PieceView(source.utterance.lower(), encoded.utterance_spans[row][:n], encoded.word_starts[row][:n])
            tokens = meaning_tokens(parse_meaning(samples[i].meaning, frozenset(verbs)), view, verbs, fixed)
            if tokens is None:
                continue
            keep.append(i)
            views.append(view)
            targets.append(tokens)
    return keep, views, targets


def batch_tensors(cache, keep, views, targets, rows: list[int]):
    import torch

    length = max(len(views[r].spans) for r in rows)
    steps = max(len(targets[r]) for r in rows)
    width = cache.width
    features = torch.zeros((len(rows), length, width), dtype=torch.float32)
    mask = torch.zeros((len(rows), length), dtype=torch.bool)
    copyable = torch.zeros((len(rows), length), dtype=torch.bool)
    tokens = torch.zeros((len(rows), steps), dtype=torch.long)
    labels = torch.full((len(rows), steps), -100, dtype=torch.long)
    for b, r in enumerate(rows):
        f = cache.rows(keep[r])
        features[b, : f.shape[0]] = f.float()
        mask[b, : f.shape[0]] = True
        copyable[b, : f.shape[0]] = torch.tensor([s[0] >= 0 for s in views[r].spans])
        t = targets[r]
        tokens[b, : len(t) - 1] = torch.tensor(t[:-1])
        labels[b, : len(t) - 1] = torch.tensor(t[1:])
    return features, mask, copyable, tokens[:, :-1] if steps > 1 else tokens, labels[:, :-1] if steps > 1 else labels


class CachedNLU:
    """A MiniLmNLU whose encoder output is read from a feature cache (validation in training)."""

    def __new__(cls, encoder, decoder, cache, samples, views_by_source, domain=None):
        from dialog_agent.nlu.minilm.model import MiniLmNLU

        class _Cached(MiniLmNLU):
            def encode(self, flags, utterances):
                import torch

                rows = [views_by_source[(f, u)] for f, u in zip(flags, utterances)]
                length = max(cache.rows(i).shape[0] for i, _ in rows)
                features = torch.zeros((len(rows), length, cache.width))
                mask = torch.zeros((len(rows), length), dtype=torch.bool)
                for b, (i, _) in enumerate(rows):
                    f = cache.rows(i)
                    features[b, : f.shape[0]] = f.float()
                    mask[b, : f.shape[0]] = True
                return features, mask, [v for _, v in rows]

        nlu = _Cached(encoder, decoder, {"length_penalty": 1.0})
        nlu.domain = domain
        return nlu


@dataclass
class _Splits:
    """The cached features and samples of both splits."""

    caches: dict
    paths: dict
    samples: dict


@dataclass
class _Progress:
    """What the training loop found: the best validation score, its weights, the history."""

    step: int = 0
    best: float = -1.0
    best_step: int = 0
    best_state: dict | None = None
    history: list = field(default_factory=list)
    seconds: float = 0.0


def feature_layers(options: TrainOptions) -> tuple[int, ...]:
    """The encoder layers `--feature-layers` names (TrainError for a malformed list)."""
    try:
        return tuple(int(x) for x in options.feature_layers.split(","))
    except ValueError:
        raise TrainError(f"--feature-layers must be comma-separated layer numbers, got {options.feature_layers!r}") from None


def load_encoder(options: TrainOptions):
    """The verified encoder of the installed wheel and its files (TrainError when unusable)."""
    from dialog_agent.nlu.minilm import encoder as encoder_module

    try:
        files = encoder_module.package_files()
        return encoder_module.MiniLmEncoder.from_files(files, layers=feature_layers(options)), files
    except encoder_module.EncoderError as error:
        raise TrainError(str(error)) from None


def read_splits(options: TrainOptions) -> _Splits:
    """Both splits' samples, read before the encoder is loaded so a bad dataset fails at once
    (DataError naming path:line)."""
    from training.data import read_jsonl, split_file

    splits = _Splits({}, {}, {})
    for split in ("train", "validation"):
        splits.paths[split] = split_file(options.data, split)
        splits.samples[split] = read_jsonl(splits.paths[split])
    return splits


def _cache_features(options: TrainOptions, encoder, splits: _Splits, log: Callable[[str], None]) -> bool:
    """Encode (or reuse) the features of both splits into `splits.caches`; False after a
    `--cache-only` part (nothing to train)."""
    from training.minilm_cache import build_cache, load_cache, parse_chunks

    cache_dir = Path(options.cache_dir)
    for split in ("train", "validation"):
        path, samples = splits.paths[split], splits.samples[split]
        wanted = parse_chunks(options.train_chunks) if split == "train" and options.train_chunks else None
        if options.cache_only:
            k, _, n = options.cache_only.partition("/")
            if split == "train":
                build_cache(encoder, samples, path, cache_dir, split, part=(int(k), int(n)), chunks=wanted)
            elif int(k) == 0:  # the first process also encodes the validation split
                build_cache(encoder, samples, path, cache_dir, split)
            continue
        if not (split == "train" and options.cached_only):
            log(f"caching {split} features under {options.cache_dir}")
            build_cache(encoder, samples, path, cache_dir, split, chunks=wanted)
        cache = load_cache(cache_dir, split, path, len(samples), tuple(encoder.layers), chunks=wanted)
        if split == "validation" and len(cache) < len(samples):
            raise ValueError(f"{options.cache_dir}: validation features incomplete")
        splits.caches[split] = cache
    return not options.cache_only


def _validation_views(encoder, samples, cache) -> dict:
    """(pointing, utterance) -> (sample index, its PieceView) of the validation split."""
    from dialog_agent.nlu.minilm.spans import PieceView
    from dialog_agent.nlu_io import parse_source

    sources = [parse_source(s.source) for s in samples]
    encoded = encoder.tokenize([s.pointing for s in sources], [s.utterance for s in sources])
    views = {}
    for i, source in enumerate(sources):
        n = cache.rows(i).shape[0]
        views[(source.pointing, source.utterance)] = (
            i, PieceView(source.utterance.lower(), encoded.utterance_spans[i][:n], encoded.word_starts[i][:n]))
    return views


def training_domain(options: TrainOptions):
    """The domain to train for: `--domain`, else the one the dataset's meta.json names, else
    the kitchen. TrainError when the two disagree or the named one cannot be found."""
    import json

    from dialog_agent.domains import DomainError, load_domain
    from dialog_agent.domains.model_dir import travelling_files

    meta_path = Path(options.data) / "meta.json"
    try:
        named = (json.loads(meta_path.read_text(encoding="utf-8")).get("domain") or {}).get("name")
    except (OSError, ValueError, AttributeError):
        named = None
    try:
        domain = load_domain(options.domain if options.domain is not None else named)
    except DomainError as error:
        hint = "" if options.domain is not None else " (the dataset's meta.json names it: give --domain FILE)"
        raise TrainError(f"--domain {error}{hint}") from None
    if named is not None and named != domain.name:
        raise TrainError(f"--data {options.data} was generated for the domain {named}, not {domain.name}")
    try:
        travelling_files(domain)  # before hours of training, not after
    except DomainError as error:
        raise TrainError(str(error)) from None
    return domain


def _decoder_config(options: TrainOptions, encoder, domain):
    from dialog_agent.nlu.minilm.pointer import PointerConfig

    return PointerConfig(feature_width=encoder.width, verbs=sorted(domain.verbs), d_model=options.d_model,
                         heads=options.num_heads, d_ff=options.d_ff, adapter_layers=options.adapter_layers,
                         decoder_layers=options.decoder_layers, dropout=options.dropout)


def learning_rate(options: TrainOptions, step: int, total: int) -> float:
    """Linear warm-up, then cosine decay to `min_lr_ratio` of the peak at step `total`."""
    lr = options.resolved_lr()
    if step < options.warmup_steps:
        return lr * (step + 1) / options.warmup_steps
    progress = min(1.0, (step - options.warmup_steps) / max(1, total - options.warmup_steps))
    floor = options.min_lr_ratio
    return lr * (floor + (1 - floor) * 0.5 * (1 + math.cos(math.pi * progress)))


class _Trainer:
    """One run's state: the training rows, the decoder and its optimizer, the validation."""

    def __init__(self, options: TrainOptions, encoder, splits: _Splits, log: Callable[[str], None], domain) -> None:
        import torch

        from dialog_agent.nlu.minilm.pointer import SPECIAL, PointerDecoder

        self.options, self.encoder, self.splits, self.log = options, encoder, splits, log
        self.domain = domain
        self.config = _decoder_config(options, encoder, domain)
        self.verb_ids = {v: SPECIAL + i for i, v in enumerate(self.config.verbs)}
        self.rows = prepare(encoder, splits.samples["train"], splits.caches["train"], self.verb_ids, self.config.fixed)
        log(f"train: {len(self.rows[0])} of {len(splits.samples['train'])} samples usable")
        val_samples = splits.samples["validation"]
        rng = random.Random(options.seed)
        self.val_index = sorted(rng.sample(range(len(val_samples)), min(options.eval_samples, len(val_samples))))
        self.val_views = _validation_views(encoder, val_samples, splits.caches["validation"])
        self.decoder = PointerDecoder(self.config)
        self.params = sum(p.numel() for p in self.decoder.parameters())
        log(f"decoder parameters: {self.params:,}")
        self.optimizer = torch.optim.AdamW(self.decoder.parameters(), lr=options.resolved_lr(),
                                           weight_decay=options.weight_decay)

    def validate(self) -> float:
        from training.metrics import complete_match

        samples = self.splits.samples["validation"]
        self.decoder.eval()
        nlu = CachedNLU(self.encoder, self.decoder, self.splits.caches["validation"], samples, self.val_views,
                        self.domain)
        preds = nlu.predict_detailed([samples[i].source for i in self.val_index], num_beams=self.options.eval_beams)
        self.decoder.train()
        return complete_match([samples[i].target for i in self.val_index], [p.text for p in preds], self.domain)

    def _refresh_rows(self, step: int) -> None:
        """Chunks another process finished meanwhile join at the epoch boundary (`--cached-only`)."""
        from training.minilm_cache import load_cache

        splits, options = self.splits, self.options
        splits.caches["train"] = load_cache(Path(options.cache_dir), "train", splits.paths["train"],
                                            len(splits.samples["train"]), tuple(self.encoder.layers))
        self.rows = prepare(self.encoder, splits.samples["train"], splits.caches["train"], self.verb_ids,
                            self.config.fixed)
        self.log(f"  epoch at step {step}: {len(self.rows[0])} training samples cached")

    def step(self, rows: list[int], lr: float) -> float:
        """One optimizer step on these training rows; returns the loss."""
        import torch

        keep, views, targets = self.rows
        features, mask, copyable, tokens, labels = batch_tensors(self.splits.caches["train"], keep, views, targets, rows)
        for group in self.optimizer.param_groups:
            group["lr"] = lr
        logits = self.decoder(features, mask, copyable, tokens)
        loss = torch.nn.functional.cross_entropy(logits.reshape(-1, logits.shape[-1]), labels.reshape(-1))
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        if self.options.grad_clip:
            torch.nn.utils.clip_grad_norm_(self.decoder.parameters(), self.options.grad_clip)
        self.optimizer.step()
        return loss.item()

    def run(self) -> _Progress:
        """Train until --max-steps or the time budget; keep the best validated weights.

        Time-bounded run: the cosine schedule is planned for the steps the budget allows,
        re-estimated from the measured step time after the first 50 steps."""
        options, done = self.options, _Progress()
        started = time.perf_counter()
        deadline = started + options.max_minutes * 60
        planned = options.max_steps or 10**9
        total, order = planned, []
        self.decoder.train()
        while done.step < planned and time.perf_counter() < deadline:
            if not order:
                if options.cached_only and done.step and len(self.rows[0]) < len(self.splits.samples["train"]):
                    self._refresh_rows(done.step)
                order = list(range(len(self.rows[0])))
                random.shuffle(order)
            batch, order = order[: options.batch_size], order[options.batch_size :]
            loss = self.step(batch, learning_rate(options, done.step, total))
            done.step += 1
            if done.step == 50 and options.max_steps is None:
                per_step = (time.perf_counter() - started) / 50
                total = int(50 + 0.85 * (deadline - time.perf_counter()) / per_step)  # ~15% left to validation
                self.log(f"  {per_step * 1000:.0f} ms/step, planning {total} steps "
                         f"({total / math.ceil(len(self.rows[0]) / options.batch_size):.1f} epochs)")
            if done.step % 100 == 0:
                self.log(f"  step {done.step} loss {loss:.4f} lr {learning_rate(options, done.step, total):.2e} "
                         f"({time.perf_counter() - started:.0f} s)")
            if done.step % options.eval_every == 0 or done.step >= total:
                self._keep_if_best(done)
                if done.step >= total:
                    break
        done.seconds = time.perf_counter() - started
        return done

    def _keep_if_best(self, done: _Progress) -> None:
        score = self.validate()
        done.history.append({"step": done.step, "val_complete": score})
        self.log(f"  step {done.step}: validation complete {score:.2f} (best {max(done.best, score):.2f})")
        if score >= done.best:
            done.best, done.best_step = score, done.step
            done.best_state = {k: v.detach().clone() for k, v in self.decoder.state_dict().items()}


def _card(trainer: _Trainer, done: _Progress, encoder_weights: Path, command: str) -> dict:
    from dialog_agent.nlu.minilm.encoder import PIP_REQUIREMENT, file_sha256
    from dialog_agent.nlu.minilm.model import POINTER_RANKING

    options, splits = trainer.options, trainer.splits
    return {
        "encoder": {"package": PIP_REQUIREMENT, "weights_sha256": file_sha256(encoder_weights), "frozen": True},
        "encoder_layers": list(trainer.encoder.layers),
        "target_field": "meaning",
        "model_input": "no-labels",
        "decoding": "span-constrained pointer beam search",
        "length_penalty": 1.0,
        "fit_margin": POINTER_RANKING[0],
        "mend_phrases": POINTER_RANKING[1],
        "decoder_parameters": trainer.params,
        "data": {"path": str(options.data), "train_sha256": file_sha256(splits.paths["train"]),
                 "train_samples": len(splits.samples["train"]), "train_used": len(trainer.rows[0]),
                 "validation_sha256": file_sha256(splits.paths["validation"])},
        "options": recorded_options(options),
        "train_command": command,
        "train_seconds": round(done.seconds, 1),
        "steps": done.step,
        "best_step": done.best_step,
        "validation_subset_complete": done.best,
        "validation_history": done.history,
    }


def _say(line: str) -> None:
    print(line, flush=True)


def train(options: TrainOptions, command: str, log: Callable[[str], None] = _say) -> dict:
    """Train and write `options.out`; returns the model card ({} after a `--cache-only` part).
    Raises TrainError (encoder unusable), DataError or ValueError (data or cache unusable)."""
    import torch

    from dialog_agent.domains import DomainError
    from dialog_agent.domains.model_dir import card_entry, copy_domain
    from dialog_agent.nlu.minilm.files import save_model

    if options.threads:
        torch.set_num_threads(options.threads)
    domain = training_domain(options)
    splits = read_splits(options)
    encoder, files = load_encoder(options)
    torch.manual_seed(options.seed)
    random.seed(options.seed)
    if not _cache_features(options, encoder, splits, log):
        return {}
    trainer = _Trainer(options, encoder, splits, log, domain)
    done = trainer.run()
    trainer.decoder.load_state_dict(done.best_state if done.best_state is not None else trainer.decoder.state_dict())
    trainer.decoder.eval()
    card = {**_card(trainer, done, files.weights, command), "domain": card_entry(domain)}
    save_model(trainer.decoder, card, Path(options.out))
    try:
        copy_domain(domain, Path(options.out))
    except DomainError as error:
        raise TrainError(str(error)) from None
    log(f"wrote {options.out} (best step {done.best_step}, validation subset complete {done.best:.2f}, "
        f"{done.seconds:.0f} s)")
    return card
