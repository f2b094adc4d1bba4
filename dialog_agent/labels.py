"""Object labels: their plurals, articles and counted lists.

The clarification responses of DESIGN §3 talk about labels ("I see an apple", "I only see
a cup and bowls"); this module is the one place that knows English morphology for them.
"""
from __future__ import annotations

from collections import Counter
from typing import Iterable

# Nouns that are already plural (or have no singular use): no article, no extra "s".
PLURAL_ONLY = frozenset({
    "scissors", "skis", "tongs", "clothes", "glasses", "pliers", "trousers", "jeans",
    "headphones", "chopsticks", "sheets", "noodles", "crisps", "peas", "lentils", "beans",
    "oats", "grapes", "leftovers", "spreads", "fishcakes", "breadcrumbs", "raisins",
})
UNCOUNTABLE = frozenset({
    "sheep", "fish", "salmon", "tuna", "deer", "shrimp", "cutlery", "broccoli", "rice", "bread",
})
IRREGULAR_PLURALS = {
    "person": "people", "knife": "knives", "mouse": "mice", "leaf": "leaves",
    "loaf": "loaves", "shelf": "shelves", "half": "halves", "child": "children",
    "foot": "feet", "tooth": "teeth", "man": "men", "woman": "women", "potato": "potatoes",
    "tomato": "tomatoes", "mango": "mangoes", "echo": "echoes", "cactus": "cacti",
}
# Words starting with a vowel letter but a consonant sound, and the reverse.
A_EXCEPTIONS = ("uni", "use", "usb", "euro", "one", "ukulele", "utensil")
AN_EXCEPTIONS = ("hour", "honest", "herb")


def _pluralize_word(word: str) -> str:
    lower = word.lower()
    if lower in PLURAL_ONLY or lower in UNCOUNTABLE:
        return word
    if lower in IRREGULAR_PLURALS:
        return IRREGULAR_PLURALS[lower]
    if lower.endswith(("s", "x", "z", "ch", "sh")):
        return word + "es"
    if lower.endswith("y") and len(lower) > 1 and lower[-2] not in "aeiou":
        return word[:-1] + "ies"
    return word + "s"


def pluralize(phrase: str) -> str:
    """Plural of a noun phrase: its last word is inflected ("wine glass" -> "wine glasses")."""
    phrase = phrase.strip()
    if not phrase:
        return phrase
    # "bottle of water" -> "bottles of water": inflect the head before "of".
    words = phrase.split(" ")
    if "of" in words[1:]:
        at = words.index("of", 1)
        words[at - 1] = _pluralize_word(words[at - 1])
        return " ".join(words)
    words[-1] = _pluralize_word(words[-1])
    return " ".join(words)


def singular_forms(phrase: str) -> list[str]:
    """The singular phrases whose plural is `phrase` ("cups" -> ["cup"], "knives" ->
    ["knife"], "glasses" -> ["glass"]); empty when `phrase` is no regular or listed plural.
    Several may fit ("buses": "buse", "bus"); the caller picks the one it knows."""
    phrase = phrase.strip()
    head, _, last = phrase.rpartition(" ")
    lower = last.lower()
    found = [single for single, plural in IRREGULAR_PLURALS.items() if plural == lower]
    for suffix, back in (("ies", "y"), ("es", ""), ("s", "")):
        if lower.endswith(suffix) and len(lower) > len(suffix):
            found.append(lower[: -len(suffix)] + back)
    prefix = f"{head} " if head else ""
    return [prefix + single for single in dict.fromkeys(found)
            if _pluralize_word(single) == lower and single != lower]


def is_plural_only(phrase: str) -> bool:
    """True for nouns like "scissors" that take no article and no plural ending."""
    return phrase.strip().split(" ")[-1].lower() in PLURAL_ONLY


def indefinite_article(phrase: str) -> str:
    """"a" or "an" before a singular noun phrase, by its first sound: "an apple", "a cup",
    "a utensil", "an hour"."""
    lower = phrase.strip().lower()
    if lower.startswith(AN_EXCEPTIONS):
        return "an"
    if lower.startswith(A_EXCEPTIONS):
        return "a"
    return "an" if lower[:1] in "aeiou" else "a"


def with_article(phrase: str) -> str:
    """"apple" -> "an apple", "cup" -> "a cup", "scissors" -> "scissors"."""
    phrase = phrase.strip()
    if is_plural_only(phrase):
        return phrase
    return f"{indefinite_article(phrase)} {phrase}"


def join_words(items: list[str]) -> str:
    """["a", "b"] -> "a and b", ["a", "b", "c"] -> "a, b, and c": a serial comma from three
    items on, as the reference targets of Constantin et al. (2022) write lists (DESIGN §3)."""
    if not items:
        return ""
    if len(items) <= 2:
        return " and ".join(items)
    return ", ".join(items[:-1]) + ", and " + items[-1]


def counted_list(labels: Iterable[str]) -> str:
    """The `<list>` of DESIGN §3: each label once, in first-seen order, singular with an
    article when seen once, plural when seen more often ("a frisbee, a cup, and wine glasses")."""
    counts = Counter(labels)
    parts = [with_article(label) if n == 1 else pluralize(label) for label, n in counts.items()]
    return join_words(parts)
