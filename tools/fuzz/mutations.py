"""Seeded mutations of text, bytes and parsed data (JSON/YAML trees) that the readers'
fuzzers feed in: hostile characters, spans deleted or repeated, values swapped for hostile
ones (nan, huge numbers, deep nesting, wrong types), shared subtrees (YAML aliases), other
encodings."""
from __future__ import annotations

import copy
import json
import os
import random
from pathlib import Path
from typing import Any

import yaml

SPICE = [
    "#", "##", "|", ",", "{X}", "{}", "[/]", "\x00", "\ufeff", "\u200b", "\u202e", "\t", "\r",
    "\x1b[31m", "\x7f", "\u0085", "\u2028", "é", "²", "İ", "ſ", "\U0001f600", "'", '"', "\\",
    "%s", "*a", "&a ", "- ", ": ", "?", "!", ";", "--", "9" * 40, "-1", ".nan", ".inf", "1e999",
    "null", "~", "yes", "no", "none", " " * 8, "\n", "carry #cup", "cup", "the", "that",
]

HOSTILE_VALUES: list[Any] = [
    None, True, False, 0, -1, 1.5, 2**31, 10**40, float("nan"), float("inf"), -float("inf"), 1e308,
    "", " ", "none", "#cup", "x" * 5000, "\x00", "é²", "[/]", [], {}, [1] * 200, [[[[[[1]]]]]],
    {"a": 1}, ["cup"], "carry #cup", "Which cup do you mean?", 3, "3",
]


def mutate_text(rng: random.Random, text: str, max_chars: int = 20_000) -> str:
    """One to four random edits of `text` (bounded length)."""
    for _ in range(rng.randint(1, 4)):
        op = rng.randrange(8)
        n = len(text)
        i = rng.randint(0, n)
        j = rng.randint(i, min(n, i + 40))
        if op == 0:
            text = text[:i] + rng.choice(SPICE) + text[i:]
        elif op == 1:
            text = text[:i] + text[j:]
        elif op == 2:
            text = text[:i] + text[i:j] * rng.randint(2, 50) + text[j:]
        elif op == 3:
            text = text[:i] + "".join(chr(rng.randrange(0x20, 0x3000)) for _ in range(rng.randint(1, 5))) + text[i:]
        elif op == 4:
            text = text[:i]
        elif op == 5:
            text = text.upper() if rng.random() < 0.5 else text.swapcase()
        elif op == 6:
            text = text[:i] + chr(rng.randrange(0, 0x20)) + text[i:]
        else:
            text = text[:i] + rng.choice(SPICE) * rng.randint(1, 3000) + text[j:]
        text = text[:max_chars]
    return text


def mutate_bytes(rng: random.Random, data: bytes) -> bytes:
    """An encoding-level change: UTF-16, Latin-1, a BOM, or a few random bytes."""
    op = rng.randrange(5)
    text = data.decode("utf-8", errors="replace")
    if op == 0:
        return text.encode(rng.choice(["utf-16", "utf-16-le", "utf-32"]))
    if op == 1:
        return text.encode("latin-1", errors="replace")
    if op == 2:
        return b"\xef\xbb\xbf" + data
    data = bytearray(data)
    for _ in range(rng.randint(1, 5)):
        if data:
            data[rng.randrange(len(data))] = rng.randrange(256)
    return bytes(data)


def _paths(data: Any, max_depth: int = 12) -> list[tuple]:
    """Every place in `data` (as key paths), not descending below `max_depth`."""
    found: list[tuple] = []
    stack: list[tuple[tuple, Any]] = [((), data)]
    while stack:
        prefix, value = stack.pop()
        found.append(prefix)
        if len(prefix) >= max_depth:
            continue
        if isinstance(value, dict):
            stack.extend((prefix + (key,), child) for key, child in value.items())
        elif isinstance(value, list):
            stack.extend((prefix + (index,), child) for index, child in enumerate(value[:50]))
    found.sort(key=repr)  # a stable order for a given seed
    return found


def _deep(depth: int) -> Any:
    value: Any = 1
    for _ in range(depth):
        value = [value]
    return value


def mutate_data(rng: random.Random, data: Any) -> Any:
    """One to three structural edits: a value replaced by a hostile one, a key removed or
    added, a list cut or repeated, a subtree shared (an alias once dumped as YAML)."""
    data = copy.deepcopy(data)
    for _ in range(rng.randint(1, 3)):
        paths = _paths(data)
        path = rng.choice(paths)
        if not path:
            if rng.random() < 0.1:
                data = rng.choice(HOSTILE_VALUES)
            continue
        parent = data
        for key in path[:-1]:
            parent = parent[key]
        key = path[-1]
        op = rng.randrange(7)
        if op <= 2:
            if rng.random() < 0.1:
                parent[key] = _deep(rng.choice([40, 200]))
            else:
                parent[key] = copy.deepcopy(rng.choice(HOSTILE_VALUES))
        elif op == 3 and isinstance(parent, dict):
            del parent[key]
        elif op == 3 and isinstance(parent, list):
            del parent[key]
        elif op == 4 and isinstance(parent, dict):
            parent[rng.choice(["extra", "lable", "turn", 1, "expect_cal", "pointing"])] = copy.deepcopy(
                rng.choice(HOSTILE_VALUES))
        elif op == 5 and isinstance(parent[key], list) and parent[key]:
            parent[key] = parent[key] * rng.randint(2, 300)
        else:
            other = rng.choice(paths)
            if other[: len(path)] == path or path[: len(other)] == other:
                continue  # sharing an ancestor or a descendant would make a cycle
            source = data
            for part in other:
                source = source[part]
            parent[key] = source  # shared: YAML writes an anchor and an alias
    return data


def dump_yaml(rng: random.Random, data: Any) -> str:
    try:
        return yaml.safe_dump(data, allow_unicode=rng.random() < 0.5, sort_keys=False,
                              default_flow_style=rng.choice([None, True, False]))
    except (yaml.YAMLError, RecursionError, ValueError):
        return "scene: kitchen_table\nturns: [{user: hi}]\n"


def dump_json(data: Any) -> str:
    try:
        return json.dumps(data)
    except (ValueError, RecursionError, TypeError):
        return "{}"




def make_special(path: Path, kind: str) -> None:
    """Replace the file `path` by a special file of `kind`: "fifo", "folder", "dangling" (a
    link to nothing), "loop" (a link to itself), or else a link to the path `kind`
    ("/dev/zero", "/dev/null", ...): what a reader must refuse unread."""
    path.unlink()
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "folder":
        path.mkdir()
    elif kind == "dangling":
        path.symlink_to(path.with_name(f"no-such-{path.name}"))
    elif kind == "loop":
        path.symlink_to(path.name)
    else:
        path.symlink_to(kind)
