"""How a request names its objects and which candidates the camera reports.

The pointed object is shown as a COCO label and named by a hint ("that cup") or a generic
reference ("this"); the candidates around it are chosen so that `decide` gives the wanted
outcome (an API call or one of the seven clarifications)."""
from __future__ import annotations

import random
from typing import TYPE_CHECKING, Any, Callable

from dialog_agent.decision import hint_matches
from dialog_agent.labels import indefinite_article
from nlu_data.draws import weighted
from nlu_data.language import category_words_for, language
from nlu_data.records import HINT_RESPONSES, Reference, Thing

if TYPE_CHECKING:
    from dialog_agent.domains import Domain


class References:
    """Labels, hints, noun phrases and candidate lists, drawn from one rng."""

    def __init__(self, knob_set: dict[str, Any] | None = None, domain: "Domain | None" = None) -> None:
        from dialog_agent.domains import load_domain

        domain = load_domain(domain)
        lang = language(domain)
        self.lang = lang
        self.knobs = (knob_set if knob_set is not None else lang["knobs"])["references"]
        self.pools = {k: tuple(v) for k, v in lang["coco_pools"].items()}
        self.distractors = tuple(lang["distractors"])
        self.any_object = frozenset(lang["any_object_verbs"])
        self.synonyms = domain.lexicon.synonyms
        self.resolve = domain.lexicon.resolve_hint
        self.categories = category_words_for(domain)
        self.fixed = frozenset(lang["place_categories"])
        self.fallback = tuple(lang["spare_distractors"])

    def coco_for(self, thing: Thing, verb: str, rng: random.Random, second: bool = False) -> str:
        """The COCO label a pointed object is shown as. The second object of a two-entity
        call (where something goes, what it is done with) keeps to its own kind."""
        k = self.knobs
        if thing.coco and rng.random() < k["own_label"]:
            return thing.coco
        if thing.category not in self.pools:
            return rng.choice(self.pools["handheld"])
        if (verb in self.any_object or verb == "carry") and thing.category not in self.fixed \
                and not second and rng.random() < k["any_handheld_label"]:
            return rng.choice(self.pools["handheld"])  # any object can be taken or brought
        return rng.choice(self.pools[thing.category])  # "cut" keeps to food, "pour" to drinks

    def hint_for(self, thing: Thing, label: str, rng: random.Random, allow_unmapped: bool) -> str:
        """The noun the user says for a pointed object of COCO class `label`."""
        k = self.knobs
        if allow_unmapped and thing.coco is None and rng.random() < k["narration_noun_unmapped"]:
            hint = thing.phrase
        elif thing.coco == label and rng.random() < k["narration_noun_own_label"]:
            hint = thing.phrase
        elif label in self.synonyms and rng.random() < k["synonym"]:
            hint = rng.choice([s for s in self.synonyms[label] if ":" not in s])
        else:
            hint = label
        if rng.random() < k["colour"] and len(hint.split()) == 1 and label in self.pools["handheld"]:
            hint = f"{rng.choice(self.lang['colours'])} {hint}"
        return hint

    def generic_reference(self, label: str | None, rng: random.Random) -> str:
        """"this", "the thing I'm pointing at", or a category word ("that fruit")."""
        words = self.categories.get(label or "", ())
        if words and rng.random() < self.knobs["category_word"]:
            return f"{rng.choice(self.lang['category_determiners'])} {rng.choice(words)}"
        return rng.choice(self.lang["deictics"])

    def plain_np(self, phrase: str, rng: random.Random, allow_deictic: bool = False) -> str:
        """An unpointed noun phrase ("the cup", "a knife", "my keys")."""
        if allow_deictic and rng.random() < self.knobs["deictic_plain_np"]:
            det = rng.choice(["this", "that"])
        else:
            det = rng.choice(self.lang["determiners"])
            if det == "a":
                det = indefinite_article(phrase)
        return f"{det} {phrase}".strip()

    def distractor(self, label: str, rng: random.Random, avoid_hint: str | None) -> str:
        """A candidate label other than `label` that the hint does not name."""
        for _ in range(20):
            if rng.random() < self.knobs["related_distractor"]:
                pool = next((p for k, p in self.pools.items() if k != "handheld" and label in p), self.distractors)
            else:
                pool = self.distractors
            other = rng.choice(pool)
            if other == label:
                continue
            if avoid_hint and hint_matches(avoid_hint, other, self.resolve):
                continue
            return other
        return self.fallback[0] if label != self.fallback[0] else self.fallback[-1]

    def candidates(self, outcome: str, label: str, hint: str | None, rng: random.Random) -> list[str] | None:
        """The candidate labels for which `decide` gives `outcome`."""
        k = self.knobs
        d = lambda: self.distractor(label, rng, hint)  # noqa: E731
        if outcome == "api_hint":
            pairs = [(w, n) for n, w in k["hint_distractor_weights"].items()]
            labels = [label] + [d() for _ in range(weighted(rng, pairs))]
        elif outcome == "api_generic":
            labels = [label]
        elif outcome in ("cannot_see_hint", "cannot_see_anything"):
            return []
        elif outcome == "cannot_see_hint_but_one":
            return [d()]
        elif outcome == "only_see_list":
            labels = [d() for _ in range(rng.choice(k["only_see_counts"]))]
            if rng.random() < k["repeated_label"]:
                labels.append(rng.choice(labels))
        elif outcome == "multiple_hint":
            labels = [label] * rng.choice(k["multiple_hint_counts"]) + \
                [d() for _ in range(rng.choice(k["multiple_hint_distractor_counts"]))]
        elif outcome == "which_one_class":
            return [label] * rng.choice(k["which_one_counts"])
        elif outcome == "point_or_describe":
            labels = [label] + [d() for _ in range(rng.choice(k["point_or_describe_distractor_counts"]))]
        else:
            raise ValueError(outcome)
        rng.shuffle(labels)
        return labels

    def pointed(self, thing: Thing, verb: str, outcome: str, rng: random.Random,
                determiner: Callable[[], str], second: bool = False) -> Reference:
        """How the user refers to the pointed object, the same for every kind of request:
        a hint with a determiner ("that cup", `#cup`) or a generic reference ("this", `#`);
        "api" becomes "api_hint" or "api_generic"."""
        label = self.coco_for(thing, verb, rng, second=second)
        if outcome == "api":
            outcome = "api_hint" if rng.random() < self.knobs["hint"] else "api_generic"
        if outcome == "api_hint" or outcome in HINT_RESPONSES:
            hint = self.hint_for(thing, label, rng, allow_unmapped=outcome != "api_hint")
            return Reference(f"{determiner()} {hint}", "#" + hint, hint, outcome, label)
        return Reference(self.generic_reference(label, rng), "#", None, outcome, label)
