"""Read a domain file (docs/domains.md), check every field, build the `Domain`.

Every error is one line `file:line: field: what is wrong`, like the story reader's: a domain
file is written by hand, and a traceback tells its author nothing. The file is read within
limits (`bounded_io`: size, UTF-8, no aliases, no duplicate keys), the top level checked by
`domains.schema`, then each skill and object on its own so the error names the entry.
"""
from __future__ import annotations

import re
import string
from functools import lru_cache
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError

from dialog_agent.bounded_io import BoundedReadError, load_yaml, read_text
from dialog_agent.domains.model import Activities, Domain, DomainObject, Skill
from dialog_agent.domains.schema import DOMAIN_EXPECTED, ActivitiesDoc, DomainDoc, ObjectDoc, SkillDoc
from dialog_agent.label_text import SourceFormatError, check_label
from dialog_agent.schema_errors import first_problem, quote
from dialog_agent.yaml_lines import line_of

SHIPPED_DIR = Path(__file__).resolve().parent
DEFAULT_DOMAIN = "kitchen"
DOMAIN_FILE = "domain.yaml"
MAX_DOMAIN_BYTES = 4 << 20
MAX_ACTIVITY_BYTES = 16 << 20
EPIC_FILES = ("train_narrations.csv", "validation_narrations.csv", "verb_classes.csv", "noun_classes.csv")
SPLITS = ("train", "validation")
VALIDATION_EVERY = 5  # a single activity list: every 5th phrase is validation
_SKILL_NAME = re.compile(r"[a-z][a-z0-9]*(?:-[a-z0-9]+)*")
_PHRASE = re.compile(r"[a-z0-9][a-z0-9' \-]*")
_SAY = re.compile(r"[a-z][a-z0-9' \-]*(?:\{x\}[a-z0-9' \-]*)?")


class DomainError(ValueError):
    """A domain file that cannot be used; the message is one line for its author."""


def shipped_domains() -> tuple[str, ...]:
    """The names of the domains that ship inside the package (`--domain NAME`)."""
    return tuple(sorted(p.parent.name for p in SHIPPED_DIR.glob(f"*/{DOMAIN_FILE}")))


def domain_path(value: str | Path | None) -> Path:
    """The file `--domain VALUE` means: None is the default domain; a shipped domain's name
    counts when no file or folder of that name exists here; a folder holds domain.yaml."""
    if value is None:
        value = DEFAULT_DOMAIN
    path = Path(value)
    if str(value) in shipped_domains() and not path.exists():
        return SHIPPED_DIR / str(value) / DOMAIN_FILE
    if path.is_dir():
        path = path / DOMAIN_FILE
    if not path.is_file():
        raise DomainError(f"{value}: no such domain file (shipped domains: {', '.join(shipped_domains())})")
    return path


def is_shipped(domain: Domain) -> bool:
    """Is `domain` one of the domains that ship inside the package (`--domain NAME`)?"""
    return domain.path is not None and domain.path.parent.parent == SHIPPED_DIR \
        and domain.path.parent.name in shipped_domains()


def domain_reference(domain: "Domain | None") -> str | None:
    """How a record or an exported story names a domain: None for the default one (a story
    without `domain:` plays there), a shipped domain by its name (the same on every
    machine), any other by its file's absolute path."""
    if domain is None:
        return None
    if is_shipped(domain):
        return None if domain.name == DEFAULT_DOMAIN else domain.name
    return str(domain.path.resolve()) if domain.path is not None else domain.name


def load_domain(value: "str | Path | Domain | None" = None) -> Domain:
    """The Domain of a file or shipped name (see `domain_path`); a Domain is handed back as
    it is. Loads of an unchanged file are cached, so every reader gets the same value."""
    if isinstance(value, Domain):
        return value
    path = domain_path(value).resolve()
    stat = path.stat()
    return _load_cached(path, stat.st_mtime_ns, stat.st_size)


@lru_cache(maxsize=16)
def _load_cached(path: Path, _mtime: int, _size: int) -> Domain:
    return read_domain(path)


class _Where:
    """`file:line: field: message` from the YAML node tree."""

    def __init__(self, path: Path, root: yaml.Node | None) -> None:
        self.path, self.root = path, root

    def error(self, field: str, message: str, *keys: str | int) -> DomainError:
        line = line_of(self.root, *keys) if keys else 0
        return DomainError(f"{self.path}:{line}: {field}: {message}" if line else f"{self.path}: {field}: {message}")


def _read_yaml(path: Path, what: str) -> tuple[yaml.Node | None, Any]:
    try:
        return load_yaml(read_text(path, MAX_DOMAIN_BYTES, what))
    except BoundedReadError as error:
        message = str(error)
        if message.startswith("line "):
            number, _, message = message[len("line "):].partition(": ")
            raise DomainError(f"{path}:{number}: {message}") from None
        raise DomainError(f"{path}: {message}") from None


