"""Frozen-encoder features of a dataset split, computed once and kept in a safetensors file.

The MiniLM encoder is frozen, so its output for a training sample never changes: running it
once per dataset (minutes) instead of once per step leaves only the small decoder to train.
The file holds, per chosen hidden layer, all pieces of all samples back to back (fp16) plus
the row offsets; its metadata records the sha256 of the split file it was made from, so a
cache of another dataset is refused instead of silently used.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

from training.data import DataError, Sample, file_sha256

CACHE_KIND = "dialog-agent-minilm-features"


@dataclass
class FeatureCache:
    """Features of every sample: `rows(i)` is a (pieces, width) fp16 tensor."""

    features: "object"  # (total pieces, width) fp16
    offsets: "object"  # (samples + 1,) int64
    layers: tuple[int, ...]

    def rows(self, index: int):
        return self.features[int(self.offsets[index]) : int(self.offsets[index + 1])]

    def __len__(self) -> int:
        return len(self.offsets) - 1


def build_cache(encoder, samples: list[Sample], split_path: Path, out_file: Path, *, batch_size: int = 64,
                progress: bool = True) -> FeatureCache:
    """Run `encoder` over `samples` (length-sorted batches) and write `out_file`."""
    import torch
    from safetensors.torch import save_file

    from dialog_agent.nlu_io import parse_source

    sources = [parse_source(s.source) for s in samples]
    flags = [s.pointing for s in sources]
    utterances = [s.utterance for s in sources]
    lengths = [len(e.ids) for e in encoder.tokenizer.encode_batch(
        [("yes" if f else "no", u.lower()) for f, u in zip(flags, utterances)])]
    order = sorted(range(len(samples)), key=lambda i: lengths[i])
    pieces: list = [None] * len(samples)
    started = time.perf_counter()
    for n, start in enumerate(range(0, len(order), batch_size)):
        chunk = order[start : start + batch_size]
        encoded = encoder.tokenize([flags[i] for i in chunk], [utterances[i] for i in chunk])
        features = encoder.features(encoded).to(torch.float16)
        for row, i in enumerate(chunk):
            pieces[i] = features[row, : lengths[i]].clone()
        if progress and n % 100 == 0:
            done = start + len(chunk)
            print(f"  features {done}/{len(samples)} ({time.perf_counter() - started:.0f} s)", flush=True)
    offsets = torch.zeros(len(samples) + 1, dtype=torch.long)
    offsets[1:] = torch.cumsum(torch.tensor(lengths, dtype=torch.long), 0)
    flat = torch.cat(pieces, dim=0).contiguous()
    out_file = Path(out_file)
    out_file.parent.mkdir(parents=True, exist_ok=True)
    tmp = out_file.with_suffix(".tmp")
    meta = {"kind": CACHE_KIND, "split_sha256": file_sha256(split_path), "samples": str(len(samples)),
            "layers": ",".join(str(i) for i in encoder.layers)}
    save_file({"features": flat, "offsets": offsets}, str(tmp), metadata=meta)
    tmp.replace(out_file)
    return FeatureCache(flat, offsets, tuple(encoder.layers))


def load_cache(cache_file: Path, split_path: Path, samples: int, layers: tuple[int, ...]) -> FeatureCache:
    """Read a cache written by `build_cache` for exactly this split file (DataError otherwise)."""
    from safetensors import safe_open

    cache_file = Path(cache_file)
    with safe_open(str(cache_file), framework="pt") as handle:
        meta = handle.metadata() or {}
        if meta.get("kind") != CACHE_KIND:
            raise DataError(f"{cache_file}: not a MiniLM feature cache")
        if meta.get("split_sha256") != file_sha256(split_path) or meta.get("samples") != str(samples):
            raise DataError(f"{cache_file}: made from another version of {split_path}; delete it to rebuild")
        if meta.get("layers") != ",".join(str(i) for i in layers):
            raise DataError(f"{cache_file}: holds layers {meta.get('layers')}, wanted {layers}")
        return FeatureCache(handle.get_tensor("features"), handle.get_tensor("offsets"), layers)
