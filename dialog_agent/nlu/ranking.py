"""The model-independent half of an NLU: beam hypotheses in, one grounded prediction out.

Both model kinds (`nlu.minilm`, `nlu.t5`) write beam hypotheses as meaning strings (a direct
T5 model: final targets); `RankedNLU` parses each source, asks the model for its beams and
picks one: the best that parses and fits the words (`consistency`), so a malformed or
misread top hypothesis costs nothing when the second one is fine; a hypothesis that copied
only part of a noun phrase may be mended to the whole phrase. Only when none parses is the
output reported as malformed (never passed on as if it were valid). `decision.decide` turns
the meaning into the final target for the source's candidate labels, so the clarification
sentences are always exactly those of `prompts/`.
"""
from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING, Sequence

from dialog_agent.decision import Decision, decide
from dialog_agent.lexicon import Lexicon, lexicon_of
from dialog_agent.nlu.base import Choice, HypothesisCheck, NluPrediction, Verdict
from dialog_agent.nlu.beam import Hypothesis, ScoredText
from dialog_agent.nlu.consistency import MENDABLE, misfit, whole_phrases
from dialog_agent.nlu.errors import CheckpointError
from dialog_agent.nlu.model_input import encode_source
from dialog_agent.nlu_io import (
    ApiCall,
    Source,
    SourceFormatError,
    TargetGrammarError,
    parse_meaning,
    parse_source,
    parse_target,
)

if TYPE_CHECKING:
    from dialog_agent.domains import Domain


