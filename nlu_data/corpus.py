"""The usable tasks of the narrations, and the draw of a task by verb class.

A narration becomes a one-object task (and, when its two nouns are joined by a
preposition, a two-object task); things that stay where they are become places."""
from __future__ import annotations

import random

from dialog_agent.lexicon import resolve_hint
from dialog_agent.nlu_io import verb_classes
from nlu_data.draws import weighted
from nlu_data.language import language
from nlu_data.narrations import Narration, NounClass
from nlu_data.phrases import VerbForm, preposition_between, render_noun, verb_said, words_of
from nlu_data.records import FIXED_CATEGORIES, Task, Thing


class Corpus:
    """The usable tasks of one narration file (train or validation)."""

    def __init__(self, narrations: list[Narration], verb_table: dict[int, tuple[str, tuple[str, ...]]],
                 noun_table: dict[int, NounClass]) -> None:
        lang = language()
        allowed = verb_classes()
        skip = set(lang["skip_verb_classes"])
        bad_verbs = set(lang["bad_surface_verbs"])
        curated = {k: tuple(VerbForm.parse(v) for v in vs) for k, vs in lang["surface_verbs"].items()}
        self.one: list[Task] = []
        self.two: list[Task] = []
        self.carryable: list[Thing] = []
        self.places: list[Thing] = []
        not_places = set(lang["not_places"])

        def is_place(thing: Thing) -> bool:
            return thing.category in FIXED_CATEGORIES and thing.phrase.split()[-1] not in not_places

        for n in narrations:
            if n.verb_class not in verb_table:
                continue
            key = verb_table[n.verb_class][0]
            if key not in allowed or key in skip or not verb_said(n):
                continue
            words = words_of(n.text)
            things = []
            for noun, cls in zip(n.nouns, n.noun_classes):
                phrase = render_noun(noun, words)
                if phrase is None or cls not in noun_table:
                    things = []
                    break
                things.append(Thing(phrase, noun_table[cls].category, resolve_hint(phrase)))
            if not things:
                continue
            own = VerbForm.parse(n.verb) if n.verb not in bad_verbs else None
            forms = self._forms(own, curated.get(key, ()), key)
            first = things[0]
            if is_place(first):
                self.places.append(first)
            elif first.category not in FIXED_CATEGORIES:
                self.carryable.append(first)
            self.one.append(Task(key, forms, (first,), None, n))
            if len(things) == 2:
                prep = preposition_between(n, things[0].phrase, things[1].phrase)
                if prep is None or things[0].phrase == things[1].phrase:
                    continue
                verb = "insert" if key == "put" and prep in ("in", "into", "inside") else key
                if verb != key:
                    forms = self._forms(own, curated.get(verb, ()), verb)
                self.two.append(Task(verb, forms, tuple(things), prep, n))
                if is_place(things[1]):
                    self.places.append(things[1])
        if not self.one or not self.two:
            raise ValueError("too few usable narrations to build a dataset")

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
