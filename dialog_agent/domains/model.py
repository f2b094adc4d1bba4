"""The domain of a robot as the framework reads it: its skills (the API verbs), the objects
its perception reports, the places it is sent to, what happens in its world, and its own
wording of the responses. Built by `domains.loader` from a domain file (docs/domains.md);
handed around as a value, so two domains can live in one process."""
from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Mapping

if TYPE_CHECKING:
    from dialog_agent.domains.lexicon import Lexicon

# What the second argument of a skill may be.
SECOND_KINDS = ("place", "container", "person", "instrument")


@dataclass(frozen=True)
class Skill:
    """An API verb of the robot's executive and the words that ask for it."""

    name: str
    say: tuple[str, ...] = ()
    second: tuple[str, ...] = ()  # of SECOND_KINDS; empty: one object
    substance: bool = False


@dataclass(frozen=True)
class DomainObject:
    """A label the perception reports, the other nouns for it and the words of its group."""

    label: str
    synonyms: tuple[str, ...] = ()
    category: tuple[str, ...] = ()
    container: bool = False
    place: bool = False


@dataclass(frozen=True)
class Activities:
    """What happens in the domain's world, per split: either "verb noun" phrases (`phrases`)
    or a folder of EPIC-KITCHENS-style narration tables (`epic_dir`)."""

    phrases: Mapping[str, tuple[str, ...]] = field(default_factory=dict)  # split -> phrases
    epic_dir: Path | None = None
    files: tuple[Path, ...] = ()  # the files they were read from (beside the domain file)


@dataclass(frozen=True, eq=False)
class Domain:
    """One robot's world (see the module docstring). Compared by identity: a loaded domain
    is one value; `sha256` tells two loads of the same file apart from different files."""

    name: str
    about: str
    skills: tuple[Skill, ...]
    objects: tuple[DomainObject, ...]
    places: tuple[str, ...] = ()
    activities: Activities = field(default_factory=Activities)
    responses: Mapping[str, str] = field(default_factory=dict)
    generic: tuple[str, ...] = ()
    group_words: Mapping[str, tuple[str, ...]] | None = None
    generator: Mapping[str, object] = field(default_factory=dict)
    path: Path | None = None
    files: tuple[Path, ...] = ()  # the domain file and every file it names

    @cached_property
    def verbs(self) -> frozenset[str]:
        """The API verbs: what the NLU may write and the executive accepts."""
        return frozenset(skill.name for skill in self.skills)

    @cached_property
    def labels(self) -> tuple[str, ...]:
        """The object labels, in file order."""
        return tuple(obj.label for obj in self.objects)

    def skill(self, name: str) -> Skill | None:
        return next((skill for skill in self.skills if skill.name == name), None)

    @cached_property
    def lexicon(self) -> "Lexicon":
        """Which label a noun the user said names, rooms, generic words (`domains.lexicon`)."""
        from dialog_agent.domains.lexicon import Lexicon
        from dialog_agent.labels import pluralize

        synonyms = {obj.label: obj.synonyms for obj in self.objects if obj.synonyms}
        groups = self.group_words
        if groups is None:  # each category word (and its plural) covers its labels
            derived: dict[str, list[str]] = {}
            for obj in self.objects:
                for word in obj.category:
                    for form in (word, pluralize(word)):
                        derived.setdefault(form, []).append(obj.label)
            groups = derived
        return Lexicon(self.labels, synonyms, self.places, self.generic, groups)

    @property
    def sha256(self) -> str:
        """One digest over the bytes of the domain file and the files it names, in order,
        as they are on disk now (a model directory's copy is checked against its card)."""
        digest = hashlib.sha256()
        for path in self.files:
            digest.update(path.name.encode("utf-8") + b"\0")
            digest.update(hashlib.sha256(path.read_bytes()).digest())
        return digest.hexdigest()

    def response_templates(self) -> dict[str, str]:
        """prompts/responses.yaml with this domain's overrides."""
        import prompts

        return {**prompts.load("responses"), **self.responses}

    def sentence(self, key: str, **fields: str) -> str:
        """A response of prompts/responses.yaml (or this domain's override), filled in."""
        import prompts

        if key in self.responses:
            return self.responses[key].format(**fields)
        return prompts.sentence("responses", key, **fields)
