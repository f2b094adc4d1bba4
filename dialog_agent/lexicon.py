"""The default (kitchen) domain's lexicon as module functions, for code that has no domain in
hand, and `lexicon_of(domain)` (None: the kitchen's) for code that may have one. The lexicon
itself (`dialog_agent.domains.lexicon.Lexicon`) says which label a noun the user said names,
and knows places and generic words.
"""
from __future__ import annotations

from dialog_agent.domains import Domain, kitchen_domain
from dialog_agent.domains.lexicon import Lexicon, general_generic_words

__all__ = ["Lexicon", "general_generic_words", "lexicon_of", "synonyms", "resolve_hint",
           "category_words", "rooms", "is_room", "is_generic_reference"]


def lexicon_of(domain: "Domain | None" = None) -> Lexicon:
    """The lexicon of `domain`; the default (kitchen) domain's when None."""
    return (domain if domain is not None else kitchen_domain()).lexicon


def synonyms() -> dict[str, tuple[str, ...]]:
    """Kitchen label -> the other nouns that name it."""
    return lexicon_of().synonyms


def resolve_hint(noun: str) -> str | None:
    """The kitchen label a noun names, or None when it names none."""
    return lexicon_of().resolve_hint(noun)


def category_words() -> dict[str, frozenset[str]]:
    """Clarification noun -> the kitchen labels it covers ("fruit" -> apple, banana, orange)."""
    return lexicon_of().group_words


def rooms() -> tuple[str, ...]:
    """The rooms of a home the kitchen robot can be sent to, in file order."""
    return lexicon_of().rooms


def is_room(noun: str) -> bool:
    return lexicon_of().is_room(noun)


def is_generic_reference(noun: str) -> bool:
    return lexicon_of().is_generic_reference(noun)
