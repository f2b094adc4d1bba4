"""The generator's words: the language every domain shares (`language.yaml`) and the lists
of one domain (its domain file, and the kitchen's `generator.yaml` beside it), loaded once
per domain.

Keeping the words in YAML lets a reviewer read and extend the frames, references and surface
verbs without touching the sampling logic. A domain without a generator file gets its lists
made from its domain file (`domain_lists`): every object may be pointed at, a category word
groups its objects, the places are its destinations.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

if TYPE_CHECKING:
    from dialog_agent.domains import Domain

LANGUAGE_FILE = Path(__file__).resolve().parent / "language.yaml"
# The lists a domain's generator file may hold (each replaces the made one).
DOMAIN_KEYS = frozenset({
    "coco_pools", "distractors", "any_object_verbs", "verb_lexicon", "rare_verbs", "instruments",
    "instrument_kinds", "instrument_categories", "mass_categories", "object_parts",
    "object_part_holders", "background_places", "not_places", "bad_surface_verbs",
    "skip_verb_classes", "place_categories", "drink_labels", "food_labels", "drink_categories",
    "food_categories", "spare_distractors",
})
PLACE_CATEGORY = "place"  # the category of a domain's `place: true` objects and its places
OTHER_CATEGORY = "other"  # a noun of the activities that is no object of the domain


@dataclass(frozen=True)
class Frame:
    """A request frame: `template` holds `{c}` (a clause) or `{np}` (a noun phrase)."""

    id: str
    template: str
    question: bool


@lru_cache(maxsize=1)
def general_language() -> dict[str, Any]:
    """`language.yaml`: the words of requests in any domain."""
    return yaml.safe_load(LANGUAGE_FILE.read_text(encoding="utf-8"))


def object_category(domain: "Domain", label: str | None) -> str:
    """The generator's category of a label: its first category word, `place`, or `other`."""
    obj = next((o for o in domain.objects if o.label == label), None) if label else None
    if obj is None:
        return OTHER_CATEGORY
    if obj.place:
        return PLACE_CATEGORY
    return obj.category[0] if obj.category else OTHER_CATEGORY


def domain_lists(domain: "Domain") -> dict[str, Any]:
    """The domain's lists, made from its domain file where its generator file has none."""
    pointable = [o.label for o in domain.objects if not o.place]
    pools: dict[str, list[str]] = {"handheld": pointable or list(domain.labels)}
    for obj in domain.objects:
        pools.setdefault(object_category(domain, obj.label), []).append(obj.label)
    made: dict[str, Any] = {
        "coco_pools": pools, "distractors": list(domain.labels), "any_object_verbs": sorted(domain.verbs),
        "verb_lexicon": {}, "rare_verbs": {}, "instruments": {}, "instrument_kinds": {},
        "instrument_categories": [], "mass_categories": [], "object_parts": {}, "object_part_holders": [],
        "background_places": list(domain.places) + [o.label for o in domain.objects if o.place],
        "not_places": [], "bad_surface_verbs": [], "skip_verb_classes": [],
        "place_categories": [PLACE_CATEGORY], "drink_labels": [], "food_labels": [], "drink_categories": [],
        "food_categories": [], "spare_distractors": list(domain.labels[:2]),
    }
    unknown = sorted(set(domain.generator) - DOMAIN_KEYS)
    if unknown:
        raise ValueError(f"{domain.path}: generator: unknown list {unknown[0]!r}; expected one of "
                         f"{', '.join(sorted(DOMAIN_KEYS))}")
    made.update(domain.generator)
    made["background_places"] = made["background_places"] or ["bench"]
    return made


@lru_cache(maxsize=8)
def _language_of(domain: "Domain") -> dict[str, Any]:
    data = dict(general_language())
    data.update(domain_lists(domain))
    data["destination_rooms"] = list(domain.places)
    data["surface_verbs"] = {skill.name: list(skill.say) for skill in domain.skills if skill.say}
    data["categories_by_label"] = {o.label: tuple(o.category) for o in domain.objects if o.category}
    return data


def language(domain: "Domain | None" = None) -> dict[str, Any]:
    """The generator's words for `domain` (default: the kitchen): language.yaml and the
    domain's lists, `destination_rooms` (its places), `surface_verbs` (its skills' words)."""
    from dialog_agent.domains import load_domain

    return _language_of(load_domain(domain))


def _frames(section: str, prefix: str = "") -> tuple[Frame, ...]:
    return tuple(
        Frame(prefix + key, value["t"], bool(value.get("q", False)))
        for key, value in general_language()[section].items()
    )


@lru_cache(maxsize=1)
def clause_frames() -> tuple[Frame, ...]:
    return _frames("frames")


@lru_cache(maxsize=1)
def carry_np_frames() -> tuple[Frame, ...]:
    return _frames("carry_np_frames", "np:")


def category_words_for(domain: "Domain | None" = None) -> dict[str, tuple[str, ...]]:
    """Label -> the category words that cover it ("apple" -> fruit, food, snack)."""
    return language(domain)["categories_by_label"]


def knobs(section: str) -> dict[str, Any]:
    """One group of the generator's probabilities and counts (`knobs:` in language.yaml)."""
    return general_language()["knobs"][section]
