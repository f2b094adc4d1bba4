"""What every dialog step may use besides the conversation: the NLU, the clarifier,
perception, the clock and the settings, with the few operations the steps share (run the
NLU, run the clarifier, log an event).

Why one object: a step is a plain function `step(ctx, conv, ...) -> Turn`, so it can be
read (and tested) alone; the manager builds one `StepContext` and hands it to each step.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable, Sequence

from dialog_agent.cache import SeenObject
from dialog_agent.clarifiers.base import Clarifier
from dialog_agent.dialog.state import ConversationState, DialogSettings, Event, EventKind
from dialog_agent.nlu.base import NLU, NluPrediction
from dialog_agent.perception.base import PerceptionProvider

if TYPE_CHECKING:
    from dialog_agent.domains import Domain

Clock = Callable[[], float]


@dataclass
class StepContext:
    """The NLU, clarifier (or None), perception (or None), clock and settings of a manager."""

    nlu: NLU
    clarifier: Clarifier | None
    perception: PerceptionProvider | None
    clock: Clock = time.monotonic
    settings: DialogSettings = field(default_factory=DialogSettings)
    num_beams: int = 4

    @property
    def domain(self) -> "Domain":
        """The domain the NLU serves (the kitchen for an NLU that names none)."""
        from dialog_agent.domains import load_domain

        domain = getattr(self.nlu, "domain", None)
        return domain if domain is not None else load_domain(None)

    def log(self, conv: ConversationState, kind: EventKind, **data: Any) -> None:
        """One line of the conversation's event log, stamped with the clock."""
        conv.log(Event(at=self.clock(), kind=kind, data=data))

    def visible(self) -> list[SeenObject]:
        """Every object perception sees now (none without a provider)."""
        return list(self.perception.objects()) if self.perception is not None else []

    def interpret(self, sources: list[str]) -> list[NluPrediction]:
        """One NluPrediction per source. A reply of the wrong length counts as malformed
        for every source."""
        predictions = list(self.nlu.predict_detailed(sources, num_beams=self.num_beams))
        if len(predictions) != len(sources):
            error = f"the NLU returned {len(predictions)} outputs for {len(sources)} sources"
            return [NluPrediction(source=s, malformed=error) for s in sources]
        return predictions

    def image_path(self, candidates: Sequence[SeenObject]) -> str | None:
        """The picture the candidates' boxes refer to, for the clarifier."""
        for entry in candidates:
            if entry.image:
                return entry.image
        return self.perception.image_path() if self.perception is not None else None

    def filter(
        self, conv: ConversationState, text: str, candidates: Sequence[SeenObject]
    ) -> list[int]:
        """Run the clarifier; the ids it keeps (unknown ids ignored), logged."""
        return self.filter_explained(conv, text, candidates)[0]

    def filter_explained(
        self, conv: ConversationState, text: str, candidates: Sequence[SeenObject]
    ) -> tuple[list[int], bool]:
        """`filter`, and whether the clarifier understood anything in the text (only an
        explaining clarifier says; otherwise True when it kept something)."""
        assert self.clarifier is not None
        result = self.clarifier.clarify(text, candidates, self.image_path(candidates))
        known = {entry.id for entry in candidates}
        kept = [i for i in result.kept if i in known]
        self.log(
            conv,
            EventKind.CLARIFIER_KEPT,
            text=text,
            clarifier=getattr(self.clarifier, "name", type(self.clarifier).__name__),
            candidates=[entry.id for entry in candidates],
            scores={str(k): float(v) for k, v in result.scores.items()},
            kept=kept,
        )
        return kept, bool(getattr(result, "understood", kept))

    def fitting(
        self, conv: ConversationState, text: str, pool: Sequence[SeenObject]
    ) -> list[SeenObject]:
        """The objects of `pool` that the words fit; all of them when the words describe
        none ("the other one"); none when they describe something no object has."""
        if not pool or self.clarifier is None:
            return list(pool)
        kept, understood = self.filter_explained(conv, text, pool)
        if kept:
            return [e for e in pool if e.id in set(kept)]
        return [] if understood else list(pool)


def prediction_details(prediction: NluPrediction) -> dict[str, Any]:
    """What the event log keeps of a prediction besides its text (only what is set),
    including the ranked beam hypotheses, so a debug view reads them from the turn's events."""
    details: dict[str, Any] = {}
    if prediction.meaning is not None:
        details["meaning"] = prediction.meaning.format()
    elif prediction.raw:
        details["meaning"] = prediction.raw
    for key in ("malformed", "input_error", "rank", "mended_from", "misfit"):
        value = getattr(prediction, key)
        if value:
            details[key] = value
    if prediction.choice is not None:  # how the beam was ranked, for `chat --debug`
        details["choice"] = prediction.choice.value
    if prediction.hypotheses:
        details["hypotheses"] = [check.to_dict() for check in prediction.hypotheses]
    return details
