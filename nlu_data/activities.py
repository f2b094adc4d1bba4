"""A domain's "verb noun" activity phrases as generator tasks: "charge the drill", "put the
pliers in the toolbox" (docs/domains.md). Each phrase starts with a word of a skill (its
`say` entries or its name); the rest is one noun phrase, or two joined by a preposition.
The EPIC narrations of the kitchen are read by `narrations` instead."""
from __future__ import annotations

from typing import TYPE_CHECKING

from nlu_data.corpus import Corpus
from nlu_data.language import PLACE_CATEGORY, general_language, object_category
from nlu_data.narrations import Narration
from nlu_data.phrases import VerbForm
from nlu_data.records import Thing

if TYPE_CHECKING:
    from dialog_agent.domains import Domain, Skill

_DETERMINERS = frozenset({"the", "a", "an", "my", "your", "some", "this", "that", "these", "those",
                          "his", "her", "our", "their"})


class ActivityError(ValueError):
    """An activity phrase the generator cannot read; the message names the domain file."""


def _entries(skill: "Skill") -> list[tuple[list[str], list[str], str]]:
    """(words before the object, words after it, the entry) of each way to say the skill."""
    out = []
    for said in (skill.name.replace("-", " "), *skill.say):
        text = said.replace("-", " ") if "{x}" not in said else said
        before, _, after = text.partition("{x}")
        out.append((before.split(), after.split(), said))
    return out


def _match(words: list[str], skills: tuple["Skill", ...]) -> tuple["Skill", str, list[str]] | None:
    """The skill and entry whose words open the phrase (the longest), and the object words."""
    best = None
    for skill in skills:
        for before, after, said in _entries(skill):
            if words[:len(before)] != before or (after and words[len(words) - len(after):] != after):
                continue
            rest = words[len(before):len(words) - len(after)] if after else words[len(before):]
            if rest and (best is None or len(before) + len(after) > best[0]):
                best = (len(before) + len(after), skill, said, rest)
    return None if best is None else best[1:]


def _noun(words: list[str]) -> str:
    while len(words) > 1 and words[0] in _DETERMINERS:
        words = words[1:]
    return " ".join(words)


def _thing(phrase: str, domain: "Domain") -> Thing:
    label = domain.lexicon.resolve_hint(phrase)
    category = PLACE_CATEGORY if phrase in domain.places else object_category(domain, label)
    return Thing(phrase, category, label)


def phrase_corpus(domain: "Domain", split: str) -> Corpus:
    """The tasks of the domain's activity phrases of one split."""
    prepositions = set(general_language()["prepositions"])
    corpus = Corpus.__new__(Corpus)
    corpus._start(domain)
    for line, phrase in enumerate(domain.activities.phrases[split], 1):
        matched = _match(phrase.split(), domain.skills)
        if matched is None:
            raise ActivityError(f"{domain.path}: activities: {phrase!r} starts with no word of a skill "
                                "(its name or a say: entry) or names no object after it")
        skill, said, rest = matched
        cut = next((i for i, word in enumerate(rest) if i > 0 and word in prepositions), None)
        nps = [_noun(rest)] if cut is None or cut == len(rest) - 1 else [_noun(rest[:cut]), _noun(rest[cut + 1:])]
        prep = rest[cut] if len(nps) == 2 and skill.second else None
        things = [_thing(np, domain) for np in nps]
        narration = Narration(text=phrase, verb=said, verb_class=domain.skills.index(skill),
                              nouns=tuple(nps), noun_classes=tuple(range(len(nps))), line=line)
        corpus.add(skill.name, VerbForm.of_said(said), things, prep, narration)
    corpus.check()
    return corpus
