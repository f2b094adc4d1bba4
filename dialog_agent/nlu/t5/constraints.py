"""Span-constrained decoding: every argument of the meaning is a span of what the user said.

DESIGN §3 defines an argument as "a noun phrase as the user said it", and the generated data
holds to it (100% of the 60k training arguments are contiguous word spans of the
utterance). A small model trained from scratch learns the *choice* of span well long before
it learns to *copy* it reliably ("put washing washing up liquid", "carry book" for "measuring
drum"). So the decoder is only offered tokens that keep the output a valid meaning prefix:

    VERB [# [SPAN]] [, [# [SPAN]]]      with SPAN = consecutive utterance tokens that start
                                        at a word start and end at a word end

The verb is one of the verb classes (a token trie over their spellings), `#` at most once, at most two arguments, and not the same span twice (5 of 8,983 two-argument
training calls repeat a span; "pour glass, glass" is a copying slip). The model's probabilities are kept as they are (masked,
not renormalised), so beam scores still compare hypotheses by the model's own belief.
"""
from __future__ import annotations

import torch

from dialog_agent.nlu.t5.encoding import EOS_ID, Tokenizer


class SpanVocabulary:
    """Token classes of one tokenizer, computed once."""

    def __init__(self, tokenizer: Tokenizer) -> None:
        sp = tokenizer.sp
        self.tokenizer = tokenizer
        size = sp.get_piece_size()
        pieces = [sp.id_to_piece(i) for i in range(size)]
        self.bare_space = sp.piece_to_id("▁")
        self.hash = sp.piece_to_id("▁#")
        self.hash_comma = sp.piece_to_id("▁#,")
        self.comma = sp.piece_to_id(",")
        unk = sp.unk_id()
        self.special = {self.hash, self.hash_comma, self.comma} - {unk}
        self.word_start = [p.startswith("▁") for p in pieces]
        self.punctuation = [self._is_punctuation(sp, i, p) for i, p in enumerate(pieces)]
        continuation = torch.zeros(size, dtype=torch.bool)
        for i, piece in enumerate(pieces):
            if not piece.startswith("▁") and i not in self.special and not sp.is_control(i):
                continuation[i] = True
        self.verb_continuation_mask = continuation
        self.verb_continuation = continuation.tolist()  # fast per-token lookups
        self.size = size
        self.valid = self.hash != unk and self.comma != unk
        self._verb_trie()

    def _verb_trie(self) -> None:
        """Token sequences of the verb classes: prefix -> next tokens, and the complete ones."""
        from dialog_agent.nlu_io import verb_classes

        self.verb_next: dict[tuple[int, ...], set[int]] = {}
        self.verb_complete: set[tuple[int, ...]] = set()
        for verb in verb_classes():
            tokens = tuple(self.tokenizer.sp.encode(verb))
            if any(not self.verb_continuation[t] for t in tokens[1:]):
                continue  # would not read back as one word: leave it to the grammar check
            for n in range(len(tokens)):
                self.verb_next.setdefault(tokens[:n], set()).add(tokens[n])
            self.verb_complete.add(tokens)
        self._verb_rows: dict[int, torch.Tensor] = {}

    @staticmethod
    def _is_punctuation(sp, index: int, piece: str) -> bool:
        """A piece without letters or digits; a byte piece (`<0x21>`) by the byte it stands for."""
        if sp.is_byte(index):
            value = int(piece[3:-1], 16)
            return value < 0x80 and not chr(value).isalnum()
        return not any(ch.isalnum() for ch in piece.replace("▁", ""))

    def verb_row(self, vocab_size: int) -> torch.Tensor:
        """Additive mask row allowing only verb continuations (cached per model vocab size)."""
        row = self._verb_rows.get(vocab_size)
        if row is None:
            row = torch.full((vocab_size,), float("-inf"))
            row[: self.size][self.verb_continuation_mask] = 0.0
            self._verb_rows[vocab_size] = row
        return row


