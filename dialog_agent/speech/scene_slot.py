"""The scene slot: one word of the language model that stands for "an object in view".

Why: the perception tells which objects are in view, and a person talking to the robot is
likely to name one of them; but the language model cannot be rebuilt for every scene (a
minute). So the corpus gets, next to each request that names an object ("bring me the
mug"), a copy with that name replaced by SLOT ("bring me the sceneobject"); SLOT thus gets
the probability of naming *some* object where an object is named. At run time SLOT's
pronunciations in the dictionary are the names of the objects in view (label, plural,
synonyms: "cup", "mug", ...; two names that sound the same are one), so those are heard
with that probability, while every other name keeps its own. Changing the scene reloads the dictionary (milliseconds).
"""
from __future__ import annotations

from functools import lru_cache
from typing import TYPE_CHECKING, Iterable

from dialog_agent.speech.spelling import words_of

if TYPE_CHECKING:
    from dialog_agent.domains import Domain

SLOT, PLURAL_SLOT = "sceneobject", "sceneobjects"  # one name, or a name in the plural
SLOTS = (SLOT, PLURAL_SLOT)


def _names(label: str, domain: "Domain") -> tuple[list[str], list[str]]:
    """The names of a label of `domain` (its lexicon's synonyms), singular and plural."""
    from dialog_agent.labels import pluralize

    singular, plural = [], []
    for name in (label, *domain.lexicon.synonyms.get(label, ())):
        if ":" in name or not words_of(name):  # the synonyms file's "control:remote"
            continue
        singular.append(" ".join(words_of(name)))
        plural.append(" ".join(words_of(pluralize(name))))
    return list(dict.fromkeys(singular)), list(dict.fromkeys(plural))


def _object_phrases(domain: "Domain | None") -> dict[tuple[str, ...], str]:
    """Every name of an object of `domain` (default the kitchen: label, synonyms, plurals),
    as words -> the slot it is."""
    from dialog_agent.domains import load_domain

    return _phrases_of(load_domain(domain))


@lru_cache(maxsize=8)
def _phrases_of(domain: "Domain") -> dict[tuple[str, ...], str]:
    table: dict[tuple[str, ...], str] = {}
    for label in domain.labels:
        singular, plural = _names(label, domain)
        for name in singular:
            table.setdefault(tuple(name.split()), SLOT)
        for name in plural:
            table.setdefault(tuple(name.split()), PLURAL_SLOT)
    return table


def scene_names(labels: Iterable[str], domain: "Domain | None" = None) -> dict[str, list[str]]:
    """slot -> the names of the objects in view it stands for, each once (cup: SLOT -> cup,
    mug, ...; PLURAL_SLOT -> cups, mugs, ...); a label that is no object of `domain`
    (default the kitchen) names itself."""
    from dialog_agent.domains import load_domain

    domain = load_domain(domain)
    names: dict[str, list[str]] = {SLOT: [], PLURAL_SLOT: []}
    for label in labels:
        label = " ".join(words_of(label))
        if not label:
            continue
        known = tuple(label.split()) in _phrases_of(domain)
        singular, plural = _names(label, domain) if known else ([label], [])
        names[SLOT] += singular
        names[PLURAL_SLOT] += plural
    return {slot: list(dict.fromkeys(words)) for slot, words in names.items()}


def name_spans(words: list[str], domain: "Domain | None" = None) -> list[tuple[int, int, str]]:
    """(start, end, slot) of each object name of `domain` in `words`, the longest first."""
    table = _object_phrases(domain)
    longest = max(map(len, table))
    spans, i = [], 0
    while i < len(words):
        for n in range(min(longest, len(words) - i), 0, -1):
            if tuple(words[i:i + n]) in table:
                spans.append((i, i + n, table[tuple(words[i:i + n])]))
                i += n
                break
        else:
            i += 1
    return spans


def slot_line(line: str, domain: "Domain | None" = None) -> str | None:
    """`line` with each object name of `domain` (the longest first) replaced by its slot;
    None if none."""
    words = line.split()
    spans = name_spans(words, domain)
    if not spans:
        return None
    out, at = [], 0
    for start, end, slot in spans:
        out += words[at:start] + [slot]
        at = end
    return " ".join(out + words[at:])


def slot_lines(lines: Iterable[str], domain: "Domain | None" = None) -> list[str]:
    """The SLOT copy of every line that names an object of `domain`."""
    from dialog_agent.domains import load_domain

    domain = load_domain(domain)  # once, not per line
    copies = (slot_line(line, domain) for line in lines)
    return [copy for copy in copies if copy is not None]
