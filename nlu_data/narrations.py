"""Read the EPIC-KITCHENS-100 narration and class tables, failing on bad rows with one line.

A narration row is `narration, verb, verb_class, nouns, noun_classes`; the list columns are
Python literals (`['spoon:wooden', 'bowl']`). Everything downstream trusts what this module
returns, so a malformed file is reported here with its path and line number.
"""
from __future__ import annotations

import ast
import csv
from dataclasses import dataclass
from pathlib import Path

NARRATION_COLUMNS = ("narration", "verb", "verb_class", "nouns", "noun_classes")


class NarrationFileError(ValueError):
    """A missing or malformed narration/class file; the message names the file and line."""


@dataclass(frozen=True)
class Narration:
    text: str
    verb: str  # surface verb with particles, e.g. "pick-up"
    verb_class: int
    nouns: tuple[str, ...]  # "noun:modifier" forms
    noun_classes: tuple[int, ...]
    line: int  # line number in its file, for metadata and error messages


@dataclass(frozen=True)
class NounClass:
    key: str
    instances: tuple[str, ...]
    category: str


def _open_rows(path: Path, columns: tuple[str, ...]):
    if not path.is_file():
        raise NarrationFileError(f"{path}: file not found")
    try:
        handle = path.open(encoding="utf-8", newline="")
        reader = csv.reader(handle)
        header = next(reader, None)
    except (OSError, UnicodeDecodeError) as error:
        raise NarrationFileError(f"{path}: cannot read: {error}") from None
    if header is None or tuple(h.strip() for h in header[: len(columns)]) != columns:
        handle.close()
        raise NarrationFileError(
            f"{path}:1: expected header {','.join(columns)}, got {','.join(header or [])!r}"
        )
    return handle, reader


def _literal_list(value: str, path: Path, line: int, column: str) -> list:
    try:
        parsed = ast.literal_eval(value)
    except (ValueError, SyntaxError):
        raise NarrationFileError(f"{path}:{line}: column {column} is not a list: {value!r}") from None
    if not isinstance(parsed, list):
        raise NarrationFileError(f"{path}:{line}: column {column} is not a list: {value!r}")
    return parsed


def read_narrations(path: Path) -> list[Narration]:
    """All rows of a narrations CSV, in file order."""
    path = Path(path)
    handle, reader = _open_rows(path, NARRATION_COLUMNS)
    rows: list[Narration] = []
    with handle:
        try:
            for index, row in enumerate(reader, start=2):
                if not row or not any(cell.strip() for cell in row):
                    continue
                if len(row) != len(NARRATION_COLUMNS):
                    raise NarrationFileError(
                        f"{path}:{index}: expected {len(NARRATION_COLUMNS)} columns, got {len(row)}"
                    )
                text, verb, verb_class, nouns, noun_classes = row
                if not verb_class.strip().isdigit():
                    raise NarrationFileError(
                        f"{path}:{index}: column verb_class is not a number: {verb_class!r}"
                    )
                noun_list = _literal_list(nouns, path, index, "nouns")
                class_list = _literal_list(noun_classes, path, index, "noun_classes")
                if len(noun_list) != len(class_list) or not all(
                    isinstance(n, str) for n in noun_list
                ) or not all(isinstance(c, int) for c in class_list):
                    raise NarrationFileError(
                        f"{path}:{index}: nouns and noun_classes do not match: {nouns!r} / {noun_classes!r}"
                    )
                rows.append(Narration(
                    text=" ".join(text.lower().split()), verb=verb.strip().lower(),
                    verb_class=int(verb_class), nouns=tuple(n.strip().lower() for n in noun_list),
                    noun_classes=tuple(class_list), line=index,
                ))
        except csv.Error as error:
            raise NarrationFileError(f"{path}:{reader.line_num}: malformed CSV: {error}") from None
    if not rows:
        raise NarrationFileError(f"{path}: no narration rows")
    return rows


def read_verb_classes(path: Path) -> dict[int, tuple[str, tuple[str, ...]]]:
    """verb class id -> (key, surface verb instances)."""
    path = Path(path)
    handle, reader = _open_rows(path, ("id", "key", "instances", "category"))
    table: dict[int, tuple[str, tuple[str, ...]]] = {}
    with handle:
        for index, row in enumerate(reader, start=2):
            if not row:
                continue
            if len(row) < 3 or not row[0].strip().isdigit():
                raise NarrationFileError(f"{path}:{index}: expected id,key,instances,category")
            instances = _literal_list(row[2], path, index, "instances")
            table[int(row[0])] = (row[1].strip(), tuple(str(i) for i in instances))
    return table


def read_noun_classes(path: Path) -> dict[int, NounClass]:
    """noun class id -> NounClass (key, instances, category)."""
    path = Path(path)
    handle, reader = _open_rows(path, ("id", "key", "instances", "category"))
    table: dict[int, NounClass] = {}
    with handle:
        for index, row in enumerate(reader, start=2):
            if not row:
                continue
            if len(row) < 4 or not row[0].strip().isdigit():
                raise NarrationFileError(f"{path}:{index}: expected id,key,instances,category")
            instances = _literal_list(row[2], path, index, "instances")
            table[int(row[0])] = NounClass(row[1].strip(), tuple(map(str, instances)), row[3].strip())
    return table
