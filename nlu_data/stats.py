"""Statistics of a generated dataset, as in Table 2 of Constantin et al. plus what diversity needs:
categories x splits, responses, and the numbers of distinct verbs, nouns and frames."""
from __future__ import annotations

import json
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from nlu_data.records import CATEGORIES, RESPONSE_KEYS

CATEGORY_TITLES = {
    "api_one_nopoint": "API call one entity w/o pointing",
    "api_one_point": "API call one entity w/ pointing",
    "api_two_nopoint": "API call two entities w/o pointing",
    "api_two_point": "API call two entities w/ pointing",
    "clarification": "Ambiguity resolution through follow-up question",
}
SPLITS = ("train", "validation")


class DatasetReadError(ValueError):
    """A dataset directory or JSONL line that cannot be read (names file and line)."""


@dataclass
class SplitStats:
    size: int = 0
    categories: Counter = field(default_factory=Counter)
    templates: Counter = field(default_factory=Counter)
    verbs: set = field(default_factory=set)
    nouns: set = field(default_factory=set)
    frames: set = field(default_factory=set)
    surface_verbs: set = field(default_factory=set)
    utterances: set = field(default_factory=set)
    hints: set = field(default_factory=set)


def read_split(path: Path) -> SplitStats:
    stats = SplitStats()
    with path.open(encoding="utf-8") as handle:
        for number, line in enumerate(handle, start=1):
            if not line.strip():
                continue
            try:
                sample = json.loads(line)
                category = sample["category"]
                stats.categories[category] += 1
                stats.templates[sample["template"]] += 1
                stats.verbs.add(sample["verb"])
                stats.nouns.update(sample["nouns"])
                stats.frames.add(sample["frame"])
                stats.surface_verbs.add(sample["surface_verb"])
                stats.utterances.add(sample["source"].split("|", 2)[2].strip().lower())
                if sample.get("hint"):
                    stats.hints.add(sample["hint"])
            except (json.JSONDecodeError, KeyError, TypeError) as error:
                raise DatasetReadError(f"{path}:{number}: not a dataset sample ({error})") from None
            stats.size += 1
    return stats


def dataset_stats(directory: Path) -> dict[str, SplitStats]:
    directory = Path(directory)
    if not directory.is_dir():
        raise DatasetReadError(f"{directory}: no such dataset directory")
    found = {s: directory / f"{s}.jsonl" for s in SPLITS if (directory / f"{s}.jsonl").is_file()}
    if not found:
        raise DatasetReadError(f"{directory}: holds no train.jsonl or validation.jsonl")
    return {split: read_split(path) for split, path in found.items()}


def random_samples(directory: Path, split: str, per_category: int, seed: int = 0) -> dict[str, list[dict]]:
    """`per_category` random samples of each category of one split (for eyeballing quality)."""
    import random

    path = Path(directory) / f"{split}.jsonl"
    if not path.is_file():
        raise DatasetReadError(f"{path}: no such file")
    by_category: dict[str, list[dict]] = {c: [] for c in CATEGORIES}
    with path.open(encoding="utf-8") as handle:
        for number, line in enumerate(handle, start=1):
            try:
                sample = json.loads(line)
                by_category.setdefault(sample["category"], []).append(sample)
            except (json.JSONDecodeError, KeyError, TypeError) as error:
                raise DatasetReadError(f"{path}:{number}: not a dataset sample ({error})") from None
    rng = random.Random(seed)
    return {c: rng.sample(rows, min(per_category, len(rows))) for c, rows in by_category.items()}


def render_samples(samples: dict[str, list[dict]], console) -> None:
    from rich.table import Table

    for category, rows in samples.items():
        table = Table(title=f"{CATEGORY_TITLES.get(category, category)}: random samples", show_lines=False)
        table.add_column("source")
        table.add_column("meaning")
        table.add_column("target")
        for row in rows:
            table.add_row(row["source"], row["meaning"], row["target"])
        console.print(table)


def render_tables(stats: dict[str, SplitStats], console) -> None:
    """Print the tables with rich (the CLI passes its console)."""
    from rich.table import Table

    splits = list(stats)
    table = Table(title="NLU dataset (cf. Constantin et al. 2022, Table 2)")
    table.add_column("Response")
    for split in splits:
        table.add_column(split.capitalize(), justify="right")
    for category in CATEGORIES:
        table.add_row(CATEGORY_TITLES[category], *(f"{stats[s].categories[category]:,}" for s in splits))
    table.add_row("Total", *(f"{stats[s].size:,}" for s in splits), style="bold")
    console.print(table)

    responses = Table(title="Clarification responses (DESIGN §3)")
    responses.add_column("Template")
    for split in splits:
        responses.add_column(split.capitalize(), justify="right")
    for key in RESPONSE_KEYS:
        responses.add_row(key, *(f"{stats[s].templates[key]:,}" for s in splits))
    console.print(responses)

    diversity = Table(title="Diversity (distinct values)")
    diversity.add_column("What")
    for split in splits:
        diversity.add_column(split.capitalize(), justify="right")
    rows = [
        ("API verbs (actions)", lambda s: len(s.verbs)),
        ("surface verbs", lambda s: len(s.surface_verbs)),
        ("EPIC nouns", lambda s: len(s.nouns)),
        ("object hints", lambda s: len(s.hints)),
        ("utterance frames", lambda s: len(s.frames)),
        ("response templates", lambda s: sum(1 for k in RESPONSE_KEYS if s.templates[k])),
        ("distinct utterances", lambda s: len(s.utterances)),
    ]
    for title, value in rows:
        diversity.add_row(title, *(f"{value(stats[s]):,}" for s in splits))
    console.print(diversity)
