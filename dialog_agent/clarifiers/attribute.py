"""The attribute clarifier: filter candidates by the words of a clarification, no weights.

"the green one", "the left cup", "the bigger bowl", "the second one", "not the red one":
the text is read as a list of constraints. Per-candidate constraints (colour, label) filter
first; relational ones (left/right/middle/top/bottom, bigger/smaller, first/second/last)
then select among the candidates still standing, in the order they were said, so "the big
red one" means the biggest of the red ones. Colours come from the crop's pixels when there
is an image (`colours.py`), from the scene's `attributes.colour` otherwise.

A text with no understood constraint keeps nothing and says so (`reason`), so the manager
asks again instead of silently keeping every candidate.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Callable, Sequence

from dialog_agent.cache import SeenObject
from dialog_agent.clarifiers.colours import COLOUR_WORDS, ImageCache, colour_profile
from dialog_agent.clarifiers.result import ExplainedResult
from dialog_agent.labels import with_article
from dialog_agent.lexicon import Lexicon, lexicon_of
from dialog_agent.words import words as split_words

log = logging.getLogger(__name__)

# A candidate has the colour when it is the one most of its pixels have, or a large share.
COLOUR_SHARE_NEEDED = 0.3
# Colour names that photos confuse with each other (shade, white balance, highlights).
COLOUR_NEIGHBOURS: dict[str, tuple[str, ...]] = {
    "white": ("grey",), "grey": ("white", "black"), "black": ("grey",),
    "red": ("pink", "orange"), "orange": ("red", "yellow", "brown"), "yellow": ("orange",),
    "blue": ("purple",), "purple": ("blue", "pink"), "pink": ("red", "purple"),
    "brown": ("orange", "black"), "green": (),
}
# Relational words keep every candidate within this fraction of the spread from the best
# one, so "the bottom one" keeps both objects of a bottom row.
POSITION_TOLERANCE = 0.25
SIZE_TOLERANCE = 0.15  # relative area difference that still counts as "the same size"

NEGATIONS = frozenset({"not", "no", "isn't", "isnt", "aren't", "arent", "without", "except",
                       "don't", "dont", "never", "nor"})
# word -> (axis, direction): axis 'x'/'y' centre or 'area'/'height'; direction +1 = largest.
RELATION_WORDS: dict[str, tuple[str, int]] = {
    **{w: ("x", -1) for w in ("left", "leftmost", "left-hand", "lefthand")},
    **{w: ("x", +1) for w in ("right", "rightmost", "right-hand", "righthand")},
    **{w: ("y", -1) for w in ("top", "upper", "uppermost", "topmost", "back", "rear",
                              "behind", "further", "farther", "furthest", "farthest")},
    **{w: ("y", +1) for w in ("bottom", "lower", "lowest", "bottommost", "front", "nearer",
                              "nearest", "closer", "closest")},
    **{w: ("area", +1) for w in ("big", "bigger", "biggest", "large", "larger", "largest",
                                 "huge", "giant", "wide", "wider", "widest")},
    **{w: ("area", -1) for w in ("small", "smaller", "smallest", "little", "tiny",
                                 "tinier", "tiniest", "mini", "narrow", "narrower")},
    **{w: ("height", +1) for w in ("tall", "taller", "tallest")},
    **{w: ("height", -1) for w in ("short", "shorter", "shortest", "flat", "flatter")},
}
MIDDLE_WORDS = frozenset({"middle", "centre", "center", "central", "medium", "mid"})
ORDINALS: dict[str, int] = {
    "first": 1, "1st": 1, "second": 2, "2nd": 2, "third": 3, "3rd": 3, "fourth": 4, "4th": 4,
    "fifth": 5, "5th": 5, "last": -1,
}
FILLERS = frozenset({"the", "a", "an", "that", "this", "those", "these", "one", "ones", "it",
                     "them", "please", "yes", "no", "i", "mean", "want", "my", "your", "of"})
FILLER_AFTER_COLOUR = frozenset({"one", "ones", "thing", "things", "object", "objects", "coloured",
                                 "colored", "item", "items"})


AttributeResult = ExplainedResult  # scores, kept, understood (constraints), reason


@dataclass
class Constraint:
    """One understood piece of the text: a per-candidate test or a relational selection."""

    description: str  # e.g. "colour=green", "not x=left", "label=cup", "ordinal=2"
    negated: bool = False
    # Per-candidate constraints: the soft score in [0, 1] and whether it is satisfied;
    # `relaxed` is the looser test used when no candidate passes `test` (near colours).
    test: Callable[[SeenObject], tuple[float, bool]] | None = None
    relaxed: Callable[[SeenObject], tuple[float, bool]] | None = None
    # Relational ones: the ids selected among a group, and soft scores over a group.
    select: Callable[[list[SeenObject]], set[int]] | None = None
    soft: Callable[[list[SeenObject]], dict[int, float]] | None = None


CLAUSE_BREAK = "|"  # a token that ends the scope of a negation


def _tokens(text: str) -> list[str]:
    """Lower-case words; punctuation and "but" become CLAUSE_BREAK ("not this one, the
    green one": the "not" stays in its clause)."""
    return [CLAUSE_BREAK if w in ",;.!?:" or w in ("but", "rather", "instead") else w
            for w in split_words(text, breaks=True, compounds=True)]


def _centre(entry: SeenObject, axis: str) -> float:
    x1, y1, x2, y2 = entry.bbox
    if axis == "x":
        return (x1 + x2) / 2
    if axis == "y":
        return (y1 + y2) / 2
    if axis == "height":
        return abs(y2 - y1)
    return abs(x2 - x1) * abs(y2 - y1)


def _extreme_selector(axis: str, direction: int) -> tuple[Callable, Callable]:
    def values(group: list[SeenObject]) -> dict[int, float]:
        return {e.id: direction * _centre(e, axis) for e in group}

    def select(group: list[SeenObject]) -> set[int]:
        vals = values(group)
        if len(vals) < 2:
            return set(vals)
        best = max(vals.values())
        if axis in ("area", "height"):
            limit = best - SIZE_TOLERANCE * abs(best)
        else:
            sizes = [abs(e.bbox[2] - e.bbox[0]) if axis == "x" else abs(e.bbox[3] - e.bbox[1])
                     for e in group]
            spread = max(vals.values()) - min(vals.values())
            limit = best - min(POSITION_TOLERANCE * spread, 0.5 * min(sizes))
        return {i for i, v in vals.items() if v >= limit}

    def soft(group: list[SeenObject]) -> dict[int, float]:
        vals = values(group)
        low, high = min(vals.values()), max(vals.values())
        return {i: 1.0 if high == low else (v - low) / (high - low) for i, v in vals.items()}

    return select, soft


def _middle_selector() -> tuple[Callable, Callable]:
    def soft(group: list[SeenObject]) -> dict[int, float]:
        xs = {e.id: _centre(e, "x") for e in group}
        ordered = sorted(xs.values())
        median = ordered[len(ordered) // 2] if len(ordered) % 2 else None
        spread = (ordered[-1] - ordered[0]) or 1.0
        if median is None:  # an even count has no middle object: nobody fits it well
            return {i: 0.0 for i in xs}
        return {i: 1.0 - abs(x - median) / spread for i, x in xs.items()}

    def select(group: list[SeenObject]) -> set[int]:
        return {i for i, s in soft(group).items() if s >= 1.0 - 1e-9}

    return select, soft


def _ordinal_selector(rank: int, from_right: bool) -> tuple[Callable, Callable]:
    def ordered(group: list[SeenObject]) -> list[int]:
        return [e.id for e in sorted(group, key=lambda e: _centre(e, "x"), reverse=from_right)]

    def select(group: list[SeenObject]) -> set[int]:
        ids = ordered(group)
        at = rank - 1 if rank > 0 else len(ids) + rank
        return {ids[at]} if 0 <= at < len(ids) else set()

    def soft(group: list[SeenObject]) -> dict[int, float]:
        ids = ordered(group)
        at = rank - 1 if rank > 0 else len(ids) + rank
        n = max(1, len(ids) - 1)
        return {i: max(0.0, 1.0 - abs(k - at) / n) for k, i in enumerate(ids)}

    return select, soft


class AttributeClarifier:
    """Understands colours, positions, sizes, ordinals and labels; needs no weights."""

    name = "attribute"

    def __init__(self, fallback_reason: str | None = None, lexicon: Lexicon | None = None) -> None:
        # Set by make_clarifier when CLIP was asked for but could not be loaded.
        self.fallback_reason = fallback_reason
        # The labels, synonyms and group words ("the fruit", "the tool") of the domain: its
        # `group_words` (dialog_agent/domains/kitchen/domain.yaml), else its category words.
        self.lexicon = lexicon if lexicon is not None else lexicon_of()
        self._labels = frozenset(self.lexicon.labels)
        self.description = "colours, positions, sizes, order and labels (no weights)"
        self.warnings: list[str] = [fallback_reason] if fallback_reason else []
        self._images = ImageCache()
        self._profiles: dict[tuple, dict[str, float]] = {}

    # --- colours -------------------------------------------------------------------------
    def colour_profile(self, entry: SeenObject, image_path: str | None) -> dict[str, float]:
        """Colour shares of the candidate: from the pixels when the picture can be read,
        else from the scene's `attributes.colour`, else empty (colour unknown)."""
        path = image_path or entry.image
        if path:
            try:
                image_key, image = self._images.get(path)
            except (OSError, ValueError) as error:
                log.warning("attribute clarifier: cannot read image %s (%s); using the scene's "
                            "colour attributes", path, error)
            else:
                key = (image_key, tuple(entry.bbox))
                if key not in self._profiles:
                    if len(self._profiles) > 256:
                        self._profiles.clear()
                    self._profiles[key] = colour_profile(image, entry.bbox)
                return self._profiles[key]
        colour = entry.attributes.get("colour")
        word = COLOUR_WORDS.get(str(colour).lower()) if colour else None
        return {word: 1.0} if word else {}

    # --- reading the text ----------------------------------------------------------------
    def parse(self, text: str, candidates: Sequence[SeenObject],
              image_path: str | None) -> list[Constraint]:
        """The constraints the text states, in the order they were said."""
        words = _tokens(text)
        labels_present = {c.label for c in candidates}
        constraints: list[Constraint] = []
        negate = False
        i = 0
        while i < len(words):
            word = words[i]
            nxt = words[i + 1] if i + 1 < len(words) else ""
            found: Constraint | None = None
            step = 1
            if word == CLAUSE_BREAK:
                negate = False
                i += 1
                continue
            if word in NEGATIONS or word.endswith("n't"):
                # "no" negates only what follows it at once ("no red ones"), not "no, the
                # green one", where it answers the question.
                negate = word != "no" or self._names_constraint(nxt, labels_present)
                i += 1
                continue
            # Attribute words first: the lexicon maps "red cup" onto its head noun "cup".
            if word == "orange" and "orange" in labels_present and not (
                    nxt in FILLER_AFTER_COLOUR or self._names_label(nxt)):
                found = self._label_constraint(frozenset({"orange"}), "orange")  # the fruit
            elif word in COLOUR_WORDS:
                found = self._colour_constraint(COLOUR_WORDS[word], image_path)
            elif word in ORDINALS:
                from_right = _says_from_right(words[i + 1:i + 5])
                select, soft = _ordinal_selector(ORDINALS[word], from_right)
                side = " from the right" if from_right else ""
                found = Constraint(f"ordinal={word}{side}", select=select, soft=soft)
            elif word in MIDDLE_WORDS:
                select, soft = _middle_selector()
                found = Constraint("x=middle", select=select, soft=soft)
            elif word in RELATION_WORDS:
                if not (word in ("left", "right") and _after_from(words, i)):
                    axis, direction = RELATION_WORDS[word]
                    select, soft = _extreme_selector(axis, direction)
                    found = Constraint(f"{axis}={word}", select=select, soft=soft)
            elif word in self.lexicon.group_words and self.lexicon.resolve_hint(word) is None:
                found = self._label_constraint(self.lexicon.group_words[word], word)
            else:
                # Two-word labels ("cell phone", "wine glass") before one-word ones.
                label = self._exact_label(f"{word} {nxt}") if nxt else None
                if label:
                    step = 2
                else:
                    label = self._exact_label(word)
                if label:
                    found = self._label_constraint(frozenset({label}), label)
            if found is not None:
                if negate:
                    found.negated = True
                    found.description = "not " + found.description
                    negate = False
                constraints.append(found)
            i += step
        return constraints

    def _names_constraint(self, word: str, labels_present: set[str]) -> bool:
        return bool(word) and (word in COLOUR_WORDS or word in RELATION_WORDS
                               or word in ORDINALS or word in MIDDLE_WORDS
                               or self._names_label(word))

    def _exact_label(self, phrase: str) -> str | None:
        """The label the phrase names as a whole. The lexicon falls back on the last word
        ("the cup" -> "cup"); here that would swallow the next word, so such phrases count
        only when the first word is not a word of its own (checked by the caller) and the
        phrase is not just a filler plus a label."""
        words = phrase.split(" ")
        if phrase in self._labels:
            return phrase
        if len(words) > 1 and (words[0] in FILLERS or self.lexicon.resolve_hint(words[0]) is not None):
            return None
        return self.lexicon.resolve_hint(phrase)

    def _names_label(self, word: str) -> bool:
        return bool(word) and (self.lexicon.resolve_hint(word) is not None or word in self.lexicon.group_words)

    def _label_constraint(self, labels: frozenset[str], said: str) -> Constraint:
        def test(entry: SeenObject) -> tuple[float, bool]:
            ok = entry.label in labels
            return (1.0 if ok else 0.0), ok

        return Constraint(f"label={said}", test=test)

    def _colour_constraint(self, colour: str, image_path: str | None) -> Constraint:
        def test(entry: SeenObject) -> tuple[float, bool]:
            profile = self.colour_profile(entry, image_path)
            share = profile.get(colour, 0.0)
            top = max(profile.values()) if profile else 0.0
            ok = share > 0 and (share >= top or share >= COLOUR_SHARE_NEEDED)
            return share, ok

        def near(entry: SeenObject) -> tuple[float, bool]:
            """Photos blur colour names: a white bowl in shade reads grey, an orange one
            brown. Used only when no candidate has the colour itself."""
            profile = self.colour_profile(entry, image_path)
            family = {colour, *COLOUR_NEIGHBOURS.get(colour, ())}
            share = sum(v for k, v in profile.items() if k in family)
            return share, share >= 0.5

        return Constraint(f"colour={colour}", test=test, relaxed=near)

    # --- deciding --------------------------------------------------------------------------
    def clarify(self, text: str, candidates: Sequence[SeenObject],
                image_path: str | None) -> AttributeResult:
        """Keep the candidates that satisfy every understood constraint.

        Scores: kept candidates get 0.5 + half their mean soft evidence, the others half of
        theirs, so the kept ones always rank first and the rest are ordered by how well
        they fit (the confirmation step walks down this order)."""
        candidates = list(candidates)
        constraints = self.parse(text, candidates, image_path)
        if not candidates:
            return AttributeResult({}, (), tuple(c.description for c in constraints),
                                   "there are no candidates")
        if not constraints:
            return AttributeResult({c.id: 0.0 for c in candidates}, (), (),
                                   f"no colour, position, size, order or label understood in "
                                   f"{text!r}")
        soft_sum = {c.id: 0.0 for c in candidates}
        standing = list(candidates)
        # Per-candidate tests first, then the relational selections in the order said.
        for constraint in constraints:
            if constraint.test is None:
                continue
            test = constraint.test
            if constraint.relaxed is not None and not any(test(e)[1] for e in candidates):
                test = constraint.relaxed
                constraint.description += " (near)"
            for entry in candidates:
                value, ok = test(entry)
                soft_sum[entry.id] += (1.0 - value) if constraint.negated else value
            standing = [e for e in standing if test(e)[1] != constraint.negated]
        for constraint in constraints:
            if constraint.select is None:
                continue
            for entry_id, value in constraint.soft(candidates).items():
                soft_sum[entry_id] += (1.0 - value) if constraint.negated else value
            if standing:
                chosen = constraint.select(standing)
                standing = [e for e in standing if (e.id in chosen) != constraint.negated]
        kept = tuple(e.id for e in standing)
        scores = {i: 0.5 * s / len(constraints) + (0.5 if i in kept else 0.0)
                  for i, s in soft_sum.items()}
        understood = tuple(c.description for c in constraints)
        if kept:
            names = ", ".join(f"{with_article(e.label)} (id {e.id})" for e in standing)
            reason = f"{' and '.join(understood)}: kept {names}"
        else:
            reason = f"no candidate fits {' and '.join(understood)}"
        return AttributeResult(scores, kept, understood, reason)


def _says_from_right(following: list[str]) -> bool:
    """"the second from the right" counts from the right; anything else from the left."""
    return "from" in following and "right" in following[following.index("from"):]


def _after_from(words: list[str], at: int) -> bool:
    """True for the "right" of "second from the right" (already used by the ordinal)."""
    return at >= 2 and "from" in words[max(0, at - 2):at] and any(
        w in ORDINALS for w in words[max(0, at - 5):at])
