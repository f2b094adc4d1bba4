"""Training the scratch model's SentencePiece vocabulary on the training set itself.

Small (a couple of thousand pieces) because the domain is small, BPE (the unigram trainer of
sentencepiece 0.2 stalls at ~1,250 pieces on this corpus and splits even "yes" and "carry"
into odd fragments; BPE keeps frequent words whole), lower-cased input
(see `dialog_agent.nlu.t5.encoding`), every character of the training text covered and
`byte_fallback` on: a human request with a word or symbol we never generated still
tokenizes (into smaller pieces or bytes) instead of becoming `<unk>`.
"""
from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Iterable

from dialog_agent.nlu.t5.encoding import EOS_ID, PAD_ID, UNK_ID


def train_tokenizer(texts: Iterable[str], out_file: Path, vocab_size: int = 2000, seed: int = 0) -> Path:
    """Train a BPE SentencePiece model on `texts`; writes `out_file` (a .model file).

    Every text counts (no de-duplication): piece frequencies should be those the model sees."""
    import sentencepiece as spm

    out_file = Path(out_file)
    out_file.parent.mkdir(parents=True, exist_ok=True)
    lines = [" ".join(text.split()) for text in texts if text.strip()]
    with tempfile.TemporaryDirectory() as tmp:
        corpus = Path(tmp) / "corpus.txt"
        corpus.write_text("\n".join(lines) + "\n", encoding="utf-8")
        prefix = Path(tmp) / "spiece"
        # hard_vocab_limit off: a tiny corpus (tests) gets as many pieces as it supports.
        spm.SentencePieceTrainer.train(
            input=str(corpus),
            model_prefix=str(prefix),
            model_type="bpe",
            vocab_size=vocab_size,
            hard_vocab_limit=False,
            character_coverage=1.0,
            byte_fallback=True,
            split_digits=True,
            pad_id=PAD_ID,
            eos_id=EOS_ID,
            unk_id=UNK_ID,
            bos_id=-1,
            pad_piece="<pad>",
            eos_piece="</s>",
            unk_piece="<unk>",
            num_threads=2,
            minloglevel=2,
        )
        out_file.write_bytes(Path(str(prefix) + ".model").read_bytes())
    return out_file
