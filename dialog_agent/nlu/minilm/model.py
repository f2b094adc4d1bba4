"""The MiniLM NLU: the pretrained encoder (frozen) + a small pointer decoder (`pointer.py`).

At run time a request is tokenized by MiniLM's WordPiece, encoded once, then decoded by a
span-constrained beam search: the first token is a verb, an argument starts at a word of
the utterance and continues with the next piece or ends at a word end, `#` at most once,
at most two arguments, never the same span twice. Hypotheses are rendered as meaning
strings and picked exactly as for the T5 NLU (grammar, `decide`, fit checks, mending).
All of it runs in numpy (`bert.py`, `pointer_runtime.py`): no torch at run time.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

from dialog_agent.nlu.beam import Hypothesis, ScoredText
from dialog_agent.nlu.minilm.encoder import MiniLmEncoder
from dialog_agent.nlu.minilm.pointer_runtime import PointerRuntime
from dialog_agent.nlu.minilm.search import beam_search
from dialog_agent.nlu.minilm.spans import PieceView, SpanRule, render
from dialog_agent.nlu.ranking import RankedNLU, ranking_options

# How far the fit checks may overrule the pointer decoder (`fit_margin`, `mend_phrases` of a
# card; see `RankedNLU._render`). It copies whole spans of what was said, so growing an argument
# to the "whole phrase" only adds adjunct words ("the tray real" of "the tray real quick"),
# and a lower hypothesis should win only where the model is unsure: picked on generated
# validation and testsets/human_requests.jsonl (docs/nlu.md).
POINTER_RANKING = (1.0, False)


class MiniLmNLU(RankedNLU):
    """MiniLM encoder + pointer decoder; the picking of a hypothesis is `RankedNLU`'s."""

    def __init__(self, encoder: MiniLmEncoder, decoder: PointerRuntime, card: dict, *,
                 fit_checks: bool | None = None, length_penalty: float | None = None) -> None:
        super().__init__(
            card, target_field="meaning", model_input="no-labels",
            length_penalty=float(card.get("length_penalty", 1.0) if length_penalty is None else length_penalty),
            fit_checks=True if fit_checks is None else fit_checks,
            ranking=ranking_options(card, *POINTER_RANKING))
        self.encoder = encoder
        self.decoder = decoder
        self.tokenizer = encoder.tokenizer

    def encode(self, flags: list[bool], utterances: list[str]) -> tuple[np.ndarray, np.ndarray, list[PieceView]]:
        """Encoder features (N, L, width), their mask (N, L) and the pieces of each utterance."""
        encoded = self.encoder.tokenize(flags, utterances)
        views = [PieceView(u.lower(), s, w, u) for u, s, w in zip(utterances, encoded.utterance_spans, encoded.word_starts)]
        return self.encoder.features(encoded), encoded.attention_mask != 0, views

    def _search(self, normalized: Sequence[str], num_beams: int, batch_size: int,
                utterances: Sequence[str] | None = None) -> tuple[list[int], list[list[Hypothesis]], list[PieceView]]:
        """Per source: the WordPiece pieces the encoder read ([CLS] flag [SEP] utterance [SEP]),
        its beam hypotheses (best first, their output ids each ending with END) and its pieces."""
        config = self.decoder.config
        flags = [text.startswith("yes") for text in normalized]
        if utterances is None:
            utterances = [text.split("|", 1)[1].strip() for text in normalized]
        order = sorted(range(len(flags)), key=lambda i: len(utterances[i]))
        lengths = [0] * len(flags)
        beams: list[list[Hypothesis]] = [[] for _ in flags]
        views: list[PieceView | None] = [None] * len(flags)
        for start in range(0, len(order), batch_size):
            chunk = order[start : start + batch_size]
            features, mask, chunk_views = self.encode([flags[i] for i in chunk], [utterances[i] for i in chunk])
            rules = [SpanRule(view, config.fixed, len(config.verbs)) for view in chunk_views]
            hyps = beam_search(self.decoder, features, mask, rules, num_beams=num_beams,
                               length_penalty=self.length_penalty)
            for row, i in enumerate(chunk):
                lengths[i], beams[i], views[i] = int(mask[row].sum()), hyps[row], chunk_views[row]
        return lengths, beams, views

    def _beams(self, normalized: Sequence[str], num_beams: int, batch_size: int,
               utterances: Sequence[str] | None = None) -> tuple[list[int], list[list[Hypothesis]]]:
        lengths, beams, _ = self._search(normalized, num_beams, batch_size, utterances)
        return lengths, beams

    def _hypotheses(self, normalized: Sequence[str], num_beams: int, batch_size: int,
                    utterances: Sequence[str] | None = None) -> list[list[ScoredText]]:
        config = self.decoder.config
        _, beams, views = self._search(normalized, num_beams, batch_size, utterances)
        return [[ScoredText(render(h.tokens, view, config.verbs, config.fixed), h.score) for h in row]
                for row, view in zip(beams, views)]

    def parameter_count(self) -> int:
        """Weights run per request: the frozen encoder's and the decoder's."""
        return self.encoder.parameter_count() + self.decoder.parameter_count
