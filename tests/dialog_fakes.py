"""Small deterministic stand-ins for the NLU, the clarifier and the clock, so the dialog
manager's logic is tested on its own, without a model.

FakeNLU understands a keyword meaning ("bring me that cup" -> `carry #cup`, "bring me this"
-> `carry #`, "open the fridge" -> `open fridge`) and lets the real DESIGN §3 `decide` turn
it into the decision, exactly as the trained model is meant to behave.
"""
from __future__ import annotations

from dialog_agent.cache import SeenObject
from dialog_agent.clarifiers.base import ClarifierResult
from dialog_agent.domains import kitchen_domain
from dialog_agent.nlu.base import MeaningNLU

VERBS = {"bring": "carry", "give": "carry", "carry": "carry", "take": "take",
         "open": "open", "wash": "wash"}
DEMONSTRATIVES = {"this", "that"}


def meaning_of(utterance: str) -> str:
    words = utterance.lower().replace(",", " ").split()
    verb = next((VERBS[w] for w in words if w in VERBS), "take")
    for i, word in enumerate(words):
        if word in DEMONSTRATIVES:
            noun = words[i + 1] if i + 1 < len(words) else ""
            return f"{verb} #{noun}" if noun in kitchen_domain().labels else f"{verb} #"
    return f"{verb} {words[-1]}"


class FakeNLU(MeaningNLU):
    """`predict_detailed` as the real NLU offers it; records every source it was asked about."""

    resolve_hints = False

    def __init__(self, overrides: dict[str, str] | None = None) -> None:
        self.calls: list[str] = []
        self.overrides = overrides or {}  # source -> raw meaning (e.g. a malformed one)

    def predict_detailed(self, sources, *, num_beams: int = 4):
        self.calls.extend(sources)
        return super().predict_detailed(sources, num_beams=num_beams)

    def meaning(self, source) -> str:
        return self.overrides.get(source.format(), meaning_of(source.utterance))


class TableNLU(MeaningNLU):
    """Reads each utterance by a table (`meanings`: utterance -> meaning, or None) and keeps
    the sources it was asked (`calls`); `fold_case` looks the utterance up in lower case.
    A test module subclasses it with its own table."""

    meanings: dict[str, str] = {}
    fold_case = False

    def __init__(self) -> None:
        self.calls: list[str] = []

    def predict_detailed(self, sources, *, num_beams=4):
        self.calls.extend(sources)
        return super().predict_detailed(sources, num_beams=num_beams)

    def meaning(self, source):
        said = source.utterance.lower() if self.fold_case else source.utterance
        return self.meanings.get(said)


class BrokenNLU(MeaningNLU):
    """An NLU whose meaning is always the same, e.g. one outside the meaning grammar."""

    def __init__(self, output: str = "carry carry #") -> None:
        self.output = output
        self.calls: list[str] = []

    def predict_detailed(self, sources, *, num_beams: int = 4):
        self.calls.extend(sources)
        return super().predict_detailed(sources, num_beams=num_beams)

    def meaning(self, source) -> str:
        return self.output


class WordClarifier:
    """Keeps the candidates whose colour attribute or label is a word of the text; scores
    1.0 for kept, 0.0 for the others (like a thresholded CLIP)."""

    name = "fake-words"

    def __init__(self) -> None:
        self.calls: list[tuple[str, tuple[int, ...]]] = []

    def clarify(self, text, candidates, image_path):
        words = set(text.lower().replace(",", " ").split())
        self.calls.append((text, tuple(c.id for c in candidates)))
        scores = {}
        for entry in candidates:
            colour = entry.attributes.get("colour")
            scores[entry.id] = 1.0 if (colour in words) else 0.0
        if not any(scores.values()):  # no colour said: fall back to the label
            scores = {e.id: 1.0 if e.label in words else 0.0 for e in candidates}
        kept = tuple(i for i, s in scores.items() if s > 0.5)
        return ClarifierResult(scores=scores, kept=kept)


class FakeClock:
    def __init__(self, start: float = 100.0) -> None:
        self.now = start

    def __call__(self) -> float:
        return self.now

    def advance(self, seconds: float) -> float:
        self.now += seconds
        return self.now


def entry(id: int, label: str, colour: str | None = None, score: float = 1.0,
          x: float = 0.0) -> SeenObject:
    attributes = {"colour": colour} if colour else {}
    return SeenObject(id=id, label=label, bbox=(x, 10.0, x + 50.0, 60.0), score=score,
                      attributes=attributes)
