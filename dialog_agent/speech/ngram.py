"""An interpolated Kneser-Ney n-gram language model, written as ARPA text for pocketsphinx.

Why not pocketsphinx's own builder (`pocketsphinx.lm.ArpaBoLM`): it only knows a fixed
discount mass (half of every context's probability goes to the lower order by default),
so after "pour the cereal" a word the corpus never had there ("it's") is as likely as half
of what it had; Kneser-Ney gives a context with few different followers little back-off
mass and uses continuation counts for the lower orders. On requests generated from the
validation narrations it took WER from 11.5% (fixed mass 0.1) to 9.4% (docs/speech.md).
"""
from __future__ import annotations

import math
from collections import Counter
from typing import Iterable, TextIO

START, END = "<s>", "</s>"
Gram = tuple[str, ...]


def _counts(sentences: list[list[str]], order: int) -> list[Counter]:
    counts: list[Counter] = [Counter() for _ in range(order + 1)]
    for words in sentences:
        for n in range(1, order + 1):
            for i in range(len(words) - n + 1):
                counts[n][tuple(words[i:i + n])] += 1
    return counts


def _adjusted(counts: list[Counter], order: int) -> list[Counter]:
    """Raw counts for the highest order; for the lower ones, in how many different contexts
    a gram follows (its continuation count), raw where it starts a sentence."""
    adjusted: list[Counter] = [Counter() for _ in range(order + 1)]
    adjusted[order] = counts[order]
    for n in range(order - 1, 0, -1):
        for gram in counts[n + 1]:
            adjusted[n][gram[1:]] += 1
        for gram, count in counts[n].items():
            if gram[0] == START:
                adjusted[n][gram] = count
    adjusted[1].pop((START,), None)
    return adjusted


def _discount(counts: Counter) -> float:
    """Ney's estimate n1 / (n1 + 2 n2) from the counts of grams seen once and twice."""
    once = sum(1 for c in counts.values() if c == 1)
    twice = sum(1 for c in counts.values() if c == 2)
    return once / (once + 2 * twice) if once + twice else 0.5


class KneserNey:
    """Probabilities and back-off weights of every seen gram up to `order`."""

    def __init__(self, lines: Iterable[str], order: int = 3) -> None:
        sentences = [[START, *line.split(), END] for line in lines if line.split()]
        if not sentences:
            raise ValueError("a language model needs at least one sentence")
        self.order = order
        adjusted = _adjusted(_counts(sentences, order), order)
        self.prob: list[dict[Gram, float]] = [{} for _ in range(order + 1)]
        self.backoff: list[dict[Gram, float]] = [{} for _ in range(order + 1)]
        vocabulary = sorted({w for words in sentences for w in words} - {START})
        total, discount = sum(adjusted[1].values()), _discount(adjusted[1])
        uniform = discount * len(adjusted[1]) / total / len(vocabulary)
        for word in vocabulary:
            self.prob[1][(word,)] = max(adjusted[1].get((word,), 0) - discount, 0) / total + uniform
        for n in range(2, order + 1):
            self._order(n, adjusted[n], _discount(adjusted[n]))

    def _order(self, n: int, counts: Counter, discount: float) -> None:
        totals: Counter = Counter()
        types: Counter = Counter()
        for gram, count in counts.items():
            totals[gram[:-1]] += count
            types[gram[:-1]] += 1
        for context, total in totals.items():
            self.backoff[n - 1][context] = discount * types[context] / total
        for gram, count in counts.items():
            context = gram[:-1]
            self.prob[n][gram] = ((count - discount) / totals[context]
                                  + self.backoff[n - 1][context] * self.lower(gram[1:]))

    def lower(self, gram: Gram) -> float:
        """P(last word | the words before it), backing off as the ARPA format does."""
        if gram in self.prob[len(gram)]:
            return self.prob[len(gram)][gram]
        return self.backoff[len(gram) - 1].get(gram[:-1], 1.0) * self.lower(gram[1:])

    def write_arpa(self, handle: TextIO) -> None:
        handle.write("\\data\\\n")
        handle.write(f"ngram 1={len(self.prob[1]) + 1}\n")  # + <s>, which is never predicted
        for n in range(2, self.order + 1):
            handle.write(f"ngram {n}={len(self.prob[n])}\n")
        for n in range(1, self.order + 1):
            handle.write(f"\n\\{n}-grams:\n")
            if n == 1:
                handle.write(f"-99.0000 {START} {math.log10(self.backoff[1].get((START,), 1.0)):.4f}\n")
            for gram in sorted(self.prob[n]):
                weight = self.backoff[n].get(gram) if n < self.order else None
                tail = f" {math.log10(weight):.4f}" if weight else ""
                handle.write(f"{math.log10(self.prob[n][gram]):.4f} {' '.join(gram)}{tail}\n")
        handle.write("\n\\end\\\n")
