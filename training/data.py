"""Reading the NLU dataset written by `dialog-agent data generate` (JSONL, one sample a line).

A dataset directory holds `train.jsonl` and `validation.jsonl` (plus a `datasets` copy and
metadata we do not need). Each line: source, meaning, target, category, template,
narration. Bad lines are reported with file and line number, never as a traceback.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Iterator, Sequence

from dialog_agent.checksums import file_sha256  # noqa: F401 (model cards name their data by it)

REQUIRED_FIELDS = ("source", "meaning", "target", "category")
CATEGORIES = ("api_one_nopoint", "api_one_point", "api_two_nopoint", "api_two_point", "clarification")
METADATA_FILES = ("meta.json", "metadata.json", "stats.json", "dataset_info.json", "manifest.json")


class DataError(ValueError):
    """A dataset file or directory that cannot be used (message names the file and line)."""


@dataclass(frozen=True)
class Sample:
    source: str
    meaning: str
    target: str
    category: str
    template: str | None = None

    @property
    def pointing(self) -> bool:
        return self.source.strip().lower().startswith("yes")

    @property
    def is_clarification(self) -> bool:
        return self.template is not None or self.category == "clarification"


def jsonl_records(path: Path, lines: Iterable[str], fields: Sequence[str]) -> Iterator[tuple[int, dict]]:
    """(line number, object) for each non-empty JSONL line whose `fields` are non-empty
    strings; any other line is a DataError naming path:line."""
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except json.JSONDecodeError as error:
            raise DataError(f"{path}:{number}: not valid JSON ({error.msg})") from None
        if not isinstance(record, dict):
            raise DataError(f"{path}:{number}: expected a JSON object")
        for name in fields:
            if not isinstance(record.get(name), str) or not record[name].strip():
                raise DataError(f"{path}:{number}: field {name!r} missing or not a non-empty string")
        yield number, record


def read_jsonl(path: Path, limit: int | None = None) -> list[Sample]:
    path = Path(path)
    if not path.is_file():
        raise DataError(f"{path}: no such file")
    samples: list[Sample] = []
    with path.open(encoding="utf-8") as handle:
        for _, record in jsonl_records(path, handle, REQUIRED_FIELDS):
            template = record.get("template")
            samples.append(
                Sample(
                    source=record["source"],
                    meaning=record["meaning"],
                    target=record["target"],
                    category=record["category"],
                    template=template if isinstance(template, str) and template else None,
                )
            )
            if limit is not None and len(samples) >= limit:
                break
    if not samples:
        raise DataError(f"{path}: holds no samples")
    return samples


def split_file(data: Path, split: str) -> Path:
    """`DIR` -> `DIR/<split>.jsonl`; a file is used as it is."""
    data = Path(data)
    if data.is_file():
        return data
    if not data.exists():
        raise DataError(f"{data}: no such file or directory")
    path = data / f"{split}.jsonl"
    if not path.is_file():
        raise DataError(f"{data} holds no {split}.jsonl: not a dataset directory (see `dialog-agent data generate`)")
    return path


def dataset_metadata(data_dir: Path) -> dict:
    """Seed and generator settings, from whichever metadata file the generator wrote."""
    data_dir = Path(data_dir)
    for name in METADATA_FILES:
        path = data_dir / name
        if path.is_file():
            try:
                meta = json.loads(path.read_text(encoding="utf-8"))
            except json.JSONDecodeError:
                continue
            if isinstance(meta, dict):
                keep = {k: v for k, v in meta.items() if isinstance(v, (str, int, float, bool)) or k in ("seed", "size")}
                return {"file": name, **keep}
    return {}
