"""Build one NLU sample: pick a task from a narration, word it as a request, pick the
pointing candidates for the wanted outcome, and let `decide` write the target.

The wanted outcome (category, and for clarifications the response) steers the choices;
`decide` is still the only judge of the target, and a sample whose outcome differs from
the wanted one is thrown away by the caller.
"""
from __future__ import annotations

import random
import re
from typing import Callable
from dataclasses import dataclass, field
from functools import lru_cache

from dialog_agent.decision import decide, hint_matches
from dialog_agent.labels import indefinite_article
from dialog_agent.lexicon import resolve_hint, synonyms
from dialog_agent.nlu_io import parse_meaning, verb_classes
from nlu_data.language import Frame, carry_np_frames, category_words_for, clause_frames, language
from nlu_data.narrations import Narration, NounClass
from nlu_data.noise import random_capitals, typo
from nlu_data.phrases import (
    PRONOUNS, VerbForm, one_entity_clause, preposition_between, render_noun, two_entity_clause,
    verb_lexicon, verb_said, words_of,
)

CATEGORIES = ("api_one_nopoint", "api_one_point", "api_two_nopoint", "api_two_point", "clarification")
RESPONSE_KEYS = (
    "cannot_see_hint", "cannot_see_anything", "cannot_see_hint_but_one", "only_see_list",
    "multiple_hint", "which_one_class", "point_or_describe",
)
HINT_RESPONSES = frozenset({"cannot_see_hint", "cannot_see_hint_but_one", "only_see_list", "multiple_hint"})
DRINK_LABELS = frozenset({"bottle", "cup", "wine glass"})
FOOD_LABELS = frozenset({"banana", "apple", "sandwich", "orange", "broccoli", "carrot", "hot dog",
                         "pizza", "donut", "cake"})
# EPIC categories of things that stay where they are (a destination, not a thing to bring).
FIXED_CATEGORIES = frozenset({"furniture", "storage", "appliances"})
# What a sample may use beyond the plain request (recorded in its `capabilities` field).
CAPABILITIES = ("verb_lexicon", "adjunct", "reason", "instrument_frame", "partitive", "typo", "casing")
# Words a request says once: an adjunct or reason that repeats them is not used.
_SAID_ONCE = re.compile(r"\b(now|please|again|quickly)\b.*\b\1\b")


@dataclass(frozen=True)
class Thing:
    """An object of a task: how EPIC names it and which COCO class (if any) it is."""

    phrase: str
    category: str
    coco: str | None


@dataclass(frozen=True)
class Task:
    verb: str  # verb class key = the API verb
    forms: tuple[VerbForm, ...]  # surface verbs it may be said with
    things: tuple[Thing, ...]
    preposition: str | None
    narration: Narration


@dataclass
class Sample:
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


def _weighted(rng: random.Random, pairs: list[tuple[float, object]]):
    total = sum(w for w, _ in pairs)
    r = rng.random() * total
    for weight, value in pairs:
        r -= weight
        if r <= 0:
            return value
    return pairs[-1][1]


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
        return rng.choice(_weighted(rng, self.weights))


