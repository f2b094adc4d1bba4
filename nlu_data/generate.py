"""Generate the NLU dataset: category quotas, sampling, duplicate control, atomic writing.

Shares follow the published training set (Table 2 of Constantin et al. 2022) so every category and
every one of the seven responses is well represented; each split draws only from its own
narration file. The same seed gives byte-identical JSONL.
"""
from __future__ import annotations

import hashlib
import json
import os
import random
import re
import shutil
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

from nlu_data.builder import Builder
from nlu_data.corpus import Corpus
from nlu_data.narrations import read_narrations, read_noun_classes, read_verb_classes
from nlu_data.records import CATEGORIES, RESPONSE_KEYS, Sample

if TYPE_CHECKING:
    from dialog_agent.domains import Domain

GENERATOR_VERSION = "1.0"
PUBLISHED_TRAIN = {
    "api_one_nopoint": 28352, "api_one_point": 9143, "api_two_nopoint": 4275,
    "api_two_point": 1313, "clarification": 22633,
}
DEFAULT_TRAIN_SIZE = sum(PUBLISHED_TRAIN.values())  # 65,716
DEFAULT_VAL_SIZE = 3000  # for DEFAULT_TRAIN_SIZE and larger training sets
TWO_ENTITY_CLARIFICATION_SHARE = 0.15
SPLIT_FILES = {"train": "train_narrations.csv", "validation": "validation_narrations.csv"}
DATASET_FILES = ("train.jsonl", "validation.jsonl", "meta.json")


def default_val_size(size: int) -> int:
    """Validation samples for `size` training samples when none are asked for: 3,000 from
    the published size up, proportionally fewer below it, so a small set is never mostly
    validation (2,000 train -> 91 validation)."""
    return min(DEFAULT_VAL_SIZE, max(1, round(size * DEFAULT_VAL_SIZE / DEFAULT_TRAIN_SIZE)))


def category_quotas(size: int) -> dict[str, int]:
    """Split `size` over the categories in the published shares (largest remainder)."""
    total = DEFAULT_TRAIN_SIZE
    raw = {k: size * v / total for k, v in PUBLISHED_TRAIN.items()}
    quotas = {k: int(v) for k, v in raw.items()}
    for key in sorted(raw, key=lambda k: raw[k] - quotas[k], reverse=True)[: size - sum(quotas.values())]:
        quotas[key] += 1
    return quotas


def _response_quotas(n: int) -> dict[str, int]:
    base, extra = divmod(n, len(RESPONSE_KEYS))
    return {key: base + (1 if i < extra else 0) for i, key in enumerate(RESPONSE_KEYS)}


_PUNCT = re.compile(r"[^a-z0-9' ]+")


def _conflict_key(source: str) -> str:
    """Sources that a model cannot tell apart (case, punctuation, spacing) share a key."""
    flag, labels, utterance = source.split("|", 2)
    labels = ",".join(l.strip() for l in labels.split(",") if l.strip())
    return f"{flag.strip().lower()}|{labels}|{' '.join(_PUNCT.sub(' ', utterance.lower()).split())}"


class SplitGenerator:
    """Draws samples for one split until every quota is met."""

    def __init__(self, builder: Builder, rng: random.Random) -> None:
        self.builder = builder
        self.rng = rng
        self.meaning_of: dict[str, str] = {}
        self.sources: set[str] = set()

    def _accept(self, sample: Sample | None, category: str, template: str | None) -> bool:
        if sample is None or sample.category != category or sample.template != template:
            return False
        key = _conflict_key(sample.source)
        known = self.meaning_of.get(key)
        if known is not None and known != sample.meaning:
            return False  # same words, other meaning: would teach the model a contradiction
        if sample.source in self.sources:
            return False
        self.meaning_of[key] = sample.meaning
        self.sources.add(sample.source)
        return True

    def _draw(self, n: int, category: str, template: str | None, make) -> list[Sample]:
        out: list[Sample] = []
        attempts = 0
        while len(out) < n:
            attempts += 1
            if attempts > 200 * n + 1000:
                raise RuntimeError(f"cannot fill the quota of {category}/{template}: {len(out)}/{n}")
            sample = make()
            if self._accept(sample, category, template):
                out.append(sample)
        return out

    def generate(self, size: int) -> list[Sample]:
        b, rng = self.builder, self.rng
        q = category_quotas(size)
        samples: list[Sample] = []
        samples += self._draw(q["api_one_nopoint"], "api_one_nopoint", None, lambda: b.one_entity(False, "api", rng))
        samples += self._draw(q["api_one_point"], "api_one_point", None, lambda: b.one_entity(True, "api", rng))
        samples += self._draw(q["api_two_nopoint"], "api_two_nopoint", None, lambda: b.two_entity(False, "api", rng))
        samples += self._draw(q["api_two_point"], "api_two_point", None, lambda: b.two_entity(True, "api", rng))
        for key, n in _response_quotas(q["clarification"]).items():
            n_two = int(round(n * TWO_ENTITY_CLARIFICATION_SHARE))
            samples += self._draw(n - n_two, "clarification", key, lambda k=key: b.one_entity(True, k, rng))
            samples += self._draw(n_two, "clarification", key, lambda k=key: b.two_entity(True, k, rng))
        rng.shuffle(samples)
        return samples


