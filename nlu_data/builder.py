"""Build one NLU sample: pick a task from a narration, word it as a request, pick the
pointing candidates for the wanted outcome, and let `decide` write the target.

The wanted outcome (category, and for clarifications the response) steers the choices;
`decide` is still the only judge of the target, and a sample whose outcome differs from
the wanted one is thrown away by the caller. The parts live beside this module: the tasks
in `corpus`, how objects are named in `references`, the request's words in `wording`, the
last touches in `surface`; every probability they draw with is a knob in language.yaml.
"""
from __future__ import annotations

import random
import re
from typing import TYPE_CHECKING, Any

from dialog_agent.decision import decide, hint_matches
from dialog_agent.labels import indefinite_article
from dialog_agent.nlu.casing import as_written
from dialog_agent.nlu_io import ApiCall, parse_meaning
from nlu_data.corpus import Corpus, TaskPicker
from nlu_data.draws import some_labels
from nlu_data.language import language
from nlu_data.phrases import VerbForm, one_entity_clause, two_entity_clause
from nlu_data.records import CAPABILITIES, Draft, Objects, Sample, Task, Thing
from nlu_data.references import References
from nlu_data.surface import Surface
from nlu_data.wording import Wording

if TYPE_CHECKING:
    from dialog_agent.domains import Domain

# Words a request says once: an adjunct or reason that repeats them is not used.
_SAID_ONCE = re.compile(r"\b(now|please|again|quickly)\b.*\b\1\b")
# Capabilities that add words naming things that are no argument: every argument must then
# be said once, so that the words tell which thing is meant.
_EXTRA_NOUNS = frozenset({"background", "vocative", "benefactive", "located_person"})
_CONTAINER_PREPOSITIONS = frozenset({"in", "into", "inside"})
_HERE = "{here}"  # a pointed container said as a place: "pour some milk in here"
_PART_CATEGORY = "object part"
_WORD = re.compile(r"[a-z0-9']+")


def written_meaning(meaning: str, utterance: str, verbs: frozenset[str] | None = None) -> str:
    """The meaning with each argument as the utterance writes it (a name keeps its capitals,
    `casing.as_written`): what the runtime copies from the text, the generator writes."""
    call = parse_meaning(meaning, verbs)
    args = tuple(("#" if a.startswith("#") else "") + as_written(a.lstrip("#").lower(), utterance)
                 for a in call.args)
    return ApiCall(call.verb, args).format()


def said_once(meaning: str, utterance: str, verbs: frozenset[str] | None = None) -> bool:
    """Is every argument said exactly once in the utterance (as whole words)?"""
    said = _WORD.findall(utterance.lower())
    for arg in parse_meaning(meaning, verbs).args:
        want = _WORD.findall(arg.lstrip("#").lower())
        if want and sum(said[i:i + len(want)] == want for i in range(len(said) - len(want) + 1)) != 1:
            return False
    return True


