"""The scratch T5 NLU at run time: a compact T5 trained from scratch (or a fine-tuned
pretrained T5), its SentencePiece tokenizer and the fast span-constrained decoder.

The alternative to the default MiniLM NLU; the picking of a hypothesis is `RankedNLU`'s.
"""
from __future__ import annotations

from pathlib import Path
from typing import Sequence

from dialog_agent.nlu.beam import Hypothesis, ScoredText
from dialog_agent.nlu.errors import CheckpointError
from dialog_agent.nlu.ranking import RankedNLU, ranking_options
from dialog_agent.nlu.t5.checkpoint import load_t5, read_card
from dialog_agent.nlu.t5.encoding import SPIECE_FILE, Tokenizer, model_text_to_output


class T5NLU(RankedNLU):
    """A loaded checkpoint plus its tokenizer and fast decoder."""

    def __init__(self, model, tokenizer: Tokenizer, card: dict, *, max_source_tokens: int = 128,
                 max_output_tokens: int | None = None, span_constrained: bool | None = None,
                 length_penalty: float | None = None, fit_checks: bool | None = None) -> None:
        from dialog_agent.nlu.t5.constraints import SpanVocabulary
        from dialog_agent.nlu.t5.fast_decode import FastT5Decoder

        target_field = card.get("target_field", "meaning")
        super().__init__(
            card, target_field=target_field, model_input=card.get("model_input", "full"),
            length_penalty=float(card.get("length_penalty", 1.0) if length_penalty is None else length_penalty),
            # Re-rank beam hypotheses by how they fit the utterance (meaning models only).
            fit_checks=target_field == "meaning" if fit_checks is None else fit_checks,
            ranking=ranking_options(card))
        self.model = model.eval()
        self.tokenizer = tokenizer
        self.max_source_tokens = max_source_tokens
        if span_constrained is None:
            span_constrained = card.get("decoding", "span-constrained") == "span-constrained"
        vocab = SpanVocabulary(tokenizer) if span_constrained and self.target_field == "meaning" else None
        self.span_vocabulary = vocab if vocab is not None and vocab.valid else None
        default_out = 64 if self.target_field == "target" else 32
        self.decoder = FastT5Decoder(model, max_length=max_output_tokens or default_out)

    # -- raw model output --------------------------------------------------------------
    def _beams(self, normalized: Sequence[str], num_beams: int, batch_size: int,
               utterances: Sequence[str] | None = None) -> tuple[list[int], list[list[Hypothesis]]]:
        """Per source: how many tokens the encoder read, and its beam hypotheses, best first,
        their output ids each ending with eos (the decoder steps it took)."""
        import torch

        from dialog_agent.nlu.t5.constraints import SpanConstraint
        from dialog_agent.nlu.t5.encoding import EOS_ID

        ids = self.tokenizer.encode(normalized, max_length=self.max_source_tokens)
        order = sorted(range(len(ids)), key=lambda i: len(ids[i]))
        results: list[list[Hypothesis]] = [[] for _ in ids]
        for start in range(0, len(order), batch_size):
            chunk = order[start : start + batch_size]
            width = max(len(ids[i]) for i in chunk)
            input_ids = torch.zeros((len(chunk), width), dtype=torch.long)
            mask = torch.zeros((len(chunk), width), dtype=torch.long)
            for row, i in enumerate(chunk):
                input_ids[row, : len(ids[i])] = torch.tensor(ids[i])
                mask[row, : len(ids[i])] = 1
            constraints = None
            if self.span_vocabulary is not None and utterances is not None:
                constraints = [SpanConstraint(self.span_vocabulary, utterances[i]) for i in chunk]
            hyps = self.decoder.beam(input_ids, mask, num_beams=num_beams, constraints=constraints,
                                     length_penalty=self.length_penalty)
            for row, i in enumerate(chunk):
                results[i] = [Hypothesis(list(h.tokens) + [EOS_ID], h.score) for h in hyps[row]]
        return [len(row) for row in ids], results

    def _hypotheses(self, normalized: Sequence[str], num_beams: int, batch_size: int,
                    utterances: Sequence[str] | None = None) -> list[list[ScoredText]]:
        _, beams = self._beams(normalized, num_beams, batch_size, utterances)
        return [[ScoredText(model_text_to_output(self.tokenizer.decode(h.tokens)), h.score) for h in row]
                for row in beams]

    def parameter_count(self) -> int:
        """Weights this NLU runs on per request (all of them, encoder and decoder)."""
        return sum(p.numel() for p in self.model.parameters())


def load_t5_nlu(directory: Path) -> T5NLU:
    """The T5 NLU of a checkpoint directory (raises CheckpointError)."""
    card = read_card(directory)
    model = load_t5(directory)
    try:
        tokenizer = Tokenizer(directory / SPIECE_FILE)
    except (ValueError, RuntimeError, OSError) as error:
        raise CheckpointError(f"{directory / SPIECE_FILE}: unusable tokenizer ({error})") from None
    return T5NLU(model, tokenizer, card)
