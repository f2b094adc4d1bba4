"""What an NLU hands the dialog manager: a structured prediction per source, not a string.

The manager acts on `NluPrediction.decision` (`decision.Decision`: the API call as an
`ApiCall` or the response key, and the index of the grounded candidate), so nothing
downstream parses rendered English back. `MeaningNLU` is the base for stand-ins (tests,
benchmarks) that know the meaning of an utterance and let the real `decide` do the rest,
as the T5 model does.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum
from typing import Protocol, Sequence

from dialog_agent.decision import Decision, decide
from dialog_agent.lexicon import lexicon_of
from dialog_agent.nlu_io import (
    ApiCall,
    Source,
    SourceFormatError,
    TargetGrammarError,
    parse_meaning,
    parse_source,
)


class Verdict(str, Enum):
    """What the ranking said of one beam hypothesis (`HypothesisCheck.verdict`)."""

    FITS = "fits"  # parses and fits the words
    MISFIT = "misfit"  # parses but breaks a fit rule (`detail` names it)
    MENDED = "mended"  # broke a rule, fits once grown to the whole phrase (`detail`: the grown meaning)
    GRAMMAR = "grammar"  # outside the meaning grammar (`detail`: why)
    UNCHECKED = "unchecked"  # not looked at: a hypothesis before it was taken


class Choice(str, Enum):
    """How the used hypothesis was picked among the beam (`NluPrediction.choice`)."""

    FIRST_FIT = "first_fit"  # the best hypothesis that parses and fits the words
    MENDED = "mended"  # the best one that fits once its cut-short argument is grown
    MARGIN = "margin"  # the model's best parsing one: the others are beyond the fit margin
    BEST_PARSING = "best_parsing"  # none fits: the best one that parses
    NO_CHECKS = "no_checks"  # fit checks off: the best one that parses
    NONE_PARSES = "none_parses"  # no hypothesis parses: malformed
    GIVEN = "given"  # a stand-in NLU that knows the meaning (no beam)


@dataclass(frozen=True)
class HypothesisCheck:
    """One beam hypothesis, its score and the ranking's verdict on it: what a debug view
    shows so a user sees why the NLU read a request the way it did."""

    rank: int
    text: str
    score: float | None
    verdict: Verdict
    detail: str = ""

    def to_dict(self) -> dict:
        score = self.score if self.score is None or math.isfinite(self.score) else None
        return {"rank": self.rank, "text": self.text, "score": score,
                "verdict": self.verdict.value, "detail": self.detail}


@dataclass(frozen=True)
class NluPrediction:
    """Everything about one prediction.

    `decision` is what to do (None when the prediction is unusable: then `input_error` says
    the source line itself is bad, or `malformed` that no beam hypothesis passed the
    grammar). `meaning` is the meaning that was decided, as a structure; `raw` the model
    text it came from (the top output when malformed). `rank` is the position of the beam
    hypothesis used (0 = the best one). `mended_from` holds that hypothesis when a cut-short
    argument was grown to its whole phrase ("carry lid" -> "carry pot lid" for "bring the
    pot lid"). `misfit` names the fit rule (`consistency.misfit`) the used hypothesis still
    breaks, when no hypothesis fitted and the best one that parses was taken.
    `hypotheses` are the beam, best first, each with the ranking's verdict, and `choice`
    how the used one was picked (empty / None where the NLU does not say).
    """

    source: str
    decision: Decision | None = None
    meaning: ApiCall | None = None
    raw: str = ""
    malformed: str | None = None
    input_error: str | None = None
    rank: int = 0
    mended_from: str | None = None
    misfit: str | None = None
    hypotheses: tuple[HypothesisCheck, ...] = ()
    choice: Choice | None = None

    @property
    def text(self) -> str:
        """The final target (DESIGN §3); "" when the prediction is unusable."""
        return self.decision.text if self.decision is not None else ""

    @property
    def ok(self) -> bool:
        return self.decision is not None


class NLU(Protocol):
    """The interface the dialog manager calls (T5 model, or a stand-in in tests)."""

    def predict_detailed(self, sources: Sequence[str], *, num_beams: int = 4) -> list[NluPrediction]:
        """One prediction per source string, in order; a bad source does not stop the batch."""
        ...


class MeaningNLU:
    """A stand-in NLU: subclasses say the meaning of an utterance (`meaning`), the real
    `decide` renders it for the candidates. A `meaning` of None, or one that breaks the
    meaning grammar, is a malformed prediction. `resolve_hints` False compares hint nouns
    with the labels literally (no lexicon: "mug" does not name a cup). `domain` (None: the
    kitchen) gives the verbs, the lexicon and the wording of the responses."""

    resolve_hints = True
    domain = None

    def meaning(self, source: Source) -> str | None:
        raise NotImplementedError

    def predict_detailed(self, sources: Sequence[str], *, num_beams: int = 4) -> list[NluPrediction]:
        return [self._predict_one(text) for text in sources]

    def predict(self, sources: Sequence[str], *, num_beams: int = 4) -> list[str]:
        """Final target strings, for callers that only print them."""
        return [p.text for p in self.predict_detailed(sources, num_beams=num_beams)]

    def _predict_one(self, text: str) -> NluPrediction:
        try:
            source = parse_source(text)
        except SourceFormatError as error:
            return NluPrediction(source=text, input_error=str(error))
        raw = self.meaning(source)
        if raw is None:
            return NluPrediction(source=text, malformed="no meaning for this utterance")
        try:
            meaning = parse_meaning(raw, self.domain.verbs if self.domain is not None else None)
        except TargetGrammarError as error:
            return NluPrediction(source=text, raw=raw, malformed=str(error))
        if self.resolve_hints:
            lexicon = lexicon_of(self.domain)
            decision = decide(source.pointing, source.labels, meaning, lexicon.resolve_hint, domain=self.domain)
        else:
            decision = decide(source.pointing, source.labels, meaning, domain=self.domain)
        return NluPrediction(source=text, decision=decision, meaning=meaning, raw=raw,
                             hypotheses=(HypothesisCheck(0, raw, None, Verdict.UNCHECKED),),
                             choice=Choice.GIVEN)
