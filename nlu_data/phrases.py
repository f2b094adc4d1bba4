"""From EPIC annotations to English: noun phrases and verb clauses.

EPIC writes nouns as `noun:modifier` (`spoon:wooden`) and verbs with particles
(`pick-up`, `put-into`). A request says "the wooden spoon" and "pick the cup up", so this
module renders both, and rejects rows whose annotation does not match their text.
"""
from __future__ import annotations

import random
import re
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

from nlu_data.language import general_language, knobs, language
from nlu_data.narrations import Narration

if TYPE_CHECKING:
    from dialog_agent.domains import Domain

_WORD = re.compile(r"[a-z0-9']+")
PRONOUNS = frozenset({"it", "this", "that", "this one", "that one", "them"})
_FIXED_PARTICLES = ("at", "for", "of")  # stay before the object: "look at", "dispose of"


@lru_cache(maxsize=1)
def _sets() -> dict[str, frozenset[str]]:
    lang = general_language()
    return {key: frozenset(lang[key]) for key in (
        "skip_nouns", "part_heads", "bad_modifiers", "prepositions", "movable_particles",
    )}


def words_of(text: str) -> list[str]:
    return _WORD.findall(text.lower())


def _said(word: str, words: list[str]) -> bool:
    """Is `word` (or a plural/inflected form of it) among the narration's words?"""
    for w in words:
        if w == word or (w.startswith(word) and len(w) - len(word) <= 3):
            return True
    return False


def render_noun(noun: str, narration_words: list[str]) -> str | None:
    """`spoon:wooden` -> "wooden spoon", `side:wok` -> "wok"; None when the noun is unusable
    (a body part, or a head word the narration never says: a garbled row)."""
    sets = _sets()
    if noun in sets["skip_nouns"]:
        return None
    parts = [p.strip() for p in noun.split(":") if p.strip()]
    if not parts or len(parts) > 3:
        return None
    head, mods = parts[0], parts[1:]
    if head in sets["part_heads"]:
        if not mods:
            return None
        head, mods = mods[-1], mods[:-1]
    if head in sets["skip_nouns"] or not _said(head, narration_words):
        return None
    mods = [m for m in mods if m not in sets["bad_modifiers"] and m in narration_words and m != head]
    mods = list(dict.fromkeys(mods))  # "door:washing:washing" (a typo row) -> "washing door"
    phrase = " ".join(mods + [head])
    if not re.fullmatch(r"[a-z][a-z0-9 '\-]*", phrase):
        return None
    return phrase


def verb_said(narration: Narration) -> bool:
    """The narration's first words hold its verb ("still slicing chorizo" is fine;
    "dust bits off chopping board" annotated `chop` is not)."""
    base = narration.verb.split("-")[0]
    words = words_of(narration.text)[:3]
    if words and words[0] in ("still", "continue", "continuing", "keep", "start", "then"):
        words = words[1:]
    return bool(words[:1]) and _said(base, words[:1])


def preposition_between(narration: Narration, first: str, second: str) -> str | None:
    """The preposition joining two objects: the verb's particle ("put-into") or the first
    preposition said between the two nouns ("put plate in sink")."""
    sets = _sets()
    for particle in narration.verb.split("-")[1:]:
        if particle in sets["prepositions"] and particle not in ("up", "down", "away", "back"):
            return particle
    words = words_of(narration.text)
    head1, head2 = first.split()[-1], second.split()[-1]
    try:
        start = next(i for i, w in enumerate(words) if _said(head1, [w]))
        end = next(i for i, w in enumerate(words) if i > start and _said(head2, [w]))
    except StopIteration:
        return None
    for w in words[start + 1:end]:
        if w in sets["prepositions"]:
            return w
    return None