class RankedNLU:
    """Parsing, ranking, fit checks and rendering around a model's beam search.

    A model kind subclasses it and supplies `_beams` (output ids and scores per source) and
    `_hypotheses` (the same, rendered as text) plus `parameter_count`. `target_field` is what
    the model writes (`meaning`, or `target` for a direct model), `model_input` what it reads
    (`model_input.MODEL_INPUTS`); `fit_checks`, `fit_margin` and `mend_phrases` say how far
    the fit checks may overrule the model's order (see `_render`). `domain` (set by
    `load_nlu` from the model directory; None: the kitchen) gives the verbs, the lexicon and
    the wording of the responses."""

    domain: "Domain | None" = None

    def __init__(self, card: dict, *, target_field: str, model_input: str, length_penalty: float,
                 fit_checks: bool, ranking: tuple[float | None, bool]) -> None:
        self.card = card
        self.target_field = target_field
        self.model_input = model_input
        # Beam scores are summed log-probabilities / length**length_penalty.
        self.length_penalty = length_penalty
        self.fit_checks = fit_checks
        self.fit_margin, self.mend_phrases = ranking

    # -- what a model kind supplies --------------------------------------------------------
    def _beams(self, normalized: Sequence[str], num_beams: int, batch_size: int,
               utterances: Sequence[str] | None = None) -> tuple[list[int], list[list[Hypothesis]]]:
        """Per source: how many tokens the encoder read, and its beam hypotheses, best first."""
        raise NotImplementedError

    def _hypotheses(self, normalized: Sequence[str], num_beams: int, batch_size: int,
                    utterances: Sequence[str] | None = None) -> list[list[ScoredText]]:
        """Per source: its beam hypotheses as scored text, best first."""
        raise NotImplementedError

    def parameter_count(self) -> int:
        """Weights this NLU runs on per request."""
        raise NotImplementedError

    def lengths(self, sources: Sequence[str], num_beams: int = 4) -> tuple[list[int], list[int]]:
        """Per source, the tokens the encoder reads and the tokens the decoder writes for its
        best beam hypothesis (end token included), in this model's own vocabulary: what one
        request costs this model, whatever its kind. Raises SourceFormatError for a bad source."""
        parsed = [parse_source(text) for text in sources]
        normalized = [encode_source(source, self.model_input) for source in parsed]
        inputs, beams = self._beams(normalized, num_beams, 32, [source.utterance for source in parsed])
        return inputs, [len(row[0].tokens) if row else 0 for row in beams]

    # -- public API ---------------------------------------------------------------------
    def predict_detailed(self, sources: Sequence[str], num_beams: int = 4, batch_size: int = 32) -> list[NluPrediction]:
        """One NluPrediction per source, in order; bad sources do not stop the batch."""
        parsed: list[Source | None] = []
        errors: list[str | None] = []
        for text in sources:
            try:
                parsed.append(parse_source(text))
                errors.append(None)
            except SourceFormatError as error:
                parsed.append(None)
                errors.append(str(error))
        valid = [i for i, p in enumerate(parsed) if p is not None]
        normalized = [encode_source(parsed[i], self.model_input) for i in valid]
        utterances = [parsed[i].utterance for i in valid]
        hyps = self._hypotheses(normalized, num_beams, batch_size, utterances) if valid else []
        by_index = dict(zip(valid, hyps))
        out = []
        for i, text in enumerate(sources):
            if errors[i] is not None:
                out.append(NluPrediction(source=text, input_error=errors[i]))
            else:
                out.append(self._render(text, by_index[i], parsed[i]))
        return out

    def predict(self, sources: Sequence[str], *, num_beams: int = 4) -> list[str]:
        """Final targets (DESIGN §3), each grammar-checked; "" where no valid output exists
        (see `predict_detailed` for the reason). For callers that only print targets."""
        return [p.text for p in self.predict_detailed(sources, num_beams=num_beams)]

    @property
    def lexicon(self) -> Lexicon:
        return lexicon_of(self.domain)

    @property
    def verbs(self) -> frozenset[str] | None:
        return self.domain.verbs if self.domain is not None else None

    # -- rendering ------------------------------------------------------------------------
    def _render(self, text: str, hypotheses: Sequence[str | ScoredText], source: Source | None = None) -> NluPrediction:
        """In beam order, the first hypothesis that parses and fits the utterance
        (`consistency.misfit`) or, with `mend_phrases`, fits once its cut-short arguments are
        grown to the whole phrase; else the best one that parses; else a malformed
        prediction. With a `fit_margin`, a later hypothesis replaces the best parsing one
        only while its beam score is within that margin of it (plain strings are unscored:
        no margin applies). `source` is `text` parsed, when the caller has it already."""
        source = source if source is not None else parse_source(text)
        first_error = None
        parsed: list[NluPrediction] = []
        best_score: float | None = None
        checks: list[HypothesisCheck] = []  # one per hypothesis looked at, in beam order
        chosen: NluPrediction | None = None
        choice: Choice | None = None
        for rank, hypothesis in enumerate(hypotheses):
            hyp, score = (hypothesis.text, hypothesis.score) if isinstance(hypothesis, ScoredText) else (hypothesis, None)
            try:
                meaning, decision = self._decide(source, hyp)
            except TargetGrammarError as error:
                first_error = first_error or str(error)
                checks.append(HypothesisCheck(rank, hyp, score, Verdict.GRAMMAR, str(error)))
                continue
            prediction = NluPrediction(source=text, decision=decision, meaning=meaning, raw=hyp,
                                       rank=rank)
            if not self.fit_checks:
                checks.append(HypothesisCheck(rank, hyp, score, Verdict.UNCHECKED))
                chosen, choice = prediction, Choice.NO_CHECKS
                break
            if parsed and None not in (self.fit_margin, score, best_score) and score < best_score - self.fit_margin:
                choice = Choice.MARGIN  # the model is sure enough of the best one: the checks do not overrule it
                break
            rule = self._misfit(meaning, decision, source.utterance)
            if rule is None:
                checks.append(HypothesisCheck(rank, hyp, score, Verdict.FITS))
                chosen, choice = prediction, Choice.FIRST_FIT
                break
            mended = self._mended(source, meaning) if self.mend_phrases and rule in MENDABLE else None
            if mended is not None:
                grown, decision = mended
                checks.append(HypothesisCheck(rank, hyp, score, Verdict.MENDED, grown.format()))
                chosen = NluPrediction(source=text, decision=decision, meaning=grown, raw=hyp,
                                       rank=rank, mended_from=hyp)
                choice = Choice.MENDED
                break
            checks.append(HypothesisCheck(rank, hyp, score, Verdict.MISFIT, rule))
            if not parsed:
                best_score = score
            parsed.append(NluPrediction(source=text, decision=decision, meaning=meaning,
                                        raw=hyp, rank=rank, misfit=rule))
        if chosen is None and parsed:
            chosen, choice = parsed[0], choice or Choice.BEST_PARSING
        if chosen is None:
            top = hypotheses[0] if hypotheses else ""
            top = top.text if isinstance(top, ScoredText) else top
            chosen = NluPrediction(source=text, raw=top, malformed=first_error or "no output")
            choice = Choice.NONE_PARSES
        for rank in range(len(checks), len(hypotheses)):
            hypothesis = hypotheses[rank]
            hyp, score = (hypothesis.text, hypothesis.score) if isinstance(hypothesis, ScoredText) else (hypothesis, None)
            checks.append(HypothesisCheck(rank, hyp, score, Verdict.UNCHECKED))
        return replace(chosen, hypotheses=tuple(checks), choice=choice)

    def _mended(self, source: Source, meaning: ApiCall) -> tuple[ApiCall, Decision] | None:
        """`meaning` with its short-copied arguments grown to the whole phrase said
        (`consistency.whole_phrases`), when that mended meaning fits."""
        grown = whole_phrases(meaning, source.utterance)
        if grown is None:
            return None
        try:
            grown = parse_meaning(grown.format(), self.verbs)  # the grown words must still be a meaning
        except TargetGrammarError:
            return None
        mended = decide(source.pointing, source.labels, grown, self.lexicon.resolve_hint, domain=self.domain)
        return (grown, mended) if self._misfit(grown, mended, source.utterance) is None else None

    def _misfit(self, meaning: ApiCall | None, decision: Decision, utterance: str) -> str | None:
        """The fit rule the meaning breaks, checked as decided (`decide` may have moved its `#`)."""
        read = decision.read_as or meaning
        return misfit(read, utterance, self.lexicon) if read is not None else None

    def _decide(self, source: Source, hyp: str) -> tuple[ApiCall | None, Decision]:
        """The hypothesis as a structure, and what it means for this source's candidates.
        Raises TargetGrammarError for a hypothesis outside the grammar."""
        if self.target_field == "meaning":
            meaning = parse_meaning(hyp, self.verbs)
            return meaning, decide(source.pointing, source.labels, meaning, self.lexicon.resolve_hint,
                                   domain=self.domain)
        responses = self.domain.response_templates() if self.domain is not None else None
        target = parse_target(hyp, self.verbs, responses)  # a direct model writes the final target itself
        if not isinstance(target, ApiCall):
            return None, Decision(text=target.text, response_key=target.key)
        slot = target.grounded_index
        if slot is None:
            return target, Decision(text=target.format(), read_as=target, call=target)
        label = target.args[slot][1:]
        if not source.pointing or label not in source.labels:
            raise TargetGrammarError(f"'#{label}' names no pointing candidate of this source")
        return target, Decision(text=target.format(), grounded=source.labels.index(label),
                                read_as=target, call=target)


def ranking_options(card: dict, margin: float | None = None, mend: bool = True) -> tuple[float | None, bool]:
    """A model card's `fit_margin` (None: the fit checks may pick any beam hypothesis) and
    `mend_phrases`, else the given defaults: how far the fit checks may overrule the model,
    which depends on the errors that kind of model makes (docs/nlu.md). Raises CheckpointError."""
    margin, mend = card.get("fit_margin", margin), card.get("mend_phrases", mend)
    if margin is not None and (isinstance(margin, bool) or not isinstance(margin, (int, float)) or not margin >= 0):
        raise CheckpointError(f"model card: fit_margin must be a number >= 0 or absent, not {margin!r}")
    if not isinstance(mend, bool):
        raise CheckpointError(f"model card: mend_phrases must be true or false, not {mend!r}")
    return (None if margin is None else float(margin)), mend