class Builder:
    """Turns (corpus, wanted outcome, rng) into a Sample or None."""

    def __init__(self, corpus: Corpus, verb_balance: float = 1.0, knob_set: dict[str, Any] | None = None) -> None:
        """`knob_set` replaces language.yaml's `knobs:` (a test-set slice forces a class).
        The domain is the corpus's."""
        self.corpus = corpus
        self.domain: "Domain" = corpus.domain
        self.verbs = self.domain.verbs
        self.resolve = self.domain.lexicon.resolve_hint
        self.pick_one = TaskPicker(corpus.one, verb_balance)
        self.pick_two = TaskPicker(corpus.two, verb_balance)
        lang = language(self.domain)
        self.lang = lang
        knob_set = knob_set if knob_set is not None else lang["knobs"]
        self.refs = References(knob_set, self.domain)
        self.wording = Wording(knob_set, tuple(corpus.one), tuple(corpus.carryable), self.domain)
        self.surface = Surface(knob_set, self.domain)
        self.fixed = frozenset(lang["place_categories"])
        self.has_carry = "carry" in self.verbs
        self.can_deliver = self.has_carry and bool(lang["destination_rooms"])
        self.room_verbs = [verb for verb in lang["room_verbs"] if verb in self.verbs]
        self.drink_labels, self.food_labels = frozenset(lang["drink_labels"]), frozenset(lang["food_labels"])
        self.drink_categories = frozenset(lang["drink_categories"])
        self.food_categories = frozenset(lang["food_categories"])
        self.shares = knob_set["capabilities"]
        self.one_knobs = knob_set["one_entity"]
        self.destination_knobs = knob_set["destination"]
        self.two_knobs = knob_set["two_entity"]
        self.carry_forms = (VerbForm.parse("bring"),)
        self.instrument_categories = frozenset(lang["instrument_categories"])
        self.mass_categories = frozenset(lang["mass_categories"])
        self.instruments = lang["instruments"]
        self.instrument_tasks = [t for t in corpus.one if t.verb in self.instruments]

    def instrument_task(self, rng: random.Random) -> Task | None:
        """A one-object task with the tool it is done with as the second object."""
        base = rng.choice(self.instrument_tasks)
        tool = rng.choice(self.instruments[base.verb])
        if tool == base.things[0].phrase:
            return None
        thing = Thing(tool, self.lang["instrument_kinds"][tool], self.resolve(tool))
        return Task(base.verb, base.forms, (base.things[0], thing), "with", base.narration)

    def finish(self, draft: Draft, rng: random.Random) -> Sample | None:
        """Style the draft, add noise, write the source and let `decide` give the target."""
        try:
            parse_meaning(draft.meaning, self.verbs)
        except ValueError:
            return None
        utterance = self.surface.style(draft.utterance, draft.question, rng)
        if _SAID_ONCE.search(utterance.lower()):
            return None  # "can you open it right now now", "now put it back now"
        utterance, meaning = self.surface.noise(utterance, draft.meaning, draft.hint, rng, draft.used)
        meaning = written_meaning(meaning, utterance, self.verbs)
        if _EXTRA_NOUNS.intersection(draft.used) and not said_once(meaning, utterance, self.verbs):
            return None
        source = self.surface.source(draft.pointing, draft.labels, utterance, rng)
        decision = decide(draft.pointing, draft.labels, meaning, self.resolve, domain=self.domain)
        if decision.response_key:
            category = "clarification"
        else:
            n_args = len(parse_meaning(decision.text, self.verbs).args)
            category = f"api_{'one' if n_args == 1 else 'two'}_{'point' if '#' in decision.text else 'nopoint'}"
        task = draft.task
        return Sample(
            source=source, meaning=meaning, target=decision.text, category=category,
            template=decision.response_key, narration=task.narration.text,
            narration_line=task.narration.line, verb=meaning.split(" ")[0],
            nouns=list(task.narration.nouns), frame=draft.frame,
            surface_verb=draft.form.name if draft.form else "", pointed_slot=draft.slot,
            hint=draft.hint, labels=draft.labels, capabilities=[c for c in CAPABILITIES if c in draft.used],
        )

    # ---- one object -------------------------------------------------------------------
    def one_entity(self, pointing: bool, outcome: str, rng: random.Random) -> Sample | None:
        """One-object requests; `outcome` is "api" (p=no), "api_hint"/"api_generic" or a
        response key (p=yes)."""
        k = self.one_knobs
        task = self.pick_one(rng)
        carry = self.has_carry and rng.random() < (k["carry_pointing"] if pointing else k["carry_unpointed"])
        if carry:
            task = Task("carry", self.carry_forms, (rng.choice(self.corpus.carryable),), None, task.narration)
        thing = task.things[0]
        if not pointing:
            phrase = thing.phrase
            if rng.random() < k["label_as_noun"] and thing.category not in self.fixed:
                phrase = self.refs.coco_for(thing, task.verb, rng)
            np = self.refs.plain_np(phrase, rng, allow_deictic=True)
            arg, hint, slot = phrase, None, None
            labels = some_labels(rng, self.refs.distractors, k["no_labels"], k["distractor_counts"])
            kind = "food" if thing.category in self.food_categories else (
                "drink" if thing.category in self.drink_categories else None)
        else:
            ref = self.refs.pointed(
                thing, task.verb, outcome, rng,
                lambda: "the" if rng.random() < k["the_determiner"] else rng.choice(self.lang["deictic_determiners"]))
            np, arg, hint = ref.np, ref.arg, ref.hint
            labels = self.refs.candidates(ref.outcome, ref.label, hint, rng)
            slot = 0
            kind = "drink" if ref.label in self.drink_labels else ("food" if ref.label in self.food_labels else None)
        used: list[str] = []
        if task.verb == "carry":
            form = self.carry_forms[0]
            clause = self.wording.adjunct(self.wording.carry_clause(np, rng), "carry", rng, used, any_only=True)
            text, frame, question = self.wording.wrap(clause, rng, np, kind, "carry", used)
        else:
            form = self.wording.one_form(task, rng, used)
            clause = self.wording.adjunct(one_entity_clause(form, np, rng, task.verb), task.verb, rng, used)
            text, frame, question = self.wording.wrap(clause, rng, None, None, task.verb, used)
            delivery = form in (VerbForm("get", ()), VerbForm("grab", ())) and "for me" in text
            if task.verb == "take" and delivery and self.has_carry:  # "get the cup for me" is "get me the cup"
                task = Task("carry", task.forms, task.things, None, task.narration)
        return self.finish(Draft(pointing=pointing, labels=labels, utterance=text, question=question,
                                 meaning=f"{task.verb} {arg}", task=task, frame=frame, form=form,
                                 slot=slot, hint=hint, used=used), rng)

    # ---- two objects ------------------------------------------------------------------
    def destination(self, pointing: bool, outcome: str, rng: random.Random) -> Sample | None:
        """"bring this to the kitchen", "take the book to grandma": the destination is a room
        or a person the camera does not see, so only the first object can be the pointed one."""
        lang, k = self.lang, self.destination_knobs
        used: list[str] = []
        if rng.random() < k["person"]:
            place_np, place_arg = self.person(rng, used)
            verb = "carry"
            clauses = [c for c in lang["destination_clauses"]["carry"] if " into " not in c]
        else:
            room = rng.choice(lang["destination_rooms"])
            place_np, place_arg = f"{rng.choice(lang['room_determiners'])} {room}", room
            verb = "carry" if not self.room_verbs or rng.random() < k["carry_to_room"] else rng.choice(self.room_verbs)
            clauses = lang["destination_clauses"][verb]
        thing = rng.choice(self.corpus.carryable)
        narration = rng.choice(self.corpus.one).narration
        task = Task(verb, (VerbForm.parse(verb if verb != "carry" else "bring"),), (thing,), "to", narration)
        slot = hint = None
        if pointing:
            slot = 0
            ref = self.refs.pointed(thing, verb, outcome, rng, lambda: rng.choice(lang["destination_determiners"]))
            np, arg, hint = ref.np, ref.arg, ref.hint
            labels = self.refs.candidates(ref.outcome, ref.label, hint, rng)
        else:
            np = self.refs.plain_np(thing.phrase, rng, allow_deictic=False)
            arg = thing.phrase
            labels = some_labels(rng, self.refs.distractors, k["no_labels"], k["distractor_counts"])
        clause = self.wording.adjunct(rng.choice(clauses).format(x=np, y=place_np), verb, rng, used, any_only=True)
        text, frame, question = self.wording.wrap(clause, rng, None, None, verb, used)
        return self.finish(Draft(pointing=pointing, labels=labels, utterance=text, question=question,
                                 meaning=f"{verb} {arg}, {place_arg}", task=task, frame=frame,
                                 form=task.forms[0], slot=slot, hint=hint, used=used), rng)

    def person(self, rng: random.Random, used: list[str]) -> tuple[str, str]:
        """A person a thing goes to, and the argument naming them: "my sister" (`sister`),
        "Maria" (`Maria`), maybe with where they are ("my sister in the kitchen")."""
        lang, k = self.lang, self.destination_knobs
        if rng.random() < k["name"]:
            person = rng.choice(lang["person_names"])
            said = person
            used.append("name")
        else:
            person = rng.choice(lang["destination_people"])
            dets = ["", "my"] if person in lang["bare_people"] else (
                ["my", "the"] if person in lang["the_people"] else ["my"])
            said = f"{rng.choice(dets)} {person}".strip()
        if rng.random() < k["person_location"]:
            where = rng.choice(lang["person_locations"]).format(r=rng.choice(lang["destination_rooms"]))
            said = f"{said} {where}"
            used.append("located_person")
        return said, person

    def part_task(self, rng: random.Random) -> Task:
        """A part of an object as the first object, the object it is on as the second:
        "press the power button on this" is `press power button, #`."""
        parts = self.lang["object_parts"]
        verb = rng.choice(list(parts))
        part = Thing(rng.choice(parts[verb]), _PART_CATEGORY, None)
        holder = rng.choice(self.lang["object_part_holders"])
        narration = rng.choice(self.corpus.one).narration
        return Task(verb, (VerbForm.parse(verb),), (part, Thing(holder, "appliances", holder)),
                    rng.choice(self.lang["object_part_joins"]), narration)

    def two_task(self, rng: random.Random, used: list[str]) -> Task | None:
        """The task of a two-object request that is no delivery to a room or person: a part
        of an object, a carryable thing to a place, a task done with a tool, or a
        narration's two objects."""
        if self.lang["object_parts"] and rng.random() < self.two_knobs["object_part"]:
            used.append("object_part")
            return self.part_task(rng)
        if self.has_carry and rng.random() < self.two_knobs["to_place"] and self.corpus.places:
            narr = rng.choice(self.corpus.one).narration
            task = Task("carry", (VerbForm.parse("bring"),), (rng.choice(self.corpus.carryable),
                        rng.choice(self.corpus.places)), "to", narr)
            return None if task.things[0].phrase == task.things[1].phrase else task
        if self.instrument_tasks and rng.random() < self.shares["instrument_task"]:
            return self.instrument_task(rng)
        return self.pick_two(rng) if self.corpus.two else None

    def two_entity(self, pointing: bool, outcome: str, rng: random.Random) -> Sample | None:
        """Two-object requests; the pointed object may be either one."""
        if self.can_deliver and rng.random() < self.two_knobs["destination"]:
            return self.destination(pointing, outcome, rng)
        used: list[str] = []
        task = self.two_task(rng, used)
        if task is None:
            return None
        partitive = task.things[0].category in self.mass_categories and rng.random() < self.shares["partitive"]
        if pointing:
            objects = self.two_pointed(task, outcome, partitive, rng, used)
        else:
            objects = self.two_unpointed(task, partitive, rng, used)
        form, clause = self.two_clause(task, objects.nps, rng, used)
        clause = self.wording.adjunct(clause, task.verb, rng, used, any_only=True)
        text, frame, question = self.wording.wrap(clause, rng, None, None, task.verb, used)
        if task.verb == "take" and "for me" in text:
            return None  # "get X ... for me" is a delivery, which has one object
        meaning = f"{task.verb} {objects.args[0]}, {objects.args[1]}"
        return self.finish(Draft(pointing=pointing, labels=objects.labels, utterance=text, question=question,
                                 meaning=meaning, task=task, frame=frame, form=form,
                                 slot=objects.slot, hint=objects.hint, used=used), rng)

    def two_pointed(self, task: Task, outcome: str, partitive: bool, rng: random.Random,
                    used: list[str]) -> Objects:
        """The objects of a two-object request with pointing, and the candidates."""
        k = self.two_knobs
        is_part = task.things[0].category == _PART_CATEGORY  # the part is on the pointed object
        slot = 1 if is_part or rng.random() >= k["first_pointed"] else 0
        # Both objects with "the": the pointed one is the first (the thing moved).
        ref = self.refs.pointed(
            task.things[slot], task.verb, outcome, rng,
            lambda: "the" if slot == 0 and rng.random() < k["the_determiner"]
            else rng.choice(self.lang["two_object_determiners"]),
            second=slot == 1)
        pointed_np, hint = ref.np, ref.hint
        if hint is None and slot == 1 and task.preposition in _CONTAINER_PREPOSITIONS \
                and rng.random() < k["container_here"]:
            pointed_np = _HERE
            used.append("container_here")
        elif hint is None and slot == 1 and pointed_np in ("it", "this", "that") and rng.random() < k["bare_deictic_one"]:
            pointed_np = rng.choice(self.lang["second_object_deictics"])
        labels = self.refs.candidates(ref.outcome, ref.label, hint, rng)
        other = task.things[1 - slot]
        if ref.outcome == "api_hint" and other.coco and rng.random() < k["other_label"] \
                and not hint_matches(hint, other.coco, self.resolve):
            labels.insert(rng.randrange(len(labels) + 1), other.coco)
        nps, args = [], []
        for i, t in enumerate(task.things):
            if i == slot:
                nps.append(pointed_np)
                args.append(ref.arg)
                continue
            det = rng.choice(self.lang["other_object_determiners"])
            if det == "a":
                det = indefinite_article(t.phrase)
            if i == 0 and partitive:  # "pour some milk into it"
                det = "some"
                used.append("partitive")
            nps.append(f"{det} {t.phrase}".strip())
            args.append(t.phrase)
        return Objects(nps, args, labels, slot, hint)

    def two_unpointed(self, task: Task, partitive: bool, rng: random.Random, used: list[str]) -> Objects:
        """The objects of a two-object request without pointing, and the candidates."""
        k = self.two_knobs
        nps = []
        for i, t in enumerate(task.things):
            if i == 0 and partitive:
                nps.append(f"some {t.phrase}")
                used.append("partitive")
            else:
                nps.append(self.refs.plain_np(t.phrase, rng, allow_deictic=False))
        labels = some_labels(rng, self.refs.distractors, k["no_labels"], k["distractor_counts"])
        return Objects(nps, [t.phrase for t in task.things], labels, None, None)

    def two_clause(self, task: Task, nps: list[str], rng: random.Random, used: list[str]) -> tuple[VerbForm, str]:
        """The verb and clause of a two-object request: a delivery, an instrument said first
        ("use that to wipe the pan"), or verb, object, preposition, object."""
        if task.verb == "carry":
            return task.forms[0], rng.choice(self.lang["carry_two_clauses"]).format(x=nps[0], y=nps[1])
        form, prep = self.wording.two_form(task, rng, used)
        if nps[1] == _HERE:
            return form, f"{one_entity_clause(form, nps[0], rng, task.verb)} {rng.choice(self.lang['container_deictics'])}"
        if task.preposition == "with":
            prep = "with"  # an instrument: "cut the paper with the scissors"
        if task.verb == "put" and prep in ("on", "onto") and rng.random() < self.two_knobs["put_alternative"]:
            prep = rng.choice(self.lang["put_alternatives"])  # "put the remote next to the tv"
        if prep == "with" and task.things[1].category in self.instrument_categories \
                and rng.random() < self.shares["instrument_frame"]:
            # the instrument said first: "use that to wipe the pan" is `wash pan, #`
            frames = self.lang["instrument_frames"]
            if task.verb == "take":  # not "take the tongs and take the sausage"
                frames = [f for f in frames if not f.startswith(("take ", "grab "))]
            used.append("instrument_frame")
            return form, rng.choice(frames).format(y=nps[1], c=one_entity_clause(form, nps[0], rng, task.verb))
        return form, two_entity_clause(form, nps[0], prep, nps[1], rng)
