"""Frozen-encoder features of a dataset split, computed once and kept in safetensors files.

The MiniLM encoder is frozen, so its output for a training sample never changes: running it
once per dataset instead of once per step leaves only the small decoder to train.

The split is cut into chunks of `CHUNK` samples in a fixed random order (so any set of
finished chunks is an unbiased sample of the split) and each chunk is written as soon as it
is done (`DIR/<split>.<layers>.<chunk>.safetensors`): several processes can share the work
(`part=(k, n)` takes every n-th chunk), an interrupted run keeps what it finished, and
training may start on the chunks finished so far. Each file's metadata records the sha256 of
the split file it was made from, so a cache of another dataset is refused, never used.
"""
from __future__ import annotations

import random
import time
from dataclasses import dataclass
from pathlib import Path

from training.data import DataError, Sample, file_sha256

CACHE_KIND = "dialog-agent-minilm-features"
CHUNK = 2048


@dataclass
class FeatureCache:
    """Features of the cached samples: `rows(i)` is sample i's (pieces, width) fp16 tensor."""

    by_sample: dict  # sample index -> tensor
    width: int

    def rows(self, index: int):
        return self.by_sample[index]

    def __contains__(self, index: int) -> bool:
        return index in self.by_sample

    def __len__(self) -> int:
        return len(self.by_sample)


def parse_chunks(text: str) -> set[int]:
    """`0-23,25` -> {0, ..., 23, 25} (ValueError on anything else)."""
    out: set[int] = set()
    for part in text.split(","):
        first, _, last = part.strip().partition("-")
        if not first.isdigit() or (last and not last.isdigit()):
            raise ValueError(f"chunk list {text!r}: expected numbers and ranges like 0-23,25")
        out.update(range(int(first), int(last or first) + 1))
    return out


def chunk_order(samples: int, seed: int = 0) -> list[list[int]]:
    """The sample indices of each chunk (a fixed shuffle, then cut into CHUNK-sized pieces)."""
    order = list(range(samples))
    random.Random(seed).shuffle(order)
    return [order[i : i + CHUNK] for i in range(0, samples, CHUNK)]


def _tag(layers) -> str:
    return "l" + "-".join(str(i) for i in layers)


def chunk_file(cache_dir: Path, split: str, layers, chunk: int) -> Path:
    return Path(cache_dir) / f"{split}.{_tag(layers)}.{chunk:03d}.safetensors"


def build_cache(encoder, samples: list[Sample], split_path: Path, cache_dir: Path, split: str, *,
                part: tuple[int, int] = (0, 1), chunks: set[int] | None = None, batch_size: int = 64,
                progress: bool = True) -> None:
    """Encode the chunks of `part` (and of `chunks`, if given) not on disk yet, writing each when done."""
    import torch
    from safetensors.torch import save_file

    from dialog_agent.nlu_io import parse_source

    digest = file_sha256(split_path)
    started = time.perf_counter()
    for number, chunk in enumerate(chunk_order(len(samples))):
        out_file = chunk_file(cache_dir, split, encoder.layers, number)
        if number % part[1] != part[0] or (chunks is not None and number not in chunks) or out_file.is_file():
            continue
        sources = [parse_source(samples[i].source) for i in chunk]
        pairs = [("yes" if s.pointing else "no", s.utterance.lower()) for s in sources]
        lengths = [len(e.ids) for e in encoder.tokenizer.encode_batch(pairs)]
        order = sorted(range(len(chunk)), key=lambda r: lengths[r])
        pieces: list = [None] * len(chunk)
        for start in range(0, len(order), batch_size):
            rows = order[start : start + batch_size]
            encoded = encoder.tokenize([sources[r].pointing for r in rows], [sources[r].utterance for r in rows])
            features = torch.from_numpy(encoder.features(encoded)).to(torch.float16)
            for b, r in enumerate(rows):
                pieces[r] = features[b, : lengths[r]].clone()
        offsets = torch.zeros(len(chunk) + 1, dtype=torch.long)
        offsets[1:] = torch.cumsum(torch.tensor(lengths, dtype=torch.long), 0)
        out_file.parent.mkdir(parents=True, exist_ok=True)
        tmp = out_file.with_suffix(".tmp")
        meta = {"kind": CACHE_KIND, "split_sha256": digest, "samples": str(len(samples)),
                "layers": ",".join(str(i) for i in encoder.layers)}
        save_file({"features": torch.cat(pieces).contiguous(), "offsets": offsets,
                   "indices": torch.tensor(chunk, dtype=torch.long)}, str(tmp), metadata=meta)
        tmp.replace(out_file)
        if progress:
            print(f"  {split} chunk {number} written ({time.perf_counter() - started:.0f} s)", flush=True)


def load_cache(cache_dir: Path, split: str, split_path: Path, samples: int, layers,
               chunks: set[int] | None = None) -> FeatureCache:
    """The chunks on disk (those of `chunks`, if given) for exactly this split file (DataError
    when one was made from another)."""
    from safetensors import safe_open

    digest = file_sha256(split_path)
    by_sample: dict = {}
    width = 0
    for number in range(len(chunk_order(samples))):
        path = chunk_file(cache_dir, split, layers, number)
        if (chunks is not None and number not in chunks) or not path.is_file():
            continue
        with safe_open(str(path), framework="pt") as handle:
            meta = handle.metadata() or {}
            if meta.get("kind") != CACHE_KIND:
                raise DataError(f"{path}: not a MiniLM feature cache")
            if meta.get("split_sha256") != digest or meta.get("samples") != str(samples):
                raise DataError(f"{path}: made from another version of {split_path}; delete it to rebuild")
            features = handle.get_tensor("features")
            offsets = handle.get_tensor("offsets").tolist()
            for row, index in enumerate(handle.get_tensor("indices").tolist()):
                by_sample[index] = features[offsets[row] : offsets[row + 1]]
            width = features.shape[1]
    return FeatureCache(by_sample, width)
