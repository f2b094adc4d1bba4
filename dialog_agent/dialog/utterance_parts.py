"""The structure of an utterance, read before the NLU sees it (DESIGN §5.4).

The NLU reads one request and writes one meaning. People say more in one breath: small talk
("thanks"), a reason ("pass me the scissors, I need to cut some paper"), two requests ("wash
that knife and then put it away") or one verb with two objects ("give me the fork and the
knife"). This module finds those parts with light, general rules over the words of
`data/utterance_parts.yaml`, so that the NLU reads each request on its own and the reason
never becomes the request. It looks at words only, never at the state or the model.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

import yaml

from dialog_agent.dialog.scope import has_action_word, words_of
from dialog_agent.paths import PACKAGE_DIR

if TYPE_CHECKING:
    from dialog_agent.domains import Domain

WORDS_FILE = PACKAGE_DIR / "data" / "utterance_parts.yaml"


@dataclass(frozen=True)
class _Words:
    social: dict[str, tuple[tuple[str, ...], ...]]
    social_fillers: frozenset[str]
    reason_starts: tuple[tuple[str, ...], ...]
    subordinators: tuple[str, ...]
    purpose_words: frozenset[str]
    coordinators: tuple[tuple[str, ...], ...]  # longest first
    determiners: frozenset[str]
    prepositions: frozenset[str]
    anaphora: frozenset[str]


def _phrases(items: object) -> tuple[tuple[str, ...], ...]:
    listed = [tuple(words_of(str(item))) for item in (items or [])]  # type: ignore[union-attr]
    return tuple(sorted((p for p in listed if p), key=len, reverse=True))


@lru_cache(maxsize=1)
def _words() -> _Words:
    with WORDS_FILE.open(encoding="utf-8") as handle:
        data = yaml.safe_load(handle) or {}
    words = lambda key: frozenset(str(w).lower() for w in data.get(key) or [])  # noqa: E731
    return _Words(
        social={str(kind): _phrases(items) for kind, items in (data.get("social") or {}).items()},
        social_fillers=words("social_fillers"),
        reason_starts=_phrases(data.get("reason_starts")),
        subordinators=tuple(str(w).lower() for w in data.get("subordinators") or []),
        purpose_words=words("purpose_words"),
        coordinators=_phrases(data.get("coordinators")),
        determiners=words("determiners"),
        prepositions=words("prepositions"),
        anaphora=words("anaphora"),
    )


# ------------------------------------------------------------------ small talk


def social_kind(utterance: str) -> str | None:
    """"thanks", "hello robot", "good job": the kind of small talk (a key of `social`) when
    the utterance is made only of such phrases and fillers; None otherwise."""
    words = words_of(utterance)
    table = _words()
    kinds: list[str] = []
    at = 0
    while at < len(words):
        found = _social_at(words, at)
        if found is not None:
            kind, length = found
            kinds.append(kind)
            at += length
        elif words[at] in table.social_fillers:
            at += 1
        else:
            return None
    return kinds[0] if kinds else None


def coordinator_phrases() -> list[str]:
    """The words that join two requests or two objects ("and then", "and"), as words
    joined by spaces (the speech language model learns them: speech/compounds.py)."""
    return [" ".join(phrase) for phrase in _words().coordinators]


def social_phrases() -> dict[str, list[str]]:
    """Each kind of small talk and its phrases, as words joined by spaces (the speech
    language model learns them: speech/answers.py)."""
    return {kind: [" ".join(phrase) for phrase in phrases] for kind, phrases in _words().social.items()}


def _social_at(words: list[str], at: int) -> tuple[str, int] | None:
    best: tuple[str, int] | None = None
    for kind, phrases in _words().social.items():
        for phrase in phrases:
            n = len(phrase)
            if tuple(words[at:at + n]) == phrase and (best is None or n > best[1]):
                best = (kind, n)
    return best


# ------------------------------------------------------------------ reasons


def _clauses(utterance: str) -> list[str]:
    """The utterance cut at commas, ";", " - " and before the subordinators."""
    text = utterance.strip()
    for word in _words().subordinators:
        text = re.sub(rf"\s+(?={re.escape(word)}\b)", ", ", text, flags=re.IGNORECASE)
    parts = re.split(r"\s*(?:[,;]|\s-\s)\s*", text)
    return [p.strip() for p in parts if p.strip()]


def _is_reason(clause: str) -> bool:
    words = tuple(words_of(clause))
    if words[:1] and words[0] in _words().purpose_words:
        return True
    return any(words[:len(start)] == start for start in _words().reason_starts)


def _purpose(clause: str, domain) -> tuple[str, str] | None:
    """"give me the sponge to wash the plate" -> ("give me the sponge", "to wash the
    plate"): a purpose word, an action word and more, after the request's own verb."""
    words = words_of(clause)
    for at in range(1, len(words) - 2):
        if (words[at] in _words().purpose_words and has_action_word(words[at + 1:at + 2], domain)
                and has_action_word(words[:at], domain)):
            return " ".join(words[:at]), " ".join(words[at:])
    return None


def without_reasons(utterance: str, domain: "Domain | None" = None) -> tuple[str, list[str]]:
    """The request part and the reasons set aside: "pass me the scissors, I need to cut some
    paper" -> ("pass me the scissors", ["I need to cut some paper"]); "give me the sponge to
    wash the plate" -> ("give me the sponge", ["to wash the plate"]). An utterance whose
    only clause with an action word is a reason is left whole (it may be the request).
    `domain` says the action words (None: the kitchen)."""
    clauses: list[str] = []
    for clause in _clauses(utterance):
        cut = _purpose(clause, domain)
        clauses += list(cut) if cut is not None else [clause]
    reasons = [c for c in clauses if _is_reason(c)]
    kept = [c for c in clauses if not _is_reason(c)]
    if not reasons or not any(has_action_word(words_of(c), domain) for c in kept):
        return utterance, []
    return ", ".join(kept), reasons


# ------------------------------------------------------------------ coordination


def _coordinator_at(words: list[str], at: int) -> int:
    """The length of the coordinator starting at `at` (0: none)."""
    for phrase in _words().coordinators:
        if tuple(words[at:at + len(phrase)]) == phrase:
            return len(phrase)
    return 0


def split_requests(utterance: str, domain: "Domain | None" = None) -> list[str]:
    """The requests of a coordinated utterance, in the order said: "wash that knife and then
    put it away" -> ["wash that knife", "put it away"]; "give me the fork and the knife" ->
    ["give me the fork", "give me the knife"]; "put the banana and the apple in the bowl"
    -> ["put the banana in the bowl", "put the apple in the bowl"]; a list ("the fork, the
    knife and the spoon") gives one part per item. One request: [it]. `domain` says the
    action words (None: the kitchen)."""
    words = words_of(_commas_as_and(utterance))
    if not has_action_word(words, domain):
        return [utterance]
    cuts = [(at, n) for at in range(1, len(words) - 1)
            if (n := _coordinator_at(words, at)) and at + n < len(words)]
    for at, length in cuts:  # two actions first: each side may hold two objects
        left, right = words[:at], words[at + length:]
        if has_action_word(right[:1], domain) and has_action_word(left, domain):
            if len(left) == 1:  # "wash and dry the cup": both verbs take the object
                left = left + right[1:]
            return [*split_requests(" ".join(left), domain), *split_requests(" ".join(right), domain)]
    for at, length in cuts:
        if words[at] == "and" and length == 1:
            parts = _two_objects(words[:at], words[at + 1:], domain)
            if parts is not None:
                return parts
    return [utterance]


def _two_objects(left: list[str], right: list[str], domain) -> list[str] | None:
    """"VERB X and Y REST" -> ["VERB X REST", "VERB Y REST"], where X starts at its
    determiner and Y ends before a preposition (or at the end)."""
    table = _words()
    starts = [i for i, w in enumerate(left) if w in table.determiners]
    if not starts:
        return None
    start = starts[-1]
    head, first = left[:start], left[start:]
    if not has_action_word(head, domain) or len(first) < 2 or table.prepositions & set(first):
        return None  # "fill the cup with water and milk": the "and" is inside a phrase
    end = next((i for i, w in enumerate(right) if i > 0 and w in table.prepositions), len(right))
    second, rest = right[:end], right[end:]
    if not second or has_action_word(second[:1], domain):
        return None
    return [" ".join(head + first + rest), *split_requests(" ".join(head + second + rest), domain)]


def _commas_as_and(utterance: str) -> str:
    """"the fork, the knife and the spoon": a comma before an object phrase is an "and"."""
    determiners = "|".join(re.escape(w) for w in sorted(_words().determiners))
    return re.sub(rf",\s*(?=(?:{determiners})\b)", " and ", utterance, flags=re.IGNORECASE)


def refer_back(part: str, phrase: str) -> str:
    """A later part with "it" / "them" names the object of the part before it: "put it
    away" + "knife" -> "put the knife away". Unchanged when it has no such word."""
    words = words_of(part)
    if not any(w in _words().anaphora for w in words):
        return part
    noun = " ".join(words_of(phrase))
    return " ".join(f"the {noun}" if w in _words().anaphora else w for w in words)