class SpanConstraint:
    """Allowed next tokens for one utterance, as a function of the tokens written so far."""

    def __init__(self, vocab: SpanVocabulary, utterance: str) -> None:
        self.vocab = vocab
        self.utterance = vocab.tokenizer.sp.encode(utterance.lower())
        u = self.utterance
        # A word starts at a '▁' piece: one with letters, or a bare '▁' before letters.
        self.starts = [
            j for j, tok in enumerate(u)
            if vocab.word_start[tok] and (not vocab.punctuation[tok] or (vocab.bare_space == tok and j + 1 < len(u)
                                                                          and not vocab.punctuation[u[j + 1]]))
        ]
        self.start_tokens = sorted({u[j] for j in self.starts})

    def _ends_word(self, last: int) -> bool:
        nxt = last + 1
        u = self.utterance
        return nxt >= len(u) or self.vocab.word_start[u[nxt]] or self.vocab.punctuation[u[nxt]]

    def allowed(self, written: list[int]) -> tuple[bool, set[int]] | None:
        """None when anything goes; else (any verb continuation allowed, allowed token ids)."""
        v = self.vocab
        if not written:
            return (False, set(v.verb_next[()])) if v.verb_next else None
        ids: set[int] = set()
        i = 1
        while i < len(written) and v.verb_continuation[written[i]]:
            i += 1
        if i == len(written):  # still in the verb: continue it or start the first argument
            prefix = tuple(written)
            if prefix not in v.verb_next and prefix not in v.verb_complete and v.verb_next:
                return True, ids  # not a known verb (a forced prefix): do not constrain further
            ids.update(v.verb_next.get(prefix, ()))
            if prefix in v.verb_complete or not v.verb_next:
                self._argument_start(ids, hash_used=False, first=True)
            return False, ids
        args_done, hash_used, current, current_hash, first = 0, False, [], False, []
        for token in written[i:]:
            if token == v.hash:
                hash_used, current_hash = True, True
            elif token == v.hash_comma:
                hash_used, args_done, current, current_hash = True, args_done + 1, [], False
            elif token == v.comma:
                first = current
                args_done, current, current_hash = args_done + 1, [], False
            else:
                current.append(token)
        if not current and not current_hash:
            self._argument_start(ids, hash_used, first=args_done == 0)
            return False, ids
        can_end = not current  # a bare '#'
        if current_hash and not current:
            ids.update(self.start_tokens)
        else:
            n = len(current)
            u = self.utterance
            for j in self.starts:
                if u[j : j + n] == current:
                    if j + n < len(u):
                        ids.add(u[j + n])
                    can_end = can_end or self._ends_word(j + n - 1)
        if current and current == first:  # "carry stove, stove": never an intended call
            can_end = False
        if can_end:
            ids.add(EOS_ID)
            if args_done == 0:
                ids.add(v.comma)
        return False, ids

    def _argument_start(self, ids: set[int], hash_used: bool, first: bool) -> None:
        v = self.vocab
        ids.update(self.start_tokens)
        if not hash_used:
            ids.add(v.hash)
            if first and v.hash_comma != v.tokenizer.sp.unk_id():
                ids.add(v.hash_comma)


def masks_for(constraints: list[SpanConstraint | None], histories: list[list[int]], vocab_size: int) -> torch.Tensor | None:
    """(rows, vocab) additive mask (0 allowed, -inf not), or None when no row is constrained."""
    decisions = [c.allowed(h) if c is not None else None for c, h in zip(constraints, histories)]
    if all(d is None for d in decisions):
        return None
    out = torch.full((len(decisions), vocab_size), float("-inf"))
    for row, decision in enumerate(decisions):
        if decision is None:
            out[row] = 0.0
            continue
        verb, ids = decision
        if verb:
            out[row] = constraints[row].vocab.verb_row(vocab_size)
        if ids:
            out[row, list(ids)] = 0.0
    return out
