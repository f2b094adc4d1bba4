"""The bookkeeping of one beam-search step, shared by both decoders.

`FastT5Decoder.beam` (`t5/fast_decode.py`) and the pointer decoder's `beam_search`
(`minilm/search.py`) differ in how they score a step (a T5 vocabulary with span masks, or a
pointer over the utterance pieces) but pick the next beams the same way: per input row the
best `2k` of `k` beams times `width` next tokens; an end token among the best `k` finishes a
hypothesis, the other candidates continue until `k` are chosen, and a row with fewer live
candidates than beams (or a closed one) is filled with dead (`-inf`) beams.
"""
from __future__ import annotations

from dataclasses import dataclass, field

NEG_INF = float("-inf")


@dataclass
class Hypothesis:
    """A finished beam: its output ids and its score (summed log-probability / length**penalty)."""

    tokens: list[int]
    score: float


@dataclass(frozen=True)
class ScoredText:
    """A hypothesis as the model's output text (a meaning string), with its beam score."""

    text: str
    score: float


@dataclass
class BeamStep:
    """The beams after one step: for each of the `batch * k` new beams the beam it extends,
    its token and its summed score; and the hypotheses that ended, as (input row, beam, score)
    with the summed score of the end token (not yet divided by the length)."""

    rows: list[int] = field(default_factory=list)
    tokens: list[int] = field(default_factory=list)
    scores: list[float] = field(default_factory=list)
    ended: list[tuple[int, int, float]] = field(default_factory=list)


def next_beams(top_scores: list[list[float]], top_index: list[list[int]], width: int, k: int,
               end_token: int, fill_token: int, open_rows: list[bool]) -> BeamStep:
    """Pick the next `k` beams per input row from its `2k` best (beam * width + token)
    candidates, best first (`top_scores`, `top_index`: `topk` of the summed scores as lists).
    Closed rows keep only dead beams; nothing ends in them."""
    step = BeamStep()
    for b, (scores, indices) in enumerate(zip(top_scores, top_index)):
        chosen = 0
        for rank, (score, index) in enumerate(zip(scores, indices)):
            row, token = b * k + index // width, index % width
            if token == end_token:
                if rank < k and open_rows[b] and score > NEG_INF:
                    step.ended.append((b, row, score))
                continue
            if chosen < k:
                step.rows.append(row)
                step.tokens.append(token)
                step.scores.append(score if open_rows[b] else NEG_INF)
                chosen += 1
        for _ in range(chosen, k):  # a row with fewer live candidates, or a closed one
            step.rows.append(b * k)
            step.tokens.append(fill_token)
            step.scores.append(NEG_INF)
    return step
