"""Reading hand-written files (stories, scenes) with limits, so bad input fails fast.

A story or scene file is written by a person or a script and may be anything: a UTF-16 file,
a 478-byte YAML alias bomb that expands to gigabytes, 100,000 nested brackets, a 5000-digit
number. Each of these becomes one `BoundedReadError` line here, in time linear in the file
size, instead of a traceback, a hang or a MemoryError further on.
"""
from __future__ import annotations

import json
import os
import stat
from pathlib import Path
from typing import Any

import yaml

MAX_DEPTH = 32  # nesting of lists/mappings; real files use 4
MAX_NODES = 1_000_000  # YAML nodes in one document


class BoundedReadError(ValueError):
    """A file that is too large, not UTF-8, or not parseable within the limits (one line)."""


def read_bytes(path: Path, max_bytes: int, what: str) -> bytes:
    """The bytes of a regular file of at most `max_bytes`. A folder, pipe, device or socket (or a
    link to one, such as /dev/zero) is refused before a byte is read, and at most
    `max_bytes + 1` bytes are ever read, so an endless or growing file cannot hang us."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))  # a FIFO opens at once
    except OSError as error:
        raise BoundedReadError(f"cannot read the {what} ({error.strerror or error})") from None
    try:
        regular = stat.S_ISREG(os.fstat(fd).st_mode)
    except OSError:
        regular = False
    if not regular:
        os.close(fd)
        raise BoundedReadError(f"the {what} is not a regular file (a folder, device, pipe or socket)")
    with os.fdopen(fd, "rb", buffering=0) as handle:
        try:
            info = os.fstat(handle.fileno())
            if info.st_size > max_bytes:
                raise BoundedReadError(f"{what} is {info.st_size} bytes; at most {max_bytes} are accepted")
            chunks, size = [], 0
            while size <= max_bytes:
                chunk = handle.read(max_bytes + 1 - size)
                if not chunk:
                    break
                chunks.append(chunk)
                size += len(chunk)
        except OSError as error:
            raise BoundedReadError(f"cannot read the {what} ({error.strerror or error})") from None
    if size > max_bytes:  # grew while we looked
        raise BoundedReadError(f"{what} is over {max_bytes} bytes")
    return b"".join(chunks)


def read_text(path: Path, max_bytes: int, what: str) -> str:
    """The file as text, refused when larger than `max_bytes`, not a regular file, or not
    UTF-8 (a BOM is fine)."""
    data = read_bytes(path, max_bytes, what)
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        hint = " (it looks like UTF-16: save it as UTF-8)" if data[:2] in (b"\xff\xfe", b"\xfe\xff") else ""
        raise BoundedReadError(
            f"expected a UTF-8 text file, byte 0x{data[error.start]:02x} at offset "
            f"{error.start} is not UTF-8{hint}"
        ) from None


class _LimitedLoader(yaml.SafeLoader):
    """SafeLoader that refuses aliases (`*name`) and duplicate keys, and bounds depth and
    node count; anchors alone are harmless, an alias is how a tiny file expands
    exponentially, and a second `expect:` or `turns:` would silently replace the first."""

    def __init__(self, stream: str, max_nodes: int = MAX_NODES) -> None:
        super().__init__(stream)
        self._depth = 0
        self._nodes = 0
        self._max_nodes = max_nodes

    def construct_mapping(self, node, deep=False):  # noqa: ANN001 (yaml's signature)
        if isinstance(node, yaml.MappingNode):
            self.flatten_mapping(node)  # `<<` merges first: a merged key may be overridden
            first: dict[Any, yaml.Node] = {}
            for key_node, _ in node.value:
                key = self.construct_object(key_node, deep=deep)
                try:
                    earlier = first.setdefault(key, key_node)
                except TypeError:  # an unhashable key: SafeLoader names it below
                    continue
                if earlier is not key_node:
                    raise yaml.constructor.ConstructorError(
                        None, None, f"duplicate key {str(key)[:80]!r} (first at line "
                        f"{earlier.start_mark.line + 1})", key_node.start_mark)
        return super().construct_mapping(node, deep)

    def compose_node(self, parent, index):  # noqa: ANN001 (yaml's signature)
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent):
            raise yaml.composer.ComposerError(
                None, None, f"aliases (*{event.anchor}) are not allowed", event.start_mark
            )
        self._nodes += 1
        if self._nodes > self._max_nodes:
            raise yaml.composer.ComposerError(
                None, None, f"more than {self._max_nodes} values", event.start_mark
            )
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise yaml.composer.ComposerError(
                    None, None, f"nested more than {MAX_DEPTH} levels deep", event.start_mark
                )
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


MAX_DIGITS = 100  # of a YAML integer: int() of thousands of digits is slow, then refused


def _construct_int(loader: _LimitedLoader, node: yaml.ScalarNode) -> int:
    if len(node.value) > MAX_DIGITS:
        raise yaml.constructor.ConstructorError(
            None, None, f"a number with more than {MAX_DIGITS} digits", node.start_mark)
    return yaml.SafeLoader.construct_yaml_int(loader, node)


_LimitedLoader.add_constructor("tag:yaml.org,2002:int", _construct_int)


def load_yaml(text: str, max_nodes: int = MAX_NODES) -> tuple[yaml.Node | None, Any]:
    """(node tree for line numbers, data) of one YAML document; BoundedReadError naming
    the line on a syntax error, an alias, a duplicate key, too deep a nesting, more than
    `max_nodes` values, or a number out of range."""
    loader = None
    try:
        loader = _LimitedLoader(text, max_nodes)  # the reader checks the characters here already
        root = loader.get_single_node()
        data = loader.construct_document(root) if root is not None else None
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        line = f"line {mark.line + 1}: " if mark is not None else ""
        if isinstance(error, yaml.reader.ReaderError) and isinstance(error.position, int):
            line = f"line {text.count(chr(10), 0, error.position) + 1}: "
        problem = getattr(error, "problem", None) or _reader_problem(error)
        problem = " ".join(problem.split())
        if len(problem) > 120:  # yaml quotes the bad token, which may be huge
            problem = problem[:120] + "..."
        raise BoundedReadError(f"{line}not valid YAML ({problem})") from None
    except (ValueError, OverflowError) as error:  # e.g. int() of a 5000-digit number
        raise BoundedReadError(f"not valid YAML (a value out of range: {str(error)[:80]})") from None
    except RecursionError:
        raise BoundedReadError(f"not valid YAML (nested more than {MAX_DEPTH} levels deep)") from None
    finally:
        if loader is not None:
            loader.dispose()
    return root, data


def _reader_problem(error: yaml.YAMLError) -> str:
    """yaml's ReaderError (a character YAML does not allow) has no mark, only its text."""
    if isinstance(error, yaml.reader.ReaderError):
        return f"the character U+{error.character:04X} is not allowed"
    return " ".join(str(error).split())[:120]


def load_json(text: str) -> Any:
    """Parsed JSON; BoundedReadError on a syntax error (with line and column), nesting
    deeper than the interpreter allows, or a number Python refuses (over 4300 digits).
    (Only the nesting the caller's schema declares is accepted after that.)"""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise BoundedReadError(
            f"line {error.lineno} column {error.colno}: invalid JSON ({error.msg})"
        ) from None
    except RecursionError:
        raise BoundedReadError("invalid JSON (nested too deeply)") from None
    except ValueError as error:
        raise BoundedReadError(f"invalid JSON ({str(error)[:80]})") from None
    return data
