"""Test-set slices, one per failure class seen on outside speakers, so that progress on each
is visible: contents that are not the pointed object, vocatives and adjuncts, background
sentences, rarer verbs, multi-word arguments, names, typos.

A slice is generated, not written by hand: the generator's own mechanism for the class is
forced on (its knobs set high) and only samples that use it are kept. Slices are drawn
from the VALIDATION narrations with their own seeded rng, so they never share a task with
the training split and the same seed gives the same bytes.
"""
from __future__ import annotations

import copy
import json
import random
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Callable

from nlu_data.builder import Builder
from nlu_data.generate import load_corpus
from nlu_data.language import general_language
from nlu_data.records import RESPONSE_KEYS, Sample

if TYPE_CHECKING:
    from dialog_agent.domains import Domain

DEFAULT_SLICE_SIZE = 300
# What a draw asks the builder for: (one or two objects, pointing, clarification).
DRAWS = {
    "one_point": ("one", True, False), "one_nopoint": ("one", False, False),
    "two_point": ("two", True, False), "two_nopoint": ("two", False, False),
    "one_clarify": ("one", True, True), "two_clarify": ("two", True, True),
}


def _uses(*capabilities: str) -> Callable[[Sample], bool]:
    return lambda sample: any(c in sample.capabilities for c in capabilities)


def _multiword(sample: Sample) -> bool:
    args = sample.meaning.partition(" ")[2].split(",")  # the meaning was checked when it was made
    return any(len(a.strip().lstrip("#").split()) >= 2 for a in args)


def _contents(sample: Sample) -> bool:
    return "partitive" in sample.capabilities and sample.pointed_slot == 1


@dataclass(frozen=True)
class SliceSpec:
    """One failure class: the knobs that force its mechanism, what to draw, what to keep."""

    about: str
    keep: Callable[[Sample], bool]
    draws: dict[str, float]
    knobs: dict[str, dict[str, float]] = field(default_factory=dict)
    verb_balance: float = 1.0


SLICES: dict[str, SliceSpec] = {
    "contents": SliceSpec(
        "a substance or content goes into the pointed container (\"pour some juice in here\")",
        _contents, {"two_point": 3, "two_clarify": 1},
        {"capabilities": {"partitive": 1.0, "instrument_task": 0.0},
         "two_entity": {"destination": 0.0, "object_part": 0.0, "to_place": 0.0, "first_pointed": 0.0}}),
    "vocatives_adjuncts": SliceSpec(
        "a vocative, a benefactive or where a person is (\"open it for me, my friend\")",
        _uses("vocative", "benefactive", "located_person"),
        {"one_point": 3, "one_nopoint": 2, "two_point": 1, "two_nopoint": 1, "one_clarify": 1},
        {"capabilities": {"vocative": 0.6, "benefactive": 0.6},
         "two_entity": {"destination": 0.6}, "destination": {"person": 1.0, "person_location": 0.6}}),
    "backgrounds": SliceSpec(
        "a background sentence or reason naming other things (\"I need that plate. It's next to the sink.\")",
        _uses("background"), {"one_point": 3, "one_nopoint": 2, "two_point": 1, "two_nopoint": 1, "one_clarify": 1},
        {"capabilities": {"background": 1.0}}),
    "rare_verbs": SliceSpec(
        "a rarer verb or one outside the curated surface verbs (\"grill\", \"tell me where X is\")",
        _uses("rare_verb"), {"one_point": 3, "one_nopoint": 3, "one_clarify": 1},
        {"capabilities": {"rare_verb": 1.0}}, verb_balance=0.0),
    "multiword": SliceSpec(
        "an argument of two words or more (\"press the power button on this\")",
        _multiword, {"one_point": 1, "one_nopoint": 2, "two_point": 2, "two_nopoint": 2, "two_clarify": 1},
        {"two_entity": {"object_part": 0.4}}),
    "names": SliceSpec(
        "a person by name, spelt as the user wrote it (\"give this to Maria\")",
        _uses("name"), {"two_point": 3, "two_nopoint": 2, "two_clarify": 1},
        {"two_entity": {"destination": 1.0}, "destination": {"person": 1.0, "name": 1.0}}),
    "typos": SliceSpec(
        "a typing slip in a word of the request, nouns too (\"brign me taht cup\", \"opne the frigde\")",
        _uses("typo", "noun_typo"), {"one_point": 3, "one_nopoint": 2, "two_point": 1, "two_nopoint": 1, "one_clarify": 1},
        {"capabilities": {"typo": 0.7, "noun_typo": 0.5}}),
}


def _knob_set(overrides: dict[str, dict[str, float]]) -> dict:
    knob_set = copy.deepcopy(general_language()["knobs"])
    for section, values in overrides.items():
        for key, value in values.items():
            if key not in knob_set[section]:
                raise KeyError(f"slice knob {section}.{key} is not in language.yaml")
            knob_set[section][key] = value
    return knob_set


def generate_slice(epic: Path | None, name: str, size: int, seed: int, domain: "Domain | None" = None) -> list[Sample]:
    """`size` distinct samples of one failure class from the validation activities
    (`epic`: None for the domain's own; `domain`: default the kitchen)."""
    spec = SLICES[name]
    builder = Builder(load_corpus(epic, "validation", domain), spec.verb_balance, _knob_set(spec.knobs))
    rng = random.Random(f"dialog-agent-nlu/{seed}/slice/{name}")
    kinds = [(weight, kind) for kind, weight in spec.draws.items()]
    out: list[Sample] = []
    seen: set[str] = set()
    for _ in range(400 * size + 1000):
        if len(out) == size:
            return out
        count, pointing, clarify = DRAWS[_pick(rng, kinds)]
        wanted = rng.choice(RESPONSE_KEYS) if clarify else ("api" if not pointing else "api")
        make = builder.one_entity if count == "one" else builder.two_entity
        sample = make(pointing, wanted, rng)
        if sample is None or sample.source in seen or not spec.keep(sample):
            continue
        if (sample.category == "clarification") != clarify or (clarify and sample.template != wanted):
            continue
        seen.add(sample.source)
        out.append(sample)
    raise RuntimeError(f"cannot fill the slice {name}: {len(out)}/{size}")


def _pick(rng: random.Random, pairs: list[tuple[float, str]]) -> str:
    from nlu_data.draws import weighted

    return weighted(rng, pairs)


def write_slices(epic: Path | None, out: Path, size: int, seed: int, names: list[str] | None = None,
                 domain: "Domain | None" = None) -> dict[str, int]:
    """One `<class>.jsonl` per failure class under `out` (source, meaning, target, ...)."""
    out.mkdir(parents=True, exist_ok=True)
    written = {}
    for name in names or list(SLICES):
        samples = generate_slice(epic, name, size, seed, domain)
        data = "".join(json.dumps(s.as_dict(), ensure_ascii=False) + "\n" for s in samples)
        (out / f"{name}.jsonl").write_text(data, encoding="utf-8")
        written[name] = len(samples)
    return written
