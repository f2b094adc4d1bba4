"""An NLU checkpoint directory: what it holds and how it is read and written.

    config.json        the T5Config (HF format)
    model.safetensors  the weights (safetensors only: never unpickled); fp16 or fp32
    spiece.model       the SentencePiece vocabulary (T5 ids: pad 0, eos 1, unk 2)
    model_card.json    kind, what the model writes (meaning or target), data, options, metrics

The same directory loads with `T5ForConditionalGeneration.from_pretrained`, but we read it
ourselves so that a half-written or foreign directory gets a one-line error instead of a
traceback, and fp16 weights become fp32 (CPU kernels are fast in fp32, slow in fp16).
"""
from __future__ import annotations

import json
from pathlib import Path

CARD_FILE = "model_card.json"
CONFIG_FILE = "config.json"
WEIGHTS_FILE = "model.safetensors"
CARD_KIND = "dialog-agent-t5-nlu"
TIED_KEYS = ("encoder.embed_tokens.weight", "decoder.embed_tokens.weight", "lm_head.weight")


class CheckpointError(ValueError):
    """A model directory that is missing, incomplete, or not an NLU checkpoint."""


def read_card(model_dir: Path) -> dict:
    model_dir = Path(model_dir)
    if not model_dir.exists():
        raise CheckpointError(f"model directory {model_dir} does not exist")
    if not model_dir.is_dir():
        raise CheckpointError(f"{model_dir} is not a directory (expected an NLU checkpoint directory)")
    card_path = model_dir / CARD_FILE
    if not card_path.is_file():
        raise CheckpointError(f"{model_dir} holds no {CARD_FILE}: not a dialog-agent NLU checkpoint")
    try:
        card = json.loads(card_path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise CheckpointError(f"{card_path}: not valid JSON ({error})") from None
    if not isinstance(card, dict) or card.get("kind") != CARD_KIND:
        kind = card.get("kind") if isinstance(card, dict) else type(card).__name__
        raise CheckpointError(f"{card_path}: kind is {kind!r}, expected {CARD_KIND!r}")
    if card.get("target_field") not in ("meaning", "target"):
        raise CheckpointError(f"{card_path}: target_field must be 'meaning' or 'target'")
    if card.get("model_input", "full") not in ("full", "no-labels"):
        raise CheckpointError(f"{card_path}: model_input must be 'full' or 'no-labels'")
    for name in (CONFIG_FILE, WEIGHTS_FILE, "spiece.model"):
        if not (model_dir / name).is_file():
            raise CheckpointError(f"{model_dir} lacks {name}: incomplete NLU checkpoint")
    return card


def load_t5(model_dir: Path):
    """Build the T5 model of `model_dir` with fp32 weights from its safetensors file."""
    import torch
    from safetensors import SafetensorError
    from safetensors.torch import load_file
    from transformers import T5Config, T5ForConditionalGeneration

    model_dir = Path(model_dir)
    try:
        raw = json.loads((model_dir / CONFIG_FILE).read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise CheckpointError(f"{model_dir / CONFIG_FILE}: not valid JSON ({error})") from None
    if raw.get("model_type") != "t5":
        raise CheckpointError(
            f"{model_dir / CONFIG_FILE}: model_type is {raw.get('model_type')!r}, expected 't5'"
        )
    config = T5Config.from_dict(raw)
    try:
        state = load_file(str(model_dir / WEIGHTS_FILE))
    except (SafetensorError, OSError) as error:
        raise CheckpointError(f"{model_dir / WEIGHTS_FILE}: unreadable safetensors ({error})") from None
    model = T5ForConditionalGeneration(config)
    state = {key: value.to(torch.float32) for key, value in state.items()}
    missing, unexpected = model.load_state_dict(state, strict=False)
    missing = [key for key in missing if key not in TIED_KEYS]
    if missing or unexpected:
        detail = f"missing {missing[:3]}" if missing else f"unexpected {unexpected[:3]}"
        raise CheckpointError(f"{model_dir / WEIGHTS_FILE}: weights do not fit config.json ({detail})")
    model.tie_weights()
    return model.eval()


def save_checkpoint(model, tokenizer_file: Path, card: dict, out_dir: Path, *, fp16: bool = False) -> None:
    """Write the four files; weights are written to a temporary name and renamed last."""
    import shutil

    import torch
    from safetensors.torch import save_file

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    dtype = torch.float16 if fp16 else torch.float32
    state = {
        key: value.detach().to("cpu", dtype).contiguous().clone()
        for key, value in model.state_dict().items()
        if key not in TIED_KEYS
    }
    tmp = out_dir / (WEIGHTS_FILE + ".tmp")
    save_file(state, str(tmp), metadata={"format": "pt"})
    model.config.to_json_file(str(out_dir / CONFIG_FILE))
    if Path(tokenizer_file).resolve() != (out_dir / "spiece.model").resolve():
        shutil.copyfile(tokenizer_file, out_dir / "spiece.model")
    card = {"kind": CARD_KIND, **card, "weights_dtype": "float16" if fp16 else "float32"}
    (out_dir / CARD_FILE).write_text(json.dumps(card, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    tmp.replace(out_dir / WEIGHTS_FILE)
