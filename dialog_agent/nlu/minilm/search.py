"""Span-constrained beam search over the pointer decoder (one encoder pass per batch)."""
from __future__ import annotations

import torch

from dialog_agent.nlu.beam import NEG_INF, Hypothesis, next_beams
from dialog_agent.nlu.minilm.pointer import END, START, PointerDecoder
from dialog_agent.nlu.minilm.spans import SpanRule


def beam_search(decoder: PointerDecoder, features: torch.Tensor, mask: torch.Tensor, rules: list[SpanRule],
                num_beams: int = 4, length_penalty: float = 1.0) -> list[list[Hypothesis]]:
    """Per row, up to `num_beams` finished hypotheses (output ids after START, ending with
    END), best first."""
    k = max(1, num_beams)
    batch = features.shape[0]
    copyable = torch.tensor([[rule.view.is_piece(j) for j in range(mask.shape[1])] for rule in rules],
                            dtype=torch.bool).view(mask.shape)
    state = decoder.expand(decoder.encode(features, mask, copyable), k)
    width = decoder.config.fixed + features.shape[1]  # the output ids: fixed ones, then one per piece
    caches = [[] for _ in decoder.blocks]
    tokens = torch.full((batch * k,), START, dtype=torch.long)
    scores = torch.full((batch, k), NEG_INF)
    scores[:, 0] = 0.0
    histories: list[list[int]] = [[] for _ in range(batch * k)]
    finished: list[list[Hypothesis]] = [[] for _ in range(batch)]
    open_rows = [True] * batch
    for position in range(decoder.config.max_length):
        logp = decoder.step(tokens, position, state, caches)
        live = scores.view(-1).tolist()
        flat = [row * width + token for row in range(batch * k)
                if open_rows[row // k] and live[row] > NEG_INF  # dead beams hold filler tokens
                for token in rules[row // k].allowed(histories[row])]
        allowed = torch.full((batch * k * width,), NEG_INF)
        allowed[torch.tensor(flat, dtype=torch.long)] = 0.0  # one call for all rows
        allowed = allowed.view(batch * k, width)
        total = (scores.view(-1, 1) + logp + allowed).view(batch, k * width)
        top_scores, top_index = total.topk(2 * k, dim=1)
        step = next_beams(top_scores.tolist(), top_index.tolist(), width, k, END, END, open_rows)
        for b, row, score in step.ended:
            finished[b].append(Hypothesis(histories[row] + [END], score / (position + 1) ** length_penalty))
        for b in range(batch):
            if len(finished[b]) >= k:
                open_rows[b] = False
        if not any(open_rows):
            break
        index, tokens = torch.tensor([step.rows, step.tokens]).unbind(0)  # one tensor call for both
        scores = torch.tensor(step.scores).view(batch, k)
        histories = [histories[r] + [t] for r, t in zip(step.rows, step.tokens)]
        for cache in caches:
            cache[:] = [c.index_select(0, index) for c in cache]
    return [sorted(row, key=lambda h: h.score, reverse=True)[:k] for row in finished]