def _entry(model: type[BaseModel], value: Any, field: str, where: _Where, *keys: str) -> BaseModel:
    """One skill or object entry checked against its model (`null` is an empty entry)."""
    try:
        return model.model_validate({} if value is None else value)
    except ValidationError as error:
        problem = first_problem(error, model, "", model.EXPECTED)
        name = f"{field}.{problem.field}" if problem.field else field
        raise where.error(name, problem.message, *keys, *problem.loc) from None


def read_domain(path: Path) -> Domain:
    """Parse and check one domain file (DomainError, one line, for anything wrong)."""
    path = Path(path)
    root, data = _read_yaml(path, "domain file")
    where = _Where(path, root)
    try:
        doc = DomainDoc.model_validate(data)
    except ValidationError as error:
        problem = first_problem(error, DomainDoc, "domain file", DOMAIN_EXPECTED)
        raise where.error(problem.field, problem.message, *problem.loc) from None
    skills = tuple(_skill(name, value, where) for name, value in doc.skills.items())
    objects = _objects(doc.objects, where)
    labels = {obj.label for obj in objects}
    places = tuple(_place(place, index, labels, where) for index, place in enumerate(doc.places))
    _check_responses(doc.responses, where)
    group_words = _group_words(doc.group_words, labels, where)
    activities = _activities(doc.activities, path, where)
    generator, generator_files = _generator(doc.generator, path, where)
    return Domain(
        name=doc.domain, about=doc.about.strip(), skills=skills, objects=objects, places=places,
        activities=activities, responses=dict(doc.responses), generic=tuple(_norm(w) for w in doc.generic),
        group_words=group_words, generator=generator, path=path,
        files=(path, *generator_files, *activities.files),
    )


def _key(name: Any) -> str:
    """A key as an error names it: plain when it is one word, quoted otherwise."""
    return name if isinstance(name, str) and re.fullmatch(r"[\w-]{1,40}", name) else quote(name, 40)


def _norm(text: str) -> str:
    return " ".join(text.lower().split())


def _skill(name: str, value: Any, where: _Where) -> Skill:
    if not isinstance(name, str) or not _SKILL_NAME.fullmatch(name):
        raise where.error(f"skills.{_key(name)}", "a skill name is an API verb: lower-case letters "
                          "and digits, words joined by '-' (like charge, turn-on)", "skills", name)
    doc = _entry(SkillDoc, value, f"skills.{name}", where, "skills", name)
    for index, said in enumerate(doc.say):
        if not _SAY.fullmatch(_norm(said)) or len(said) > 60:
            raise where.error(f"skills.{name}.say[{index}]", f"expected lower-case words (a verb, "
                              f"'plug in', 'read the barcode of' or 'give {{x}} a wipe'), got {quote(said)}",
                              "skills", name, "say", index)
    return Skill(name, tuple(_norm(s) for s in doc.say), tuple(doc.second), doc.substance)


def _objects(table: dict[str, Any], where: _Where) -> tuple[DomainObject, ...]:
    objects = []
    named: dict[str, str] = {}  # a synonym -> the label it names
    for label in table:
        try:
            checked = check_label(label) if isinstance(label, str) else None
        except SourceFormatError as error:
            raise where.error(f"objects.{_key(label)}", str(error), "objects", label) from None
        if checked != label:
            raise where.error(f"objects.{_key(label)}", "a label is lower-case words with single "
                              "spaces (as the perception reports it)", "objects", label)
    for label, value in table.items():
        doc = _entry(ObjectDoc, value, f"objects.{label}", where, "objects", label)
        for index, synonym in enumerate(doc.synonyms):
            word = _norm(synonym)
            keys = ("objects", label, "synonyms", index)
            if word in table and word != label:
                raise where.error(f"objects.{label}.synonyms[{index}]",
                                  f"{word!r} is the label of another object", *keys)
            if named.get(word, label) != label:
                raise where.error(f"objects.{label}.synonyms[{index}]",
                                  f"{word!r} is listed under {named[word]!r} too: a word names one label", *keys)
            named[word] = label
        objects.append(DomainObject(label, tuple(doc.synonyms), tuple(_norm(c) for c in doc.category),
                                    doc.container, doc.place))
    return tuple(objects)


def _place(place: str, index: int, labels: set[str], where: _Where) -> str:
    word = _norm(place)
    if not _PHRASE.fullmatch(word):
        raise where.error(f"places[{index}]", f"expected lower-case words, got {quote(place)}", "places", index)
    if word in labels:
        raise where.error(f"places[{index}]", f"{word!r} is an object label: a place is never pointed at "
                          "(make it an object with place: true instead)", "places", index)
    return word


