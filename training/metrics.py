"""The NLU metrics of Constantin et al. (2022, Table 4): complete match, action, first and second object.

- action: the verb of an API call, or which of the seven responses it is;
- objects: the arguments of the call, or the response's placeholder groups in template order
  (X, A, or the counted list); the counted list compares as a multiset (order ignored);
- an object's accuracy counts only samples whose reference has that object (not every
  response has a first or second group, not every call has a second argument);
- subsets: all, pointing yes / no (from the source), API call / clarification (reference).
A prediction that breaks the target grammar is wrong on every metric and counted as malformed.
A *reference* that breaks it (the paper's annotations have a few: an unknown verb, three
arguments) is scored as written, verb = first word, objects = the comma-separated rest, as
the paper scored it; the model cannot match it completely, and the report counts such lines.
"""
from __future__ import annotations

import re
import string
from dataclasses import dataclass, field
from functools import lru_cache
from typing import TYPE_CHECKING, Iterable, Sequence

import prompts
from dialog_agent.nlu_io import ApiCall, TargetGrammarError, parse_target

if TYPE_CHECKING:
    from dialog_agent.domains import Domain

SUBSETS = ("all", "pointing yes", "pointing no", "API call", "clarification")
METRICS = ("complete", "action", "obj1", "obj2")


@lru_cache(maxsize=8)
def _slot_names(templates: tuple[tuple[str, str], ...] | None = None) -> dict[str, tuple[str, ...]]:
    names = {}
    for key, template in (templates if templates is not None else tuple(prompts.load("responses").items())):
        seen: list[str] = []
        for _, name, _, _ in string.Formatter().parse(template):
            if name and name != "X_plural" and name not in seen:
                seen.append(name)
        names[key] = tuple(seen)
    return names


def _list_items(text: str) -> tuple[str, ...]:
    """The items of a counted list, whether it is written "a, b and c" or "a, b, and c"."""
    return tuple(sorted(part.strip() for part in re.split(r",\s*(?:and\s+)?|\s+and\s+", text) if part.strip()))


@dataclass(frozen=True)
class Parts:
    """A target reduced to what the metrics compare."""

    action: str
    objects: tuple
    is_call: bool


def target_parts(text: str, domain: "Domain | None" = None) -> Parts:
    """Raises TargetGrammarError for a malformed target (of `domain`: its verbs and its
    wording of the responses; default the kitchen)."""
    parsed = parse_target(text, domain.verbs, domain.response_templates()) if domain is not None else parse_target(text)
    if isinstance(parsed, ApiCall):
        return Parts(action=parsed.verb, objects=tuple(parsed.args), is_call=True)
    templates = tuple(domain.response_templates().items()) if domain is not None else None
    names = _slot_names(templates).get(parsed.key, ())
    objects = tuple(
        _list_items(value) if name == "list" else value.strip()
        for name, value in zip(names, parsed.slots)
    )
    return Parts(action=parsed.key, objects=objects, is_call=False)


def reference_parts(text: str, domain: "Domain | None" = None) -> tuple[Parts, bool]:
    """A reference reduced for the metrics, and whether it follows the target grammar.

    An API call outside the grammar keeps its first word as the action and its
    comma-separated rest as the objects, so action and object accuracy still mean something."""
    try:
        return target_parts(text, domain), True
    except TargetGrammarError:
        verb, _, rest = " ".join(text.split()).partition(" ")
        objects = tuple(arg.strip() for arg in rest.split(",")) if rest.strip() else ()
        return Parts(action=verb, objects=objects, is_call=True), False


@dataclass
class Tally:
    n: int = 0
    correct: dict = field(default_factory=lambda: {m: 0 for m in METRICS})
    counted: dict = field(default_factory=lambda: {m: 0 for m in METRICS})

    def add(self, gold: Parts, pred: Parts | None) -> None:
        self.n += 1
        checks = {"complete": True, "action": True, "obj1": len(gold.objects) >= 1, "obj2": len(gold.objects) >= 2}
        for metric, applies in checks.items():
            if not applies:
                continue
            self.counted[metric] += 1
            if pred is None:
                continue
            if metric == "complete":
                ok = pred == gold
            elif metric == "action":
                ok = pred.action == gold.action and pred.is_call == gold.is_call
            else:
                index = 0 if metric == "obj1" else 1
                ok = len(pred.objects) > index and pred.objects[index] == gold.objects[index]
            self.correct[metric] += int(ok)

    def accuracy(self, metric: str) -> float | None:
        return 100.0 * self.correct[metric] / self.counted[metric] if self.counted[metric] else None


@dataclass
class NluReport:
    tallies: dict
    malformed: int
    total: int
    off_grammar_references: int = 0

    def as_dict(self) -> dict:
        return {
            "total": self.total,
            "malformed": self.malformed,
            "off_grammar_references": self.off_grammar_references,
            "subsets": {
                name: {"n": tally.n, **{m: tally.accuracy(m) for m in METRICS}, "counted": dict(tally.counted)}
                for name, tally in self.tallies.items()
            },
        }


def score(sources: Sequence[str], references: Sequence[str], predictions: Iterable[str],
          domain: "Domain | None" = None) -> NluReport:
    """Table 4 over aligned lists (sources give the pointing flag)."""
    tallies = {name: Tally() for name in SUBSETS}
    malformed = 0
    total = 0
    off_grammar = 0
    for source, reference, prediction in zip(sources, references, predictions, strict=True):
        total += 1
        gold, grammatical = reference_parts(reference, domain)
        off_grammar += not grammatical
        try:
            pred = target_parts(prediction, domain) if prediction else None
        except TargetGrammarError:
            pred = None
        malformed += pred is None
        pointing = source.strip().lower().startswith("yes")
        for name in ("all", "pointing yes" if pointing else "pointing no", "API call" if gold.is_call else "clarification"):
            tallies[name].add(gold, pred)
    return NluReport(tallies=tallies, malformed=malformed, total=total, off_grammar_references=off_grammar)


def complete_match(references: Sequence[str], predictions: Sequence[str], domain: "Domain | None" = None) -> float:
    """Percentage of exact (list-order-insensitive) matches; the validation score in training."""
    hits = 0
    for reference, prediction in zip(references, predictions, strict=True):
        try:
            hits += bool(prediction) and target_parts(prediction, domain) == target_parts(reference, domain)
        except TargetGrammarError:
            pass
    return 100.0 * hits / max(len(references), 1)
