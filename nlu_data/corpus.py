"""The usable tasks of the activities, and the draw of a task by verb class.

An activity (an EPIC narration for the kitchen, a "verb noun" phrase of a domain file)
becomes a one-object task (and, when its two nouns are joined by a preposition, a
two-object task); things that stay where they are become places."""
from __future__ import annotations

import random
from typing import TYPE_CHECKING

from nlu_data.draws import weighted
from nlu_data.language import language
from nlu_data.narrations import Narration, NounClass
from nlu_data.phrases import VerbForm, preposition_between, render_noun, verb_said, words_of
from nlu_data.records import Task, Thing

if TYPE_CHECKING:
    from dialog_agent.domains import Domain

_CONTAINER_PREPOSITIONS = ("in", "into", "inside")


class Corpus:
    """The usable tasks of one split's activities (train or validation)."""

    def __init__(self, narrations: list[Narration], verb_table: dict[int, tuple[str, tuple[str, ...]]],
                 noun_table: dict[int, NounClass], domain: "Domain | None" = None) -> None:
        """The tasks of EPIC-style narrations (the kitchen's activities)."""
        self._start(domain)
        for n in narrations:
            if n.verb_class not in verb_table:
                continue
            key = verb_table[n.verb_class][0]
            if key not in self.allowed or key in self.skip or not verb_said(n):
                continue
            words = words_of(n.text)
            things = []
            for noun, cls in zip(n.nouns, n.noun_classes):
                phrase = render_noun(noun, words)
                if phrase is None or cls not in noun_table:
                    things = []
                    break
                things.append(Thing(phrase, noun_table[cls].category, self.resolve(phrase)))
            if not things:
                continue
            own = VerbForm.parse(n.verb) if n.verb not in self.bad_verbs else None
            prep = None
            if len(things) == 2:
                prep = preposition_between(n, things[0].phrase, things[1].phrase)
            self.add(key, own, things, prep, n)
        self.check()

    def _start(self, domain: "Domain | None") -> None:
        from dialog_agent.domains import load_domain

        self.domain = load_domain(domain)
        lang = language(self.domain)
        self.allowed = self.domain.verbs
        self.resolve = self.domain.lexicon.resolve_hint
        self.skip = set(lang["skip_verb_classes"])
        self.bad_verbs = set(lang["bad_surface_verbs"])
        self.fixed = frozenset(lang["place_categories"])
        self.curated = {k: tuple(VerbForm.of_said(v) for v in vs) for k, vs in lang["surface_verbs"].items()}
        self.not_places = set(lang["not_places"])
        self.one: list[Task] = []
        self.two: list[Task] = []
        self.carryable: list[Thing] = []
        self.places: list[Thing] = []

    def is_place(self, thing: Thing) -> bool:
        return thing.category in self.fixed and thing.phrase.split()[-1] not in self.not_places

    def add(self, key: str, own: VerbForm | None, things: list[Thing], prep: str | None,
            n: Narration) -> None:
        """The tasks of one activity: its verb class, its own verb (None: not usable), its
        one or two objects and the preposition between them (None: no two-object task)."""
        forms = self._forms(own, self.curated.get(key, ()), key)
        first = things[0]
        if self.is_place(first):
            self.places.append(first)
        elif first.category not in self.fixed:
            self.carryable.append(first)
        self.one.append(Task(key, forms, (first,), None, n))
        if len(things) == 2:
            if prep is None or things[0].phrase == things[1].phrase:
                return
            into = key == "put" and prep in _CONTAINER_PREPOSITIONS and "insert" in self.allowed
            verb = "insert" if into else key
            if verb != key:
                forms = self._forms(own, self.curated.get(verb, ()), verb)
            self.two.append(Task(verb, forms, tuple(things), prep, n))
            if self.is_place(things[1]):
                self.places.append(things[1])

    def check(self) -> None:
        if not self.one:
            raise ValueError("no usable activities to build a dataset from")

    @staticmethod
    def _forms(own: VerbForm | None, curated: tuple[VerbForm, ...], key: str) -> tuple[VerbForm, ...]:
        """The narration's own verb first (when usable), then the curated instances."""
        if own is not None:
            return (own,) + curated
        return curated or (VerbForm.parse(key),)


class TaskPicker:
    """Draws tasks so that a verb class's share goes with (its number of narrations)**balance.

    EPIC-KITCHENS narrates what a cook does, so "take" and "put" outnumber "peel" 40 to 1
    and "water" 600 to 1; a model trained on narration frequency barely learns the rare
    requests. `balance` 1.0 keeps the narration frequency (exactly `rng.choice(tasks)`, same
    draws), 0.0 gives every verb class the same share, in between flattens the tail."""

    def __init__(self, tasks: list[Task], balance: float = 1.0) -> None:
        if not 0.0 <= balance <= 1.0:
            raise ValueError(f"verb balance must be between 0 and 1, got {balance}")
        self.tasks = tasks
        self.balance = balance
        groups: dict[str, list[Task]] = {}
        for task in tasks:
            groups.setdefault(task.verb, []).append(task)
        self.weights = [(float(len(groups[verb])) ** balance, groups[verb]) for verb in sorted(groups)]

    def __call__(self, rng: random.Random) -> Task:
        if self.balance == 1.0:
            return rng.choice(self.tasks)
        return rng.choice(weighted(rng, self.weights))