def _check_responses(responses: dict[str, str], where: _Where) -> None:
    import prompts

    known = prompts.load("responses")
    for key, text in responses.items():
        if key not in known:
            raise where.error(f"responses.{_key(key)}", f"unknown response; expected one of "
                              f"{', '.join(known)}", "responses", key)
        allowed = {name for _, name, _, _ in string.Formatter().parse(known[key]) if name}
        try:
            used = {name for _, name, _, _ in string.Formatter().parse(text) if name is not None}
        except ValueError as error:
            raise where.error(f"responses.{key}", f"not a template ({error})", "responses", key) from None
        if used - allowed:
            raise where.error(f"responses.{key}", f"unknown placeholder {{{sorted(used - allowed)[0]}}}; "
                              f"this response may use {', '.join('{' + a + '}' for a in sorted(allowed)) or 'none'}",
                              "responses", key)


def _group_words(table: dict[str, list[str]] | None, labels: set[str],
                 where: _Where) -> dict[str, tuple[str, ...]] | None:
    if table is None:
        return None
    for word, covered in table.items():
        for index, label in enumerate(covered):
            if label not in labels:
                raise where.error(f"group_words.{word}[{index}]", f"{label!r} is no object label",
                                  "group_words", word, index)
    return {_norm(word): tuple(covered) for word, covered in table.items()}


def _beside(name: str, path: Path, where: _Where, field: str, *keys: str) -> Path:
    """A file named in the domain file, relative to it."""
    target = (path.parent / name).resolve()
    if not target.exists():
        raise where.error(field, f"no file {name!r} beside the domain file ({target} does not exist)", *keys)
    return target


def _phrase_file(name: str, path: Path, where: _Where, field: str, *keys: str) -> tuple[tuple[str, ...], Path]:
    """One "verb noun" phrase a line; blank lines and `#` comments are skipped."""
    target = _beside(name, path, where, field, *keys)
    try:
        text = read_text(target, MAX_ACTIVITY_BYTES, "activities file")
    except BoundedReadError as error:
        raise DomainError(f"{target}: {error}") from None
    phrases = []
    for number, line in enumerate(text.splitlines(), 1):
        phrase = _norm(line.split("#", 1)[0])
        if not phrase:
            continue
        if not _PHRASE.fullmatch(phrase):
            raise DomainError(f"{target}:{number}: expected a \"verb noun\" phrase of lower-case words, "
                              f"got {quote(line.strip())}")
        phrases.append(phrase)
    if not phrases:
        raise DomainError(f"{target}: no activity phrases")
    return tuple(phrases), target


def _phrases(value: str | list[str], path: Path, where: _Where, field: str,
             *keys: str) -> tuple[tuple[str, ...], tuple[Path, ...]]:
    if isinstance(value, str):
        phrases, file = _phrase_file(value, path, where, field, *keys)
        return phrases, (file,)
    phrases = []
    for index, item in enumerate(value):
        phrase = _norm(item)
        if not _PHRASE.fullmatch(phrase):
            raise where.error(f"{field}[{index}]", f"expected a \"verb noun\" phrase of lower-case words, "
                              f"got {quote(item)}", *keys, index)
        phrases.append(phrase)
    if not phrases:
        raise where.error(field, "expected at least one phrase", *keys)
    return tuple(phrases), ()


def _activities(value: Any, path: Path, where: _Where) -> Activities:
    if value is None:
        return Activities()
    if isinstance(value, ActivitiesDoc) and value.epic is not None:
        folder = _beside(value.epic, path, where, "activities.epic", "activities", "epic")
        missing = [name for name in EPIC_FILES if not (folder / name).is_file()]
        if missing:
            raise where.error("activities.epic", f"{folder} holds no {missing[0]}", "activities", "epic")
        return Activities(epic_dir=folder, files=tuple(folder / name for name in EPIC_FILES))
    if isinstance(value, ActivitiesDoc):
        if value.train is None:
            raise where.error("activities", "expected train: (and validation:) or epic:", "activities")
        train, files = _phrases(value.train, path, where, "activities.train", "activities", "train")
        validation, more = train, ()
        if value.validation is not None:
            validation, more = _phrases(value.validation, path, where, "activities.validation",
                                        "activities", "validation")
        return Activities(phrases={"train": train, "validation": validation}, files=files + more)
    phrases, files = _phrases(value, path, where, "activities", "activities")
    if len(phrases) < VALIDATION_EVERY:
        return Activities(phrases={"train": phrases, "validation": phrases}, files=files)
    validation = phrases[VALIDATION_EVERY - 1::VALIDATION_EVERY]
    train = tuple(p for i, p in enumerate(phrases) if i % VALIDATION_EVERY != VALIDATION_EVERY - 1)
    return Activities(phrases={"train": train, "validation": validation}, files=files)


def _generator(name: str | None, path: Path, where: _Where) -> tuple[dict[str, Any], tuple[Path, ...]]:
    """The generator's lists of this domain (a YAML mapping in a file beside it)."""
    if name is None:
        return {}, ()
    target = _beside(name, path, where, "generator", "generator")
    _, data = _read_yaml(target, "generator file")
    if not isinstance(data, dict):
        raise DomainError(f"{target}: expected a mapping of the generator's lists")
    return data, (target,)
