"""What the T5 model reads and writes as token ids, and the text form of what it writes.

The model reads a normalized source (`nlu.model_input`) and writes the meaning with `#` split off its hint noun
(`carry # apple`), so that "apple" after `#` is the same token as "apple" in the utterance and
the model can copy nouns it never saw after a `#`.

Token ids follow the T5 convention (pad 0 = decoder start, eos 1, unk 2), both for our own
SentencePiece vocabularies and for the pretrained T5 ones, so one tokenizer class serves both.
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Sequence


PAD_ID = 0
EOS_ID = 1
UNK_ID = 2
SPIECE_FILE = "spiece.model"

_HASH_GLUED = re.compile(r"#(?=[^\s,])")
_HASH_SPACED = re.compile(r"#\s+(?=[^\s,])")


def output_to_model_text(text: str) -> str:
    """`carry #apple` -> `carry # apple` (what the decoder is trained to write)."""
    return _HASH_GLUED.sub("# ", text.strip())


def model_text_to_output(text: str) -> str:
    """Inverse of `output_to_model_text`: `carry # apple` -> `carry #apple`."""
    return _HASH_SPACED.sub("#", " ".join(text.split()))


class Tokenizer:
    """A SentencePiece model with T5 ids; `encode` appends eos like T5's tokenizer does."""

    def __init__(self, model_file: str | Path) -> None:
        import sentencepiece as spm

        self.path = Path(model_file)
        self.sp = spm.SentencePieceProcessor(model_file=str(self.path))
        if self.sp.pad_id() != PAD_ID or self.sp.eos_id() != EOS_ID:
            raise ValueError(
                f"{self.path}: SentencePiece model must use pad id {PAD_ID} and eos id {EOS_ID} "
                f"(T5 convention), it has pad {self.sp.pad_id()} and eos {self.sp.eos_id()}"
            )

    @property
    def vocab_size(self) -> int:
        return self.sp.get_piece_size()

    def encode(self, texts: Sequence[str], max_length: int | None = None) -> list[list[int]]:
        ids = self.sp.encode(list(texts))
        if max_length is not None:
            ids = [row[: max_length - 1] for row in ids]
        return [row + [EOS_ID] for row in ids]

    def decode(self, ids: Sequence[int]) -> str:
        kept = []
        for token in ids:
            if token == EOS_ID:
                break
            if token != PAD_ID and token < self.vocab_size:
                kept.append(int(token))
        return self.sp.decode(kept)
