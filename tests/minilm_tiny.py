"""A tiny random BERT + WordPiece tokenizer laid out like the MiniLM wheel's model folder.

The tests of the MiniLM NLU must not need the 90 MB wheel: they build this instead (same
file names, same tokenizer pipeline: BERT normalizer lower-cases, BERT pre-tokenizer,
[CLS] A [SEP] B [SEP]), so the loader, the hash check, the pointer decoder and training
run exactly as they do on the real encoder.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Iterable

from tests.nlu_tiny_data import tiny_samples


def _words() -> list[str]:
    from dialog_agent.nlu_io import parse_source

    words: set[str] = set()
    for row in tiny_samples():
        words.update(parse_source(row["source"]).utterance.lower().split())
    return sorted(words | {"yes", "no"})


def write_tiny_encoder(directory: Path, hidden: int = 32, words: Iterable[str] = (),
                       max_positions: int = 64) -> Path:
    """DIR/{config.json, model.safetensors, tokenizer.json}; returns DIR. `words`: more whole
    words for the vocabulary (another domain's dataset), beside the tiny set's."""
    import torch
    from safetensors.torch import save_file
    from tokenizers import Tokenizer, models, normalizers, pre_tokenizers, processors
    from transformers import BertConfig, BertModel

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    vocab = ["[PAD]", "[UNK]", "[CLS]", "[SEP]", "[MASK]"] + sorted(set(_words()) | set(words)) + [f"##{c}" for c in "abcdefghijklmnopqrstuvwxyz"]
    vocab += list("abcdefghijklmnopqrstuvwxyz?,.'!")
    ids = {piece: i for i, piece in enumerate(dict.fromkeys(vocab))}
    tokenizer = Tokenizer(models.WordPiece(ids, unk_token="[UNK]"))
    tokenizer.normalizer = normalizers.BertNormalizer(lowercase=True)
    tokenizer.pre_tokenizer = pre_tokenizers.BertPreTokenizer()
    tokenizer.post_processor = processors.TemplateProcessing(
        single="[CLS] $A [SEP]", pair="[CLS] $A [SEP] $B:1 [SEP]:1",
        special_tokens=[("[CLS]", ids["[CLS]"]), ("[SEP]", ids["[SEP]"])],
    )
    tokenizer.save(str(directory / "tokenizer.json"))
    config = BertConfig(vocab_size=len(ids), hidden_size=hidden, num_hidden_layers=2, num_attention_heads=2,
                        intermediate_size=2 * hidden, max_position_embeddings=max_positions)
    torch.manual_seed(0)
    model = BertModel(config, add_pooling_layer=False)
    state = {k: v.contiguous() for k, v in model.state_dict().items()}
    save_file(state, str(directory / "model.safetensors"))
    raw = config.to_dict()
    (directory / "config.json").write_text(json.dumps(raw), encoding="utf-8")
    return directory
