"""Read the EPIC-KITCHENS-100 narration and class tables, failing on bad rows with one line.

A narration row is `narration, verb, verb_class, nouns, noun_classes`; the list columns are
Python list literals (`['spoon:wooden', 'bowl']`, `[13, 3]`). They are read by a small
linear-time parser of exactly that form (quoted strings or whole numbers), never by
`ast.literal_eval`, whose cost on a hostile cell is unbounded. Everything downstream trusts
what this module returns, so a malformed file is reported here with its path and line
number, including a field over the CSV field size limit.
"""
from __future__ import annotations

import csv
import re
from dataclasses import dataclass
from pathlib import Path

NARRATION_COLUMNS = ("narration", "verb", "verb_class", "nouns", "noun_classes")
MAX_LIST_ITEMS = 10_000
_QUOTE_CHARS = 80
# One list item: a single- or double-quoted string (backslash escapes) or a whole number.
_ITEM = re.compile(r"""\s*(?:'((?:[^'\\]|\\.)*)'|"((?:[^"\\]|\\.)*)"|(-?\d{1,18}))\s*""", re.S)
_CLASS_ID = re.compile(r"[0-9]{1,9}")  # ASCII digits: "²".isdigit() is True, int("²") fails
_ESCAPE = re.compile(r"\\(.)", re.S)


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
        header = next(_rows(reader, path, handle), (1, None))[1]
        reader = _rows(reader, path, handle, start=1)
    except (OSError, UnicodeDecodeError) as error:
        raise NarrationFileError(f"{path}: cannot read: {error}") from None
    if header is None or tuple(h.strip() for h in header[: len(columns)]) != columns:
        handle.close()
        raise NarrationFileError(
            f"{path}:1: expected header {','.join(columns)}, got {_shown(','.join(header or []))}"
        )
    return handle, reader


def _rows(reader, path: Path, handle, start: int = 0):
    """(row number, row) pairs, the header being row 1; a CSV error (a field over the size
    limit, a stray quote, bytes that are not UTF-8) becomes a NarrationFileError naming the
    line."""
    number = start
    while True:
        try:
            row = next(reader)
        except StopIteration:
            return
        except csv.Error as error:
            handle.close()
            if "field larger than field limit" in str(error):
                raise NarrationFileError(
                    f"{path}:{reader.line_num}: a field is longer than the {csv.field_size_limit()} "
                    "characters a CSV cell may hold here"
                ) from None
            raise NarrationFileError(f"{path}:{reader.line_num}: malformed CSV: {error}") from None
        except UnicodeDecodeError as error:
            handle.close()
            raise NarrationFileError(f"{path}: cannot read: not UTF-8 ({error.reason} at byte "
                                     f"{error.start} of a block)") from None
        number += 1
        yield number, row


def parse_list_cell(value: str) -> list[str | int]:
    """`['a', "b:c"]` or `[1, 2]` -> list; ValueError naming the problem. Linear in the cell."""
    text = value.strip()
    if not (text.startswith("[") and text.endswith("]")):
        raise ValueError("expected a list in [ ]")
    inner = text[1:-1]
    items: list[str | int] = []
    position = 0
    if not inner.strip():
        return items
    while position < len(inner):
        match = _ITEM.match(inner, position)
        if match is None:
            raise ValueError(f"expected a quoted string or a whole number at character {position + 2}")
        single, double, number = match.groups()
        if number is not None:
            items.append(int(number))
        else:
            items.append(_ESCAPE.sub(r"\1", single if single is not None else double))
        if len(items) > MAX_LIST_ITEMS:
            raise ValueError(f"more than {MAX_LIST_ITEMS} items")
        position = match.end()
        if position < len(inner):
            if inner[position] != ",":
                raise ValueError(f"expected ',' at character {position + 2}")
            position += 1
            if not inner[position:].strip():  # a trailing comma, as Python allows
                break
    return items


def _shown(value: str) -> str:
    """`repr` of a cell, cut to about 80 characters (a bad cell may be huge)."""
    return repr(value if len(value) <= _QUOTE_CHARS else value[:_QUOTE_CHARS] + "...")


def _is_class_id(value: str) -> bool:
    return _CLASS_ID.fullmatch(value.strip()) is not None


def _literal_list(value: str, path: Path, line: int, column: str) -> list:
    try:
        return parse_list_cell(value)
    except ValueError as error:
        raise NarrationFileError(
            f"{path}:{line}: column {column} is not a list ({error}): {_shown(value)}"
        ) from None


def read_narrations(path: Path) -> list[Narration]:
    """All rows of a narrations CSV, in file order."""
    path = Path(path)
    handle, reader = _open_rows(path, NARRATION_COLUMNS)
    rows: list[Narration] = []
    with handle:
        for index, row in reader:
            if not row or not any(cell.strip() for cell in row):
                continue
            if len(row) != len(NARRATION_COLUMNS):
                raise NarrationFileError(
                    f"{path}:{index}: expected {len(NARRATION_COLUMNS)} columns, got {len(row)}"
                )
            text, verb, verb_class, nouns, noun_classes = row
            if not _is_class_id(verb_class):
                raise NarrationFileError(
                    f"{path}:{index}: column verb_class is not a number: {_shown(verb_class)}"
                )
            noun_list = _literal_list(nouns, path, index, "nouns")
            class_list = _literal_list(noun_classes, path, index, "noun_classes")
            if len(noun_list) != len(class_list) or not all(
                isinstance(n, str) for n in noun_list
            ) or not all(isinstance(c, int) for c in class_list):
                raise NarrationFileError(
                    f"{path}:{index}: nouns and noun_classes do not match: {_shown(nouns)} / {_shown(noun_classes)}"
                )
            rows.append(Narration(
                text=" ".join(text.lower().split()), verb=verb.strip().lower(),
                verb_class=int(verb_class), nouns=tuple(n.strip().lower() for n in noun_list),
                noun_classes=tuple(class_list), line=index,
            ))
    if not rows:
        raise NarrationFileError(f"{path}: no narration rows")
    return rows


def read_verb_classes(path: Path) -> dict[int, tuple[str, tuple[str, ...]]]:
    """verb class id -> (key, surface verb instances)."""
    path = Path(path)
    handle, reader = _open_rows(path, ("id", "key", "instances", "category"))
    table: dict[int, tuple[str, tuple[str, ...]]] = {}
    with handle:
        for index, row in reader:
            if not row:
                continue
            if len(row) < 3 or not _is_class_id(row[0]):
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
        for index, row in reader:
            if not row:
                continue
            if len(row) < 4 or not _is_class_id(row[0]):
                raise NarrationFileError(f"{path}:{index}: expected id,key,instances,category")
            instances = _literal_list(row[2], path, index, "instances")
            table[int(row[0])] = NounClass(row[1].strip(), tuple(map(str, instances)), row[3].strip())
    return table
