"""What `dialog-agent eval` scores: aligned (source, reference target) pairs from any of the
formats people hold them in.

- a dataset directory of `dialog-agent data generate` (its `<split>.jsonl`);
- a JSONL file whose objects have at least `source` and `target` (other fields are ignored,
  so a hand-written test set needs no meaning or category);
- the paper's parallel format: `PREFIX.source` and `PREFIX.target`, line i with line i
  (given as `--data PREFIX`, or as `--source F --target F`).

Every problem is a `DataError` naming the file (and line): a missing file, files of different
lengths, an empty line inside the data, a source that is not `p | objects | utterance`.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from dialog_agent.nlu_io import SourceFormatError, parse_source
from training.data import DataError, jsonl_records


@dataclass(frozen=True)
class EvalSet:
    """Aligned sources and references, and where they came from (for the report title)."""

    sources: tuple[str, ...]
    references: tuple[str, ...]
    origin: str


def _check_source(text: str, where: str) -> None:
    try:
        parse_source(text)
    except SourceFormatError as error:
        raise DataError(f"{where}: {error}") from None


def _read_lines(path: Path) -> list[str]:
    if not path.is_file():
        raise DataError(f"{path}: no such file")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise DataError(f"{path}: not UTF-8 text") from None
    lines = text.split("\n")
    if lines and lines[-1] == "":  # the newline that ends the last line
        lines.pop()
    return [line.rstrip("\r") for line in lines]


def read_parallel(source: Path, target: Path, limit: int | None = None) -> EvalSet:
    """The paper's format: one source per line in `source`, its reference on the same line of `target`."""
    source, target = Path(source), Path(target)
    sources, references = _read_lines(source), _read_lines(target)
    if len(sources) != len(references):
        raise DataError(f"{source} has {len(sources)} lines but {target} has {len(references)}: "
                        "the files must be aligned line by line")
    if not sources:
        raise DataError(f"{source}: holds no samples")
    for number, (src, ref) in enumerate(zip(sources, references), start=1):
        if not src.strip():
            raise DataError(f"{source}:{number}: empty line")
        if not ref.strip():
            raise DataError(f"{target}:{number}: empty line")
        _check_source(src, f"{source}:{number}")
    if limit is not None:
        sources, references = sources[:limit], references[:limit]
    return EvalSet(tuple(sources), tuple(references), f"{source} + {target}")


def read_pairs_jsonl(path: Path, limit: int | None = None) -> EvalSet:
    """JSONL whose objects carry `source` and `target` strings (anything else is ignored)."""
    path = Path(path)
    sources: list[str] = []
    references: list[str] = []
    for number, record in jsonl_records(path, _read_lines(path), ("source", "target")):
        _check_source(record["source"], f"{path}:{number}")
        sources.append(record["source"])
        references.append(record["target"])
        if limit is not None and len(sources) >= limit:
            break
    if not sources:
        raise DataError(f"{path}: holds no samples")
    return EvalSet(tuple(sources), tuple(references), str(path))


def _prefix_files(prefix: Path) -> tuple[Path, Path]:
    return prefix.with_name(prefix.name + ".source"), prefix.with_name(prefix.name + ".target")


def load_eval_set(data: str | Path | None = None, *, source: str | Path | None = None,
                  target: str | Path | None = None, split: str = "validation",
                  limit: int | None = None) -> EvalSet:
    """Resolve `--data` (directory, JSONL file or parallel PREFIX) or `--source/--target`."""
    if source is not None or target is not None:
        if data is not None:
            raise DataError("give either --data or --source/--target, not both")
        if source is None or target is None:
            raise DataError("--source and --target go together (the paper's parallel files)")
        return read_parallel(Path(source), Path(target), limit)
    if data is None:
        raise DataError("nothing to evaluate: give --data DIR|FILE|PREFIX or --source F --target F")
    data = Path(data)
    if data.is_dir():
        path = data / f"{split}.jsonl"
        if not path.is_file():
            raise DataError(f"{data} holds no {split}.jsonl: not a dataset directory (see `dialog-agent data generate`)")
        return read_pairs_jsonl(path, limit)
    if data.is_file():
        if data.suffix in (".source", ".target"):
            return read_parallel(*_prefix_files(data.with_suffix("")), limit)
        return read_pairs_jsonl(data, limit)
    source_file, target_file = _prefix_files(data)
    if source_file.is_file() and target_file.is_file():
        return read_parallel(source_file, target_file, limit)
    if source_file.is_file() or target_file.is_file():
        missing = target_file if source_file.is_file() else source_file
        raise DataError(f"{missing}: no such file (a parallel PREFIX needs both PREFIX.source and PREFIX.target)")
    raise DataError(f"{data}: no such file, directory or parallel PREFIX (.source/.target)")
