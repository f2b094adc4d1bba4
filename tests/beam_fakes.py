"""An NLU with a scripted beam and the real ranking: `RankedNLU._render` picks among given
(meaning, score) hypotheses exactly as the trained models do, so tests of what the ranking
reports (chat --debug) need no model."""
from __future__ import annotations

from dialog_agent.nlu.beam import ScoredText
from dialog_agent.nlu.ranking import RankedNLU
from dialog_agent.nlu_io import parse_source

# "bring me that": the best hypothesis breaks a fit rule, the second is outside the grammar,
# the third fits and is used, the fourth is never looked at.
BEAMS = {
    "bring me that": [("carry that", -0.2), ("carry carry #", -0.9), ("carry #", -1.1),
                      ("take #", -2.0)],
}


class BeamNLU(RankedNLU):
    """The models' ranking over `beams` (utterance -> [(meaning, score)], best first); an
    utterance without a beam gets `carry #` alone."""

    def __init__(self, beams: dict[str, list[tuple[str, float]]] | None = None) -> None:
        super().__init__({}, target_field="meaning", model_input="full", length_penalty=1.0,
                         fit_checks=True, ranking=(None, True))
        self.beams = BEAMS if beams is None else beams

    def predict_detailed(self, sources, num_beams: int = 4, batch_size: int = 32):
        out = []
        for text in sources:
            beam = self.beams.get(parse_source(text).utterance, [("carry #", -0.1)])
            out.append(self._render(text, [ScoredText(meaning, score) for meaning, score in beam]))
        return out
