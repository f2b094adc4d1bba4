"""Span-constrained beam search over the pointer decoder (one encoder pass per batch, numpy)."""
from __future__ import annotations

import numpy as np

from dialog_agent.nlu.beam import NEG_INF, Hypothesis, next_beams
from dialog_agent.nlu.minilm.ops import FLOAT
from dialog_agent.nlu.minilm.pointer_config import END, START
from dialog_agent.nlu.minilm.pointer_runtime import PointerRuntime
from dialog_agent.nlu.minilm.spans import SpanRule


def _top(total: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Per row the `count` largest values and their indices, largest first, equal values in
    index order (a stable sort: a few hundred candidates per row)."""
    index = np.argsort(-total, axis=1, kind="stable")[:, :count]
    return np.take_along_axis(total, index, axis=1), index


def beam_search(decoder: PointerRuntime, features: np.ndarray, mask: np.ndarray, rules: list[SpanRule],
                num_beams: int = 4, length_penalty: float = 1.0) -> list[list[Hypothesis]]:
    """Per row, up to `num_beams` finished hypotheses (output ids after START, ending with
    END), best first."""
    k = max(1, num_beams)
    batch, length = mask.shape
    copyable = np.array([[rule.view.is_piece(j) for j in range(length)] for rule in rules], dtype=bool)
    state = decoder.encode(features, mask, copyable.reshape(mask.shape))
    width = decoder.config.fixed + length  # the output ids: fixed ones, then one per piece
    caches: list[list] = [[] for _ in decoder.blocks]
    tokens = np.full(batch * k, START, dtype=np.int64)
    scores = np.full((batch, k), NEG_INF, dtype=FLOAT)
    scores[:, 0] = 0.0
    histories: list[list[int]] = [[] for _ in range(batch * k)]
    finished: list[list[Hypothesis]] = [[] for _ in range(batch)]
    open_rows = [True] * batch
    for position in range(decoder.config.max_length):
        logp = decoder.step(tokens, position, state, caches, beams=k)
        live = scores.reshape(-1).tolist()
        flat = [row * width + token for row in range(batch * k)
                if open_rows[row // k] and live[row] > NEG_INF  # dead beams hold filler tokens
                for token in rules[row // k].allowed(histories[row])]
        allowed = np.full(batch * k * width, NEG_INF, dtype=FLOAT)
        allowed[np.array(flat, dtype=np.int64)] = 0.0  # one call for all rows
        total = (scores.reshape(-1, 1) + logp + allowed.reshape(batch * k, width)).reshape(batch, k * width)
        top_scores, top_index = _top(total, 2 * k)
        step = next_beams(top_scores.tolist(), top_index.tolist(), width, k, END, END, open_rows)
        for b, row, score in step.ended:
            finished[b].append(Hypothesis(histories[row] + [END], score / (position + 1) ** length_penalty))
        for b in range(batch):
            if len(finished[b]) >= k:
                open_rows[b] = False
        if not any(open_rows):
            break
        index = np.array(step.rows, dtype=np.int64)
        tokens = np.array(step.tokens, dtype=np.int64)
        scores = np.array(step.scores, dtype=FLOAT).reshape(batch, k)
        histories = [histories[r] + [t] for r, t in zip(step.rows, step.tokens)]
        for cache in caches:
            cache[:] = [c[index] for c in cache]
    return [sorted(row, key=lambda h: h.score, reverse=True)[:k] for row in finished]