def load_corpus(epic: Path | None, split: str, domain: "Domain | str | Path | None" = None) -> Corpus:
    """The usable tasks of one split's activities: the domain's phrases, or (the kitchen)
    the narration file of `epic` (None: the domain's own EPIC folder)."""
    from dialog_agent.domains import load_domain
    from nlu_data.activities import phrase_corpus

    domain = load_domain(domain)
    if domain.activities.phrases:
        return phrase_corpus(domain, split)
    epic = epic if epic is not None else domain.activities.epic_dir
    if epic is None:
        raise ValueError(f"{domain.path}: the domain has no activities to generate requests from")
    narrations = read_narrations(epic / SPLIT_FILES[split])
    verbs = read_verb_classes(epic / "verb_classes.csv")
    nouns = read_noun_classes(epic / "noun_classes.csv")
    return Corpus(narrations, verbs, nouns, domain)


def generate_split(epic: Path | None, split: str, size: int, seed: int, verb_balance: float = 1.0,
                   domain: "Domain | str | Path | None" = None) -> list[Sample]:
    """All samples of one split, built from that split's activities only
    (`verb_balance`: see corpus.TaskPicker; `domain`: default the kitchen)."""
    corpus = load_corpus(epic, split, domain)
    rng = random.Random(f"dialog-agent-nlu/{seed}/{split}")
    return SplitGenerator(Builder(corpus, verb_balance), rng).generate(size)


def _jsonl(samples: list[Sample]) -> bytes:
    return "".join(json.dumps(s.as_dict(), ensure_ascii=False) + "\n" for s in samples).encode("utf-8")


def holds_dataset(out: Path) -> bool:
    return out.exists() and any((out / name).exists() for name in DATASET_FILES + ("hf",))


def check_out(out: Path, overwrite: bool) -> None:
    """Refuse an `out` that would lose files, before any work is done: a file, a dataset
    (unless `overwrite`), or a non-empty folder that holds no dataset (never replaced)."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise FileExistsError(f"{out} exists and is not a directory")
    if holds_dataset(out) and not overwrite:
        raise FileExistsError(f"{out} already holds a dataset (use --overwrite to replace it)")
    if out.is_dir() and not holds_dataset(out) and any(out.iterdir()):
        raise FileExistsError(f"{out} is not empty and holds no dataset: refusing to replace it")


def write_dataset(out: Path, splits: dict[str, list[Sample]], seed: int, *, overwrite: bool,
                  with_hf: bool = True, verb_balance: float = 1.0, domain: "Domain | None" = None) -> dict:
    """Write JSONL, meta.json and the `datasets` copy into a temp dir beside `out`, then
    move it in: an interrupted run leaves no half dataset behind."""
    out = Path(out)
    check_out(out, overwrite)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.parent))
    try:
        meta = {"generator_version": GENERATOR_VERSION, "seed": seed, "verb_balance": verb_balance,
                "sizes": {}, "sha256": {}, "categories": {}}
        if domain is not None and domain.name != "kitchen":  # the kitchen's meta stays as it was
            meta["domain"] = {"name": domain.name, "sha256": domain.sha256}
        for split, samples in splits.items():
            data = _jsonl(samples)
            (tmp / f"{split}.jsonl").write_bytes(data)
            meta["sizes"][split] = len(samples)
            meta["sha256"][f"{split}.jsonl"] = hashlib.sha256(data).hexdigest()
            counts: dict[str, int] = {c: 0 for c in CATEGORIES}
            for s in samples:
                counts[s.category] += 1
            meta["categories"][split] = counts
        (tmp / "meta.json").write_text(json.dumps(meta, indent=2) + "\n", encoding="utf-8")
        if with_hf:
            _write_hf(tmp, splits)
        if out.exists():
            backup = out.parent / f".{out.name}.old-{os.getpid()}"
            out.rename(backup)
            tmp.rename(out)
            shutil.rmtree(backup, ignore_errors=True)
        else:
            tmp.rename(out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return meta


def _write_hf(directory: Path, splits: dict[str, list[Sample]]) -> None:
    from datasets import Dataset, DatasetDict
    from datasets.utils.logging import disable_progress_bar

    disable_progress_bar()

    dd = DatasetDict({
        split: Dataset.from_list([s.as_dict() for s in samples]) for split, samples in splits.items()
    })
    dd.save_to_disk(str(directory / "hf"))
