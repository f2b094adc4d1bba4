"""How a task is worded: the surface verb, an adjunct after the clause, the request frame
around it and a reason before or after it. None of these adds an argument to the call."""
from __future__ import annotations

import random
import re
from typing import TYPE_CHECKING, Any

from nlu_data.draws import weighted
from nlu_data.language import carry_np_frames, clause_frames, language
from nlu_data.phrases import PRONOUNS, VerbForm, one_entity_clause, verb_lexicon
from nlu_data.records import Task, Thing

if TYPE_CHECKING:
    from dialog_agent.domains import Domain

_WORDS = re.compile(r"[a-z']+")
# A skill said as a question ("where is {x}" of a domain's find): the clause is the question.
_QUESTION_WORDS = frozenset({"where", "what", "which", "who", "whose", "how"})


class Wording:
    """Surface verbs, adjuncts, reasons and request frames, drawn from one rng. `tasks` and
    `things` (of the same corpus) fill the background sentences."""

    def __init__(self, knob_set: dict[str, Any] | None = None, tasks: tuple[Task, ...] = (),
                 things: tuple[Thing, ...] = (), domain: "Domain | None" = None) -> None:
        lang = language(domain)
        knob_set = knob_set if knob_set is not None else lang["knobs"]
        self.lang = lang
        self.knobs = knob_set["wording"]
        self.shares = knob_set["capabilities"]
        self.frames = clause_frames()
        self.np_frames = carry_np_frames()
        self.carry_frames = tuple(f for f in self.frames if "for me" not in f.template)
        self.lexicon = verb_lexicon(domain=domain)
        self.rare = verb_lexicon("rare_verbs", domain)
        self.adjuncts = lang["adjuncts"]
        self.reasons = lang["reasons"]
        self.tasks = tasks
        self.things = things

    def lexicon_form(self, task: Task, rng: random.Random, used: list[str], two: bool = False) -> VerbForm | None:
        """Now and then an everyday word for the verb class instead of the narration's verb
        ("unplug", "shut it down", "get rid of it"); two-object requests take plain or
        phrasal words only (a clause template has no slot for the second object)."""
        thing = task.things[0]
        if not two:  # a rarer word, or one outside the curated surface verbs ("grill", "label")
            rare = [e for e in self.rare.get(task.verb, ()) if e.fits(thing.category)]
            if rare and rng.random() < self.shares["rare_verb"]:
                used.append("rare_verb")
                return rng.choice(rare).form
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
        if forms[0] is task.forms[0] and rng.random() < self.knobs["narration_verb"]:
            return forms[0]
        return rng.choice(forms)

    def two_form(self, task: Task, rng: random.Random, used: list[str]) -> tuple[VerbForm, str]:
        """A surface verb for two objects and the preposition that joins them."""
        lexical = self.lexicon_form(task, rng, used, two=True)
        if lexical is not None:
            return lexical, task.preposition
        form = task.forms[0] if rng.random() < self.knobs["narration_verb"] else rng.choice(task.forms)
        return form, form.preposition or task.preposition

    def adjunct(self, clause: str, verb: str, rng: random.Random, used: list[str], any_only: bool = False) -> str:
        """A manner, result, purpose or time phrase after the clause; it is no argument
        ("cut this into small pieces" is still `cut #`); a one-object call may also say for
        whom it is done ("cut this for my son")."""
        if not any_only and rng.random() < self.shares["benefactive"]:
            clause = f"{clause} {self.benefactive(rng)}"
            used.append("benefactive")
        if rng.random() >= self.shares["adjunct"]:
            return clause
        weights = self.knobs["adjunct_pool_weights"]
        pools = [(weights["any"], self.adjuncts["any"])]
        if not any_only:
            if verb in self.adjuncts["by_verb"]:
                pools.append((weights["by_verb"], self.adjuncts["by_verb"][verb]))
            if verb in self.adjuncts["purpose_verbs"]:
                pools.append((weights["purpose"], self.adjuncts["purpose"]))
        used.append("adjunct")
        return f"{clause} {rng.choice(weighted(rng, pools))}"

    def benefactive(self, rng: random.Random) -> str:
        """"for my son", "for Maria": a person the request is done for, no argument."""
        template = rng.choice(self.lang["benefactives"])
        return template.format(p=rng.choice(self.lang["benefactive_people"]), n=rng.choice(self.lang["person_names"]))

    def background(self, text: str, question: bool, rng: random.Random, used: list[str]) -> str:
        """A sentence about where the object is, what the user is doing or how things are;
        the things it names are no argument ("I need that plate. It's next to the sink.")."""
        if rng.random() >= self.shares["background"]:
            return text
        kind = rng.choice(("location", "purpose", "scene"))
        template = rng.choice(self.lang["backgrounds"][kind])
        if "{place}" in template:
            sentence = template.format(place=rng.choice(self.lang["background_places"]))
        elif "{clause}" in template:
            clause = self.task_clause(rng)
            if clause is None:
                return text
            sentence = template.format(clause=clause)
        else:
            if not self.things:
                return text
            sentence = template.format(thing=rng.choice(self.things).phrase)
        said = set(_WORDS.findall(text.lower()))
        if said & {w for w in _WORDS.findall(sentence) if len(w) > 3 and w not in ("it's", "there")}:
            return text  # the background repeats a word of the request: which one is meant?
        joins = self.lang["background_joins"]
        before = kind != "location" and (question or rng.random() < self.knobs["background_before"])
        join = rng.choice(joins["before"] if before else joins["after"])
        if join.startswith("{b}. "):
            text = text[0].upper() + text[1:]
        used.append("background")
        return join.format(b=sentence, q=text)

    def task_clause(self, rng: random.Random) -> str | None:
        """"cut some string": another narration's task as the user's own plan."""
        if not self.tasks:
            return None
        task = rng.choice(self.tasks)
        forms = [f for f in task.forms if f.preposition is None and f.template is None]
        if not forms:
            return None
        det = rng.choice(self.lang["background_determiners"])
        return one_entity_clause(rng.choice(forms), f"{det} {task.things[0].phrase}", rng, task.verb)

    def vocative(self, text: str, rng: random.Random, used: list[str]) -> str:
        """Who the request is said to ("open it for me, my friend"): nobody's object."""
        if rng.random() >= self.shares["vocative"]:
            return text
        vocative = rng.choice(self.lang["vocatives"])
        if set(vocative.split()) & set(_WORDS.findall(text.lower())):
            return text  # "robot, ..., robot"
        used.append("vocative")
        return rng.choice(self.lang["vocative_joins"]).format(q=text, v=vocative)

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
        reason = rng.choice(own if own and rng.random() < self.knobs["own_reason"] else self.reasons["any"])
        joins = self.lang["reason_joins"]
        join = rng.choice(joins["before"] if question or rng.random() < self.knobs["reason_before"] else joins["after"])
        if join.startswith("{r}. "):
            text = text[0].upper() + text[1:]
        used.append("reason")
        return join.format(r=reason, q=text)

    def carry_clause(self, x: str, rng: random.Random) -> str:
        """A delivery of `x` to the user ("bring me x", "hand x over")."""
        clauses = self.lang["carry_clauses"]
        if x in PRONOUNS or x.startswith(("what ", "the one", "the thing i")):
            clauses = [c for c in clauses if "me {x}" not in c]
        if x.endswith(("here", "there")):  # "bring this here here"
            clauses = [c for c in clauses if "here" not in c and "over" not in c]
        return rng.choice(clauses).format(x=x)

    def wrap(self, clause: str, rng: random.Random, np: str | None, kind: str | None,
             verb: str, used: list[str]) -> tuple[str, str, bool]:
        """Put a clause into a request frame, maybe with a reason; returns (utterance, frame
        id, is_question). `np` is the object of a delivery, `kind` "food"/"drink"/None."""
        k = self.knobs
        asks = clause.split(" ", 1)[0] in _QUESTION_WORDS
        if np is not None and rng.random() < k["carry_np_frame"]:
            frame = rng.choice(self.np_frames)
            text = frame.template.format(np=np)
        else:
            frames = self.frames
            if np is not None:  # "give me X for me": a delivery already says who gets it
                frames = self.carry_frames
            if asks:  # "where is the hammer" is a question of its own: no "can you ..." around it
                frames = self.frames[:1]
            frame = frames[0] if rng.random() < k["plain_frame"] else rng.choice(frames)
            text = frame.template.format(c=clause)
        frame_id = frame.id
        question = frame.question or asks
        if np is not None and kind and rng.random() < k["need_prefix"]:
            prefix = rng.choice(self.lang["need_prefixes"][kind] + self.lang["need_prefixes"]["any"][:1])
            text = f"{prefix}, {text}"
            frame_id = f"need+{frame_id}"
        else:
            text = self.reason(text, verb, question, rng, used)
        text = self.background(text, question, rng, used)
        text = self.vocative(text, rng, used)
        return text, frame_id, question
