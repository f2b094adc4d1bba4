"""Is an utterance a request the robot can act on? (Checked before the NLU runs.)

The NLU always writes an API call or a clarification: it has no "this is not a request"
answer, so "what's the weather" would become `drop weather` and junk some call. The dialog
manager therefore asks for evidence first: an action word (an API verb class, or a word
of `data/request_words.yaml`, or a word a skill of the domain is said with), a frame that asks for an object ("can I have ...",
"I need ...") with an object (a determiner or pointing word, or a known object noun), or
the shape of a command: after the usual openers, a word that is no pronoun, greeting or
question word, then an object ("discard the film": a verb no list knows yet). Without it the utterance is out of scope, and `classify` says what kind it is, so
the robot can answer in kind (a question, a need such as "I'm thirsty", anything else).
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from enum import Enum
from functools import lru_cache
from typing import TYPE_CHECKING

import yaml

from dialog_agent.paths import PACKAGE_DIR

if TYPE_CHECKING:
    from dialog_agent.domains import Domain

WORDS_FILE = PACKAGE_DIR / "data" / "request_words.yaml"
_OBJECT_WORDS = frozenset({"this", "that", "these", "those", "it", "them", "the", "a", "an",
                           "my", "your", "some", "one"})


class Scope(str, Enum):
    """What an utterance is, as far as the dialog is concerned."""

    REQUEST = "request"  # has request evidence: the NLU reads it
    QUESTION = "question"  # "what's the weather?"
    STATEMENT = "statement"  # "I'm thirsty", "hello", "thanks", junk


@dataclass(frozen=True)
class _Words:
    actions: frozenset[str]
    frames: tuple[tuple[str, ...], ...]
    question_words: frozenset[str]
    prefixes: tuple[tuple[str, ...], ...]  # longest first
    not_verbs: frozenset[str]
    resolve: object  # the domain's lexicon.resolve_hint


def _words(domain: "Domain | None" = None) -> _Words:
    from dialog_agent.domains import load_domain

    return _words_of(load_domain(domain))


@lru_cache(maxsize=8)
def _words_of(domain: "Domain") -> _Words:
    with WORDS_FILE.open(encoding="utf-8") as handle:
        data = yaml.safe_load(handle) or {}
    excluded = {str(w) for w in data.get("not_actions", [])}
    actions = {key.split("-")[0] for key in domain.verbs if key not in excluded}
    actions |= {said.replace("-", " ").split()[0] for skill in domain.skills for said in skill.say}
    actions -= excluded
    actions |= {str(w).lower() for w in data.get("verbs", [])}
    frames = tuple(tuple(str(f).lower().split()) for f in data.get("frames", []))
    prefixes = sorted((tuple(words_of(str(p))) for p in data.get("prefixes", [])), key=len,
                      reverse=True)
    lower = lambda key: frozenset(str(w).lower() for w in data.get(key, []))  # noqa: E731
    questions = lower("question_words") - actions  # "where is {x}" of a find skill asks for something
    return _Words(frozenset(actions), frames, questions, tuple(prefixes), lower("not_verbs"),
                  domain.lexicon.resolve_hint)


def words_of(text: str) -> list[str]:
    """Lower-case words (letters, digits, inner ' and -); emoji and punctuation are dropped."""
    return re.findall(r"[a-z0-9]+(?:['’-][a-z0-9]+)*", text.lower().replace("’", "'"))


def _stems(word: str) -> set[str]:
    """The word and its plain inflections undone: brings, bringing, chopped -> the verb."""
    forms = {word}
    for suffix in ("ing", "ed", "es", "s"):
        if word.endswith(suffix) and len(word) > len(suffix) + 2:
            base = word[: -len(suffix)]
            forms |= {base, base + "e"}
            if len(base) > 2 and base[-1] == base[-2]:  # chopped -> chop
                forms.add(base[:-1])
    return forms


def has_action_word(words: list[str], domain: "Domain | None" = None) -> bool:
    """A word of `words` (or its plain inflection) is an action word of the domain (None:
    the kitchen)."""
    actions = _words(domain).actions
    return any(_stems(part) & actions for word in words for part in {word, *word.split("-")})


def _asks_for_object(words: list[str], table: _Words) -> bool:
    """A frame such as "can I have" or "please", and an object reference besides it."""
    for frame in table.frames:
        n = len(frame)
        for start in range(len(words) - n + 1):
            if tuple(words[start:start + n]) == frame:
                rest = words[:start] + words[start + n:]
                if any(_is_object_word(w, table) for w in rest):
                    return True
    return False


def _is_object_word(word: str, table: _Words) -> bool:
    return word in _OBJECT_WORDS or table.resolve(word) is not None


def _imperative(words: list[str], table: _Words) -> bool:
    """Shaped like a command: after the usual openers ("could you", "okay, now"), a word
    that is no pronoun, greeting or question word, and then an object ("discard the film",
    "soap the fork"): a verb the lists do not know yet."""
    stripped = True
    while stripped and words:
        stripped = False
        for prefix in table.prefixes:
            if tuple(words[:len(prefix)]) == prefix:
                words, stripped = words[len(prefix):], True
                break
    if len(words) < 2:
        return False
    first = words[0]
    if (first in table.not_verbs or first in table.question_words
            or _is_object_word(first, table) or not first.isalpha()):
        return False
    return any(_is_object_word(w, table) for w in words[1:])


def classify(utterance: str, domain: "Domain | None" = None) -> Scope:
    """REQUEST when the utterance carries request evidence (for `domain`, None: the
    kitchen); else QUESTION or STATEMENT."""
    table = _words(domain)
    words = words_of(utterance)
    if words and (has_action_word(words, domain) or _asks_for_object(words, table) or _imperative(words, table)):
        return Scope.REQUEST
    if words and (words[0] in table.question_words or utterance.strip().endswith("?")):
        return Scope.QUESTION
    return Scope.STATEMENT