class Builder:
    """Turns (corpus, wanted outcome, rng) into a Sample or None."""

    def __init__(self, corpus: Corpus, verb_balance: float = 1.0) -> None:
        self.corpus = corpus
        self.pick_one = TaskPicker(corpus.one, verb_balance)
        self.pick_two = TaskPicker(corpus.two, verb_balance)
        lang = language()
        self.lang = lang
        self.pools = {k: tuple(v) for k, v in lang["coco_pools"].items()}
        self.distractors = tuple(lang["distractors"])
        self.any_object = frozenset(lang["any_object_verbs"])
        self.frames = clause_frames()
        self.np_frames = carry_np_frames()
        self.carry_frames = tuple(f for f in self.frames if "for me" not in f.template)
        self.synonyms = synonyms()
        self.categories = category_words_for()
        self.carry_forms = (VerbForm.parse("bring"),)
        self.lexicon = verb_lexicon()
        self.shares = lang["capability_shares"]
        self.adjuncts = lang["adjuncts"]
        self.reasons = lang["reasons"]
        self.instrument_categories = frozenset(lang["instrument_categories"])
        self.mass_categories = frozenset(lang["mass_categories"])
        self.instruments = lang["instruments"]
        self.instrument_tasks = [t for t in corpus.one if t.verb in self.instruments]

    # ---- objects and references -------------------------------------------------------
    def coco_for(self, thing: Thing, verb: str, rng: random.Random, second: bool = False) -> str:
        """The COCO label a pointed object is shown as. The second object of a two-entity
        call (where something goes, what it is done with) keeps to its own kind."""
        if thing.coco and rng.random() < 0.7:
            return thing.coco
        if thing.category not in self.pools:
            return rng.choice(self.pools["handheld"])
        if (verb in self.any_object or verb == "carry") and thing.category not in FIXED_CATEGORIES \
                and not second and rng.random() < 0.6:
            return rng.choice(self.pools["handheld"])  # any object can be taken or brought
        return rng.choice(self.pools[thing.category])  # "cut" keeps to food, "pour" to drinks

    def hint_for(self, thing: Thing, label: str, rng: random.Random, allow_unmapped: bool) -> str:
        """The noun the user says for a pointed object of COCO class `label`."""
        if allow_unmapped and thing.coco is None and rng.random() < 0.35:
            hint = thing.phrase
        elif thing.coco == label and rng.random() < 0.4:
            hint = thing.phrase
        elif label in self.synonyms and rng.random() < 0.25:
            hint = rng.choice([s for s in self.synonyms[label] if ":" not in s])
        else:
            hint = label
        if rng.random() < 0.1 and len(hint.split()) == 1 and label in self.pools["handheld"]:
            hint = f"{rng.choice(self.lang['colours'])} {hint}"
        return hint

    def generic_reference(self, label: str | None, rng: random.Random) -> str:
        words = self.categories.get(label or "", ())
        if words and rng.random() < 0.3:
            return f"{rng.choice(['this', 'that', 'the', 'this', 'that'])} {rng.choice(words)}"
        return rng.choice(self.lang["deictics"])

    def plain_np(self, phrase: str, rng: random.Random, allow_deictic: bool = False) -> str:
        if allow_deictic and rng.random() < 0.08:
            det = rng.choice(["this", "that"])
        else:
            det = rng.choice(self.lang["determiners"])
            if det == "a":
                det = indefinite_article(phrase)
        return f"{det} {phrase}".strip()

    def distractor(self, label: str, rng: random.Random, avoid_hint: str | None) -> str:
        for _ in range(20):
            if rng.random() < 0.4:
                pool = next((p for k, p in self.pools.items() if k != "handheld" and label in p), self.distractors)
            else:
                pool = self.distractors
            other = rng.choice(pool)
            if other == label:
                continue
            if avoid_hint and hint_matches(avoid_hint, other, resolve_hint):
                continue
            return other
        return "person" if label != "person" else "chair"

    # ---- wording ----------------------------------------------------------------------
    def lexicon_form(self, task: Task, rng: random.Random, used: list[str], two: bool = False) -> VerbForm | None:
        """Now and then an everyday word for the verb class instead of the narration's verb
        ("unplug", "shut it down", "get rid of it"); two-object requests take plain or
        phrasal words only (a clause template has no slot for the second object)."""
        thing = task.things[0]
        entries = [e for e in self.lexicon.get(task.verb, ()) if e.fits(thing.category)
                   and (not two or (e.form.template is None and e.form.preposition is None))]
        if not entries or rng.random() >= self.shares["verb_lexicon_two" if two else "verb_lexicon"]:
            return None
        used.append("verb_lexicon")
        return rng.choice(entries).form

    def one_form(self, task: Task, rng: random.Random, used: list[str]) -> VerbForm:
        """A surface verb usable with one object (no dangling "into")."""
        lexical = self.lexicon_form(task, rng, used)
        if lexical is not None:
            return lexical
        forms = [f for f in task.forms if f.preposition is None]
        if not forms:
            forms = [VerbForm(task.verb, ())] if "-" not in task.verb else [VerbForm.parse(task.verb)]
        if forms[0] is task.forms[0] and rng.random() < 0.5:
            return forms[0]
        return rng.choice(forms)

    def two_form(self, task: Task, rng: random.Random, used: list[str]) -> tuple[VerbForm, str]:
        lexical = self.lexicon_form(task, rng, used, two=True)
        if lexical is not None:
            return lexical, task.preposition
        form = task.forms[0] if rng.random() < 0.5 else rng.choice(task.forms)
        return form, form.preposition or task.preposition

    def instrument_task(self, rng: random.Random) -> Task | None:
        """A one-object task with the tool it is done with as the second object."""
        base = rng.choice(self.instrument_tasks)
        tool = rng.choice(self.instruments[base.verb])
        if tool == base.things[0].phrase:
            return None
        thing = Thing(tool, self.lang["instrument_kinds"][tool], resolve_hint(tool))
        return Task(base.verb, base.forms, (base.things[0], thing), "with", base.narration)

    def adjunct(self, clause: str, verb: str, rng: random.Random, used: list[str], any_only: bool = False) -> str:
        """A manner, result, purpose or time phrase after the clause; it is no argument
        ("cut this into small pieces" is still `cut #`)."""
        if rng.random() >= self.shares["adjunct"]:
            return clause
        pools = [(0.3, self.adjuncts["any"])]
        if not any_only:
            if verb in self.adjuncts["by_verb"]:
                pools.append((0.5, self.adjuncts["by_verb"][verb]))
            if verb in self.adjuncts["purpose_verbs"]:
                pools.append((0.25, self.adjuncts["purpose"]))
        used.append("adjunct")
        return f"{clause} {rng.choice(_weighted(rng, pools))}"

    def reason(self, text: str, verb: str, question: bool, rng: random.Random, used: list[str]) -> str:
        """A reason said before or after the request ("I'm cold. Could you close that?",
        "close it, I'm cold"); or, rarely, a time adjunct before it ("after that, ...")."""
        r = rng.random()
        if r < self.shares["front_adjunct"]:
            used.append("adjunct")
            return f"{rng.choice(self.adjuncts['front'])}, {text}"
        if r >= self.shares["front_adjunct"] + self.shares["reason"]:
            return text
        own = self.reasons.get(verb, [])
        reason = rng.choice(own if own and rng.random() < 0.75 else self.reasons["any"])
        joins = self.lang["reason_joins"]
        join = rng.choice(joins["before"] if question or rng.random() < 0.7 else joins["after"])
        if join.startswith("{r}. "):
            text = text[0].upper() + text[1:]
        used.append("reason")
        return join.format(r=reason, q=text)

    def carry_clause(self, x: str, rng: random.Random) -> str:
        clauses = self.lang["carry_clauses"]
        if x in PRONOUNS or x.startswith(("what ", "the one", "the thing i")):
            clauses = [c for c in clauses if "me {x}" not in c]
        if x.endswith(("here", "there")):  # "bring this here here"
            clauses = [c for c in clauses if "here" not in c and "over" not in c]
        return rng.choice(clauses).format(x=x)

    def wrap(self, clause: str, rng: random.Random, np: str | None, kind: str | None,
             verb: str, used: list[str]) -> tuple[str, str, bool]:
        """Put a clause into a request frame, maybe with a reason; returns (utterance, frame
        id, is_question)."""
        if np is not None and rng.random() < 0.2:
            frame = rng.choice(self.np_frames)
            text = frame.template.format(np=np)
        else:
            frames = self.frames
            if np is not None:  # "give me X for me": a delivery already says who gets it
                frames = self.carry_frames
            frame = frames[0] if rng.random() < 0.22 else rng.choice(frames)
            text = frame.template.format(c=clause)
        frame_id = frame.id
        if np is not None and kind and rng.random() < 0.25:
            prefix = rng.choice(self.lang["need_prefixes"][kind] + self.lang["need_prefixes"]["any"][:1])
            text = f"{prefix}, {text}"
            frame_id = f"need+{frame_id}"
        else:
            text = self.reason(text, verb, frame.question, rng, used)
        return text, frame_id, frame.question

    def style(self, text: str, question: bool, rng: random.Random) -> str:
        """Fillers, casing and punctuation as people type or speech recognition writes."""
        if rng.random() < 0.07:
            filler = rng.choice(self.lang["fillers_pre"])
            if not text.lower().startswith(filler.strip(" ,").lower()):  # no "okay, okay, now"
                text = filler + text
        if rng.random() < 0.05:
            filler = rng.choice(self.lang["fillers_post"])
            if not text.endswith(filler.strip(" ,")):  # no "now now"
                text = text + filler
        r = rng.random()
        if r < 0.3:  # ASR-like
            return text.lower().replace(",", "")
        end = "?" if question and rng.random() < 0.8 else rng.choice([".", ".", "!", ""])
        if r < 0.75:
            text = text[0].upper() + text[1:]
        elif r < 0.8:
            text = text.replace(" i ", " I ")
        return text + end

    def format_source(self, pointing: bool, labels: list[str], utterance: str, rng: random.Random) -> str:
        flag = "yes" if pointing else "no"
        r = rng.random()
        if not labels:
            middle = " , " if r < 0.1 else "  "
            return f"{flag} |{middle}| {utterance}"
        joined = ", ".join(labels)
        if r < 0.04:
            return f"{flag} | {joined}, | {utterance}"
        if r < 0.07:
            return f"{flag} |{joined}| {utterance}"
        if r < 0.09:
            return f"{flag}|{','.join(labels)}|{utterance}"
        if r < 0.10:
            return f"{flag} |  {joined} |  {utterance}"
        return f"{flag} | {joined} | {utterance}"

    # ---- candidates for an outcome ----------------------------------------------------
    def candidates(self, outcome: str, label: str, hint: str | None, rng: random.Random) -> list[str] | None:
        d = lambda: self.distractor(label, rng, hint)  # noqa: E731
        if outcome == "api_hint":
            labels = [label] + [d() for _ in range(_weighted(rng, [(0.35, 0), (0.35, 1), (0.2, 2), (0.1, 3)]))]
        elif outcome == "api_generic":
            labels = [label]
        elif outcome in ("cannot_see_hint", "cannot_see_anything"):
            return []
        elif outcome == "cannot_see_hint_but_one":
            return [d()]
        elif outcome == "only_see_list":
            labels = [d() for _ in range(rng.choice([2, 2, 3, 3, 4]))]
            if rng.random() < 0.3:
                labels.append(rng.choice(labels))
        elif outcome == "multiple_hint":
            labels = [label] * rng.choice([2, 2, 2, 3]) + [d() for _ in range(rng.choice([0, 0, 1, 2]))]
        elif outcome == "which_one_class":
            return [label] * rng.choice([2, 2, 2, 3, 4])
        elif outcome == "point_or_describe":
            labels = [label] + [d() for _ in range(rng.choice([1, 1, 2, 3]))]
        else:
            raise ValueError(outcome)
        rng.shuffle(labels)
        return labels

    def pointed_reference(self, thing: Thing, verb: str, outcome: str, rng: random.Random,
                          determiner: Callable[[], str], second: bool = False):
        """How the user refers to the pointed object, the same for every kind of request:
        a hint with a determiner ("that cup", `#cup`) or a generic reference ("this", `#`).
        Returns (noun phrase, meaning argument, hint or None, outcome, COCO label); "api"
        becomes "api_hint" or "api_generic"."""
        label = self.coco_for(thing, verb, rng, second=second)
        if outcome == "api":
            outcome = "api_hint" if rng.random() < 0.55 else "api_generic"
        if outcome == "api_hint" or outcome in HINT_RESPONSES:
            hint = self.hint_for(thing, label, rng, allow_unmapped=outcome != "api_hint")
            return f"{determiner()} {hint}", "#" + hint, hint, outcome, label
        return self.generic_reference(label, rng), "#", None, outcome, label

    # ---- samples ----------------------------------------------------------------------
    def noise(self, utterance: str, meaning: str, hint: str | None, rng: random.Random, used: list[str]) -> str:
        """Typing slips and random capitals on a small share of samples; the words of the
        arguments (and the hint) are kept as they are."""
        if rng.random() < self.shares["typo"]:
            args = [a.lstrip("#") for a in parse_meaning(meaning).args] + [hint or ""]
            slipped = typo(utterance, {w for a in args for w in a.lower().split()}, rng)
            if slipped is not None:
                utterance = slipped
                used.append("typo")
        if rng.random() < self.shares["casing"]:
            utterance = random_capitals(utterance, rng)
            used.append("casing")
        return utterance

    def _finish(self, pointing, labels, utterance, question, meaning, task, frame, form, slot, hint,
                rng, used: list[str]) -> Sample | None:
        try:
            parse_meaning(meaning)
        except ValueError:
            return None
        utterance = self.style(utterance, question, rng)
        if _SAID_ONCE.search(utterance.lower()):
            return None  # "can you open it right now now", "now put it back now"
        utterance = self.noise(utterance, meaning, hint, rng, used)
        source = self.format_source(pointing, labels, utterance, rng)
        decision = decide(pointing, labels, meaning, resolve_hint)
        if decision.response_key:
            category = "clarification"
        else:
            n_args = len(parse_meaning(decision.text).args)
            category = f"api_{'one' if n_args == 1 else 'two'}_{'point' if '#' in decision.text else 'nopoint'}"
        return Sample(
            source=source, meaning=meaning, target=decision.text, category=category,
            template=decision.response_key, narration=task.narration.text,
            narration_line=task.narration.line, verb=meaning.split(" ")[0],
            nouns=list(task.narration.nouns), frame=frame,
            surface_verb=form.name if form else "", pointed_slot=slot,
            hint=hint, labels=labels, capabilities=[c for c in CAPABILITIES if c in used],
        )

    def one_entity(self, pointing: bool, outcome: str, rng: random.Random) -> Sample | None:
        """One-object requests; `outcome` is "api" (p=no), "api_hint"/"api_generic" or a
        response key (p=yes)."""
        task = self.pick_one(rng)
        carry = rng.random() < (0.3 if pointing else 0.18)
        if carry:
            task = Task("carry", self.carry_forms, (rng.choice(self.corpus.carryable),), None, task.narration)
        thing = task.things[0]
        if not pointing:
            phrase = thing.phrase
            if rng.random() < 0.3 and thing.category not in FIXED_CATEGORIES:
                phrase = self.coco_for(thing, task.verb, rng)
            np = self.plain_np(phrase, rng, allow_deictic=True)
            arg, hint, slot = phrase, None, None
            labels = [] if rng.random() < 0.45 else [rng.choice(self.distractors) for _ in range(rng.choice([1, 1, 2, 3]))]
            kind = "food" if thing.category in ("fruits and nuts", "prepared food", "baked goods and grains") else (
                "drink" if thing.category == "drinks" else None)
        else:
            np, arg, hint, outcome, label = self.pointed_reference(
                thing, task.verb, outcome, rng,
                lambda: "the" if rng.random() < 0.25 else rng.choice(self.lang["deictic_determiners"]))
            labels = self.candidates(outcome, label, hint, rng)
            slot = 0
            kind = "drink" if label in DRINK_LABELS else ("food" if label in FOOD_LABELS else None)
        used: list[str] = []
        if task.verb == "carry":
            form = self.carry_forms[0]
            clause = self.adjunct(self.carry_clause(np, rng), "carry", rng, used, any_only=True)
            text, frame, question = self.wrap(clause, rng, np, kind, "carry", used)
        else:
            form = self.one_form(task, rng, used)
            clause = self.adjunct(one_entity_clause(form, np, rng, task.verb), task.verb, rng, used)
            text, frame, question = self.wrap(clause, rng, None, None, task.verb, used)
            delivery = form in (VerbForm("get", ()), VerbForm("grab", ())) and "for me" in text
            if task.verb == "take" and delivery:  # "get the cup for me" is "get me the cup"
                task = Task("carry", task.forms, task.things, None, task.narration)
        meaning = f"{task.verb} {arg}"
        return self._finish(pointing, labels, text, question, meaning, task, frame, form, slot, hint, rng, used)

    def destination(self, pointing: bool, outcome: str, rng: random.Random) -> Sample | None:
        """"bring this to the kitchen", "take the book to grandma": the destination is a room
        or a person the camera does not see, so only the first object can be the pointed one."""
        lang = self.lang
        if rng.random() < 0.3:
            person = rng.choice(lang["destination_people"])
            dets = ["", "my"] if person in lang["bare_people"] else (
                ["my", "the"] if person in lang["the_people"] else ["my"])
            place_np, place_arg, verb = f"{rng.choice(dets)} {person}".strip(), person, "carry"
            clauses = [c for c in lang["destination_clauses"]["carry"] if " into " not in c]
        else:
            room = rng.choice(lang["destination_rooms"])
            place_np, place_arg = f"{rng.choice(['the', 'the', 'the', 'my'])} {room}", room
            verb = "carry" if rng.random() < 0.7 else rng.choice(["put", "move"])
            clauses = lang["destination_clauses"][verb]
        thing = rng.choice(self.corpus.carryable)
        narration = rng.choice(self.corpus.one).narration
        task = Task(verb, (VerbForm.parse(verb if verb != "carry" else "bring"),), (thing,), "to", narration)
        slot = hint = None
        if pointing:
            slot = 0
            np, arg, hint, outcome, label = self.pointed_reference(
                thing, verb, outcome, rng, lambda: rng.choice(["this", "that", "this", "that", "the"]))
            labels = self.candidates(outcome, label, hint, rng)
        else:
            np = self.plain_np(thing.phrase, rng, allow_deictic=False)
            arg = thing.phrase
            labels = [] if rng.random() < 0.5 else [rng.choice(self.distractors) for _ in range(rng.choice([1, 2, 3]))]
        used: list[str] = []
        clause = self.adjunct(rng.choice(clauses).format(x=np, y=place_np), verb, rng, used, any_only=True)
        text, frame, question = self.wrap(clause, rng, None, None, verb, used)
        meaning = f"{verb} {arg}, {place_arg}"
        return self._finish(pointing, labels, text, question, meaning, task, frame, task.forms[0], slot, hint, rng,
                            used)

    def two_entity(self, pointing: bool, outcome: str, rng: random.Random) -> Sample | None:
        """Two-object requests; the pointed object may be either one."""
        if rng.random() < 0.25:
            return self.destination(pointing, outcome, rng)
        if rng.random() < 0.2 and self.corpus.places:
            narr = rng.choice(self.corpus.one).narration
            task = Task("carry", (VerbForm.parse("bring"),), (rng.choice(self.corpus.carryable),
                        rng.choice(self.corpus.places)), "to", narr)
            if task.things[0].phrase == task.things[1].phrase:
                return None
        elif self.instrument_tasks and rng.random() < self.shares["instrument_task"]:
            task = self.instrument_task(rng)
            if task is None:
                return None
        else:
            task = self.pick_two(rng)
        slot = None
        hint = None
        used: list[str] = []
        nps, args, labels = [], [], []
        partitive = task.things[0].category in self.mass_categories and rng.random() < self.shares["partitive"]
        if pointing:
            slot = 0 if rng.random() < 0.6 else 1
            thing = task.things[slot]
            # Both objects with "the": the pointed one is the first (the thing moved).
            pointed_np, pointed_arg, hint, outcome, label = self.pointed_reference(
                thing, task.verb, outcome, rng,
                lambda: "the" if slot == 0 and rng.random() < 0.25 else rng.choice(["this", "that", "this", "that", "this here"]),
                second=slot == 1)
            if hint is None and slot == 1 and pointed_np in ("it", "this", "that") and rng.random() < 0.5:
                pointed_np = rng.choice(["this one", "that one", "that thing", "this thing"])
            labels = self.candidates(outcome, label, hint, rng)
            other = task.things[1 - slot]
            if outcome == "api_hint" and other.coco and rng.random() < 0.3 and not hint_matches(hint, other.coco, resolve_hint):
                labels.insert(rng.randrange(len(labels) + 1), other.coco)
            for i, t in enumerate(task.things):
                if i == slot:
                    nps.append(pointed_np)
                    args.append(pointed_arg)
                else:
                    det = rng.choice(["the", "the", "the", "", "my", "a"])
                    if det == "a":
                        det = indefinite_article(t.phrase)
                    if i == 0 and partitive:  # "pour some milk into it"
                        det = "some"
                        used.append("partitive")
                    nps.append(f"{det} {t.phrase}".strip())
                    args.append(t.phrase)
        else:
            for i, t in enumerate(task.things):
                if i == 0 and partitive:
                    nps.append(f"some {t.phrase}")
                    used.append("partitive")
                else:
                    nps.append(self.plain_np(t.phrase, rng, allow_deictic=False))
                args.append(t.phrase)
            labels = [] if rng.random() < 0.5 else [rng.choice(self.distractors) for _ in range(rng.choice([1, 2, 3]))]
        if task.verb == "carry":
            form = task.forms[0]
            clause = rng.choice(self.lang["carry_two_clauses"]).format(x=nps[0], y=nps[1])
        else:
            form, prep = self.two_form(task, rng, used)
            if task.preposition == "with":
                prep = "with"  # an instrument: "cut the paper with the scissors"
            if task.verb == "put" and prep in ("on", "onto") and rng.random() < 0.15:
                prep = rng.choice(self.lang["put_alternatives"])  # "put the remote next to the tv"
            if prep == "with" and task.things[1].category in self.instrument_categories \
                    and rng.random() < self.shares["instrument_frame"]:
                # the instrument said first: "use that to wipe the pan" is `wash pan, #`
                frames = self.lang["instrument_frames"]
                if task.verb == "take":  # not "take the tongs and take the sausage"
                    frames = [f for f in frames if not f.startswith(("take ", "grab "))]
                clause = rng.choice(frames).format(y=nps[1], c=one_entity_clause(form, nps[0], rng, task.verb))
                used.append("instrument_frame")
            else:
                clause = two_entity_clause(form, nps[0], prep, nps[1], rng)
        clause = self.adjunct(clause, task.verb, rng, used, any_only=True)
        text, frame, question = self.wrap(clause, rng, None, None, task.verb, used)
        meaning = f"{task.verb} {args[0]}, {args[1]}"
        return self._finish(pointing, labels, text, question, meaning, task, frame, form, slot, hint, rng, used)
