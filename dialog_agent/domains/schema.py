"""The declared schema of a domain file (pydantic v2): field types and their messages.

Each field's `description` is what an error says it expects (`schema_errors`), so a rule
and its message are written once. The top level is checked here; each skill and object
entry is checked with its own model by `domains.loader`, so an error names the entry
(`skills.charge.second: ...`). The format is documented at the top of docs/domains.md.
"""
from __future__ import annotations

from typing import Any, ClassVar, Literal

from pydantic import BaseModel, ConfigDict, Field

from dialog_agent.domains.model import SECOND_KINDS

_STRICT = ConfigDict(strict=True, extra="forbid", frozen=True)
MAX_WORD = 60  # characters of one word, label or phrase
MAX_ITEMS = 100_000
Words = list[str]
DOMAIN_EXPECTED = "a mapping with domain:, skills: and objects:"
WORDS = "a list of words or phrases like [give, hand, plug in]"


class SkillDoc(BaseModel):
    """One skill: `carry: {say: [give, hand, bring], second: [person, place]}`."""

    EXPECTED: ClassVar[str] = "a mapping with say:, second:, substance: (or nothing)"
    model_config = _STRICT
    say: Words = Field([], max_length=1000, description=WORDS)
    second: list[Literal[SECOND_KINDS]] = Field(
        [], max_length=len(SECOND_KINDS),
        description=f"a list of what a second argument may be: {', '.join(SECOND_KINDS)} ([] for one object)")
    substance: bool = Field(False, description="true or false (may take a substance: pour, fill)")


class ObjectDoc(BaseModel):
    """One object label: `toolbox: {synonyms: [tool box], category: [box], container: true}`."""

    EXPECTED: ClassVar[str] = "a mapping with synonyms:, category:, container:, place: (or nothing)"
    model_config = _STRICT
    synonyms: Words = Field([], max_length=1000, description=WORDS)
    category: Words = Field([], max_length=100, description="a list of the category words that cover it, like [tool]")
    container: bool = Field(False, description="true or false (things can go in it)")
    place: bool = Field(False, description="true or false (things are put on it; it stays where it is)")


class ActivitiesDoc(BaseModel):
    """`activities:` as a mapping: one file (or list) per split, or EPIC-style narration tables."""

    model_config = _STRICT
    train: str | Words = Field(None, description="a file beside the domain file, or a list of phrases")
    validation: str | Words = Field(None, description="a file beside the domain file, or a list of phrases")
    epic: str = Field(None, max_length=1000,
                      description="a folder (relative to the domain file) of EPIC-KITCHENS-style narration tables")


class DomainDoc(BaseModel):
    """The whole file; skills and objects are checked entry by entry afterwards."""

    model_config = _STRICT
    domain: str = Field(..., pattern=r"^[a-z][a-z0-9_-]{0,39}$",
                        description="the domain's name: lower-case letters, digits, _ or - (like workbench)")
    about: str = Field("", max_length=1000, description="one line saying what the robot is")
    skills: dict[str, Any] = Field(..., min_length=1, max_length=1000,
                                   description="a mapping of skill names (API verbs) to their words")
    objects: dict[str, Any] = Field(..., min_length=1, max_length=10_000,
                                    description="a mapping of object labels to their synonyms and categories")
    places: Words = Field([], max_length=10_000, description="a list of places the robot is sent to (never pointed at)")
    activities: str | Words | ActivitiesDoc = Field(
        None, description="a file beside the domain file, a list of \"verb noun\" phrases, or a mapping "
        "with train:/validation: or epic:")
    responses: dict[str, str] = Field({}, description="a mapping of response keys (prompts/responses.yaml) to their wording")
    generic: Words = Field([], max_length=10_000,
                           description="a list of words that point without naming a kind (beside the general ones)")
    group_words: dict[str, Words] = Field(
        None, description="a mapping of a word to the labels it covers in a clarification (like fruit: [apple, banana])")
    generator: str = Field(None, max_length=1000,
                           description="a YAML file beside the domain file with the generator's lists for this domain")