@dataclass(frozen=True)
class VerbForm:
    """A surface verb split into its base and particles: "pick-up" -> ("pick", ("up",)).

    A multi-word verb that no particle rule can place ("get rid of", "give ... a rinse") is a
    clause `template` with `{x}` for the object: "get rid of {x}"."""

    base: str
    particles: tuple[str, ...]
    template: str | None = None

    @classmethod
    def parse(cls, verb: str) -> "VerbForm":
        if "{x}" in verb:
            return cls(verb.split()[0], (), verb)
        parts = verb.split("-")
        return cls(parts[0], tuple(parts[1:]))

    @classmethod
    def of_said(cls, said: str) -> "VerbForm":
        """A skill's `say` entry of a domain file: "charge", "plug in" (a verb and its
        particles), "read the barcode of" (a fixed phrase before the object), "give {x} a
        wipe"; the kitchen's hyphenated "pick-up" reads as "pick up"."""
        words = said.split()
        if "{x}" in said or len(words) <= 1:
            return cls.parse(said)
        if all(w in _sets()["movable_particles"] or w in _FIXED_PARTICLES for w in words[1:]):
            return cls(words[0], tuple(words[1:]))  # "throw away", "look for"
        return cls(words[0], (), f"{said} {{x}}")  # "plug in", "read the barcode of"

    @property
    def name(self) -> str:
        """How the dataset records it: "pick-up", "get rid of {x}"."""
        return self.template or "-".join((self.base,) + self.particles)

    @property
    def preposition(self) -> str | None:
        sets = _sets()
        for p in self.particles:
            if p not in sets["movable_particles"] and p in sets["prepositions"]:
                return p
        return None


# Verb classes whose "on"/"off" belongs to the verb ("turn the oven off"); elsewhere it
# needs a second object ("put the vase on" is not a request).
ON_OFF_VERBS = frozenset({"turn-on", "turn-off", "remove", "switch"})


def one_entity_clause(form: VerbForm, x: str, rng: random.Random, verb: str = "") -> str:
    """"pick up the cup" / "pick the cup up" / "pick it up"; prepositional particles that
    need a second object ("put-into") are dropped; "look-at", "dispose-of" keep theirs."""
    if form.template:
        return form.template.format(x=x)
    sets = _sets()
    movable = [p for p in form.particles if p in sets["movable_particles"]
               and (p not in ("on", "off") or verb in ON_OFF_VERBS)]
    fixed = [p for p in form.particles if p in _FIXED_PARTICLES]
    if fixed:
        return f"{form.base} {fixed[0]} {x}"
    if movable:
        particle = movable[0]
        if x in PRONOUNS:  # "pick it up", never "pick up it"
            return f"{form.base} {x} {particle}"
        if len(x.split()) > 3:  # "pick up the one I'm pointing at", not "... at up"
            return f"{form.base} {particle} {x}"
        after = rng.random() < knobs("phrases")["particle_after_object"]
        return f"{form.base} {x} {particle}" if after else f"{form.base} {particle} {x}"
    return f"{form.base} {x}"


def two_entity_clause(form: VerbForm, x: str, preposition: str, y: str, rng: random.Random) -> str:
    """"put the cup in the sink", "pick up the cup from the table"."""
    sets = _sets()
    movable_prep = preposition
    preposition = preposition_phrase(preposition)
    movable = [p for p in form.particles if p in sets["movable_particles"] and p != movable_prep]
    if movable and rng.random() < knobs("phrases")["particle_before_objects"]:
        if x in PRONOUNS:
            return f"{form.base} {x} {movable[0]} {preposition} {y}"
        return f"{form.base} {movable[0]} {x} {preposition} {y}"
    return f"{form.base} {x} {preposition} {y}"


def preposition_phrase(preposition: str) -> str:
    """"out" and "off" join two objects as "out of" / "off"."""
    return "out of" if preposition == "out" else preposition


@dataclass(frozen=True)
class LexiconEntry:
    """A word of the broad verb lexicon; `only` limits it to objects of these EPIC categories."""

    form: VerbForm
    only: frozenset[str] | None = None

    def fits(self, category: str) -> bool:
        return self.only is None or category in self.only


def verb_lexicon(section: str = "verb_lexicon", domain: "Domain | None" = None) -> dict[str, tuple[LexiconEntry, ...]]:
    """The domain's verb_lexicon (or rare_verbs): verb class -> the everyday words for it.
    A class that is no API verb is a mistake in the file and raises ValueError."""
    from dialog_agent.domains import load_domain

    return _verb_lexicon(section, load_domain(domain))


@lru_cache(maxsize=16)
def _verb_lexicon(section: str, domain: "Domain") -> dict[str, tuple[LexiconEntry, ...]]:
    table: dict[str, tuple[LexiconEntry, ...]] = {}
    for verb, entries in language(domain)[section].items():
        if verb not in domain.verbs:
            raise ValueError(f"{domain.name} generator lists: {section}: {verb!r} is not a skill of the domain")
        parsed = []
        for entry in entries:
            if isinstance(entry, dict):
                parsed.append(LexiconEntry(VerbForm.parse(entry["v"]), frozenset(entry["only"])))
            else:
                parsed.append(LexiconEntry(VerbForm.parse(entry)))
        table[verb] = tuple(parsed)
    return table
