"""The records the generator hands around: a task's objects, the task, a finished sample,
and the sample's draft before styling, plus the fixed sets of outcomes and capabilities."""
from __future__ import annotations

from dataclasses import dataclass, field

from nlu_data.narrations import Narration
from nlu_data.phrases import VerbForm

CATEGORIES = ("api_one_nopoint", "api_one_point", "api_two_nopoint", "api_two_point", "clarification")
RESPONSE_KEYS = (
    "cannot_see_hint", "cannot_see_anything", "cannot_see_hint_but_one", "only_see_list",
    "multiple_hint", "which_one_class", "point_or_describe",
)
HINT_RESPONSES = frozenset({"cannot_see_hint", "cannot_see_hint_but_one", "only_see_list", "multiple_hint"})
# What a sample may use beyond the plain request (recorded in its `capabilities` field).
CAPABILITIES = ("verb_lexicon", "adjunct", "reason", "instrument_frame", "partitive", "typo", "casing",
                "vocative", "benefactive", "located_person", "background", "rare_verb", "name",
                "object_part", "container_here", "noun_typo")


@dataclass(frozen=True)
class Thing:
    """An object of a task: how EPIC names it and which COCO class (if any) it is."""

    phrase: str
    category: str
    coco: str | None


@dataclass(frozen=True)
class Task:
    """What a request asks for: the verb class, the words it may be said with, its objects."""

    verb: str  # verb class key = the API verb
    forms: tuple[VerbForm, ...]  # surface verbs it may be said with
    things: tuple[Thing, ...]
    preposition: str | None
    narration: Narration


@dataclass(frozen=True)
class Reference:
    """How the user refers to the pointed object: the noun phrase said, the meaning's
    argument (`#cup` or `#`), the hint (None for a generic reference), the outcome
    ("api" resolved to "api_hint"/"api_generic") and the COCO label it is shown as."""

    np: str
    arg: str
    hint: str | None
    outcome: str
    label: str


@dataclass(frozen=True)
class Objects:
    """The objects of a two-object request: the noun phrases said, the meaning's arguments,
    the candidate labels, which one is pointed at (None without pointing) and its hint."""

    nps: list[str]
    args: list[str]
    labels: list[str]
    slot: int | None
    hint: str | None


@dataclass
class Draft:
    """A request before styling and noise: what `Builder.finish` turns into a Sample."""

    pointing: bool
    labels: list[str]
    utterance: str
    question: bool
    meaning: str
    task: Task
    frame: str
    form: VerbForm | None
    slot: int | None
    hint: str | None
    used: list[str]


@dataclass
class Sample:
    """One generated NLU sample, as written to the dataset's JSONL."""

    source: str
    meaning: str
    target: str
    category: str
    template: str | None
    narration: str
    narration_line: int
    verb: str
    nouns: list[str]
    frame: str
    surface_verb: str
    pointed_slot: int | None
    hint: str | None
    labels: list[str] = field(default_factory=list)
    capabilities: list[str] = field(default_factory=list)

    def as_dict(self) -> dict:
        return {
            "source": self.source, "meaning": self.meaning, "target": self.target,
            "category": self.category, "template": self.template, "narration": self.narration,
            "narration_line": self.narration_line, "verb": self.verb, "nouns": self.nouns,
            "frame": self.frame, "surface_verb": self.surface_verb,
            "pointed_slot": self.pointed_slot, "hint": self.hint,
            "capabilities": self.capabilities,
        }
