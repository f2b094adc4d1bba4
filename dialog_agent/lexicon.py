"""The default (kitchen) domain's lexicon as module functions, for code that has no domain in
hand; code serving a domain asks `domain.lexicon` (`dialog_agent.domains.lexicon.Lexicon`:
which label a noun the user said names, places, generic words).
"""
from __future__ import annotations

from dialog_agent.domains import kitchen_domain
from dialog_agent.domains.lexicon import Lexicon, general_generic_words

__all__ = ["Lexicon", "general_generic_words", "default_lexicon", "synonyms", "resolve_hint",
           "category_words", "rooms", "is_room", "is_generic_reference"]


def default_lexicon() -> Lexicon:
    """The lexicon of the default (kitchen) domain."""
    return kitchen_domain().lexicon


def synonyms() -> dict[str, tuple[str, ...]]:
    """Kitchen label -> the other nouns that name it."""
    return default_lexicon().synonyms


def resolve_hint(noun: str) -> str | None:
    """The kitchen label a noun names, or None when it names none."""
    return default_lexicon().resolve_hint(noun)


def category_words() -> dict[str, frozenset[str]]:
    """Clarification noun -> the kitchen labels it covers ("fruit" -> apple, banana, orange)."""
    return default_lexicon().group_words


def rooms() -> tuple[str, ...]:
    """The rooms of a home the kitchen robot can be sent to, in file order."""
    return default_lexicon().rooms


def is_room(noun: str) -> bool:
    return default_lexicon().is_room(noun)


def is_generic_reference(noun: str) -> bool:
    return default_lexicon().is_generic_reference(noun)
