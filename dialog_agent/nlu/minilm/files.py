"""A MiniLM NLU directory on disk: how it is written and read back.

    model_card.json        kind `dialog-agent-minilm-nlu`, how it was trained, its metrics,
                           and the sha256 of decoder.safetensors (`decoder.weights_sha256`)
    config.json            the PointerConfig (decoder shape, verb ids, encoder layers used)
    decoder.safetensors    the decoder weights (the encoder comes from the pinned wheel)

Every file is read through the bounded readers (a regular file, a size limit), the card
and config are validated against `schema.py`, the weights must have the card's sha256, and
their names and shapes are compared with the decoder's (`pointer_config.decoder_shapes`)
before anything is built from them: a foreign, damaged or hostile directory is one
CheckpointError line. Reading needs no torch (the weights become numpy arrays for
`pointer_runtime.PointerRuntime`); only `save_model`, which training calls, imports it.
"""
from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

from dialog_agent.bounded_io import BoundedReadError, load_json, read_bytes, read_text
from dialog_agent.nlu.errors import CheckpointError
from dialog_agent.nlu.minilm.encoder import EncoderError, MiniLmEncoder
from dialog_agent.nlu.minilm.model import MiniLmNLU
from dialog_agent.nlu.minilm.pointer_config import PointerConfig, decoder_shapes
from dialog_agent.nlu.minilm.pointer_runtime import PointerRuntime
from dialog_agent.nlu.minilm.schema import CARD_KIND, check_card, check_config, check_encoder_fit

if TYPE_CHECKING:
    import numpy as np

    from dialog_agent.nlu.minilm.pointer import PointerDecoder

CARD_FILE = "model_card.json"
CONFIG_FILE = "config.json"
WEIGHTS_FILE = "decoder.safetensors"
MAX_JSON_BYTES = 1 << 20  # a card or config is a few kB
MAX_WEIGHTS_BYTES = 64 << 20  # the shipped decoder is 4.6 MB
MAX_DECODER_PARAMETERS = 32_000_000  # what 64 MiB of fp16 holds

__all__ = ["CARD_KIND", "load_decoder", "read_checked", "load_minilm_nlu", "is_minilm_dir", "save_model"]


def save_model(decoder: PointerDecoder, card: dict, out_dir: Path) -> None:
    """Write the three files; the card records the weights' sha256, the weights go last
    via a temporary name."""
    import torch
    from safetensors.torch import save

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    state = {k: v.detach().to(torch.float16).contiguous().clone() for k, v in decoder.state_dict().items()}
    weights = save(state, metadata={"format": "pt"})
    (out_dir / CONFIG_FILE).write_text(json.dumps(decoder.config.to_dict(), indent=2) + "\n", encoding="utf-8")
    card = {"kind": CARD_KIND, **card,
            "decoder": {**card.get("decoder", {}), "weights_sha256": hashlib.sha256(weights).hexdigest()}}
    (out_dir / CARD_FILE).write_text(json.dumps(card, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    tmp = out_dir / (WEIGHTS_FILE + ".tmp")
    tmp.write_bytes(weights)
    tmp.replace(out_dir / WEIGHTS_FILE)


def _read_json(path: Path, what: str) -> Any:
    try:
        return load_json(read_text(path, MAX_JSON_BYTES, what))
    except BoundedReadError as error:
        raise CheckpointError(f"{path}: {error}") from None


def is_minilm_dir(model_dir: Path) -> bool:
    """True when `model_dir` holds a card of this kind (so `load_nlu` can pick the loader)."""
    try:
        card = _read_json(Path(model_dir) / CARD_FILE, CARD_FILE)
    except CheckpointError:
        return False
    return isinstance(card, dict) and card.get("kind") == CARD_KIND


def _read_weights(path: Path, sha256: str) -> dict[str, np.ndarray]:
    """The tensors of decoder.safetensors, whose bytes must have the card's sha256."""
    from safetensors import SafetensorError
    from safetensors.numpy import load

    try:
        data = read_bytes(path, MAX_WEIGHTS_BYTES, WEIGHTS_FILE)
    except BoundedReadError as error:
        raise CheckpointError(f"{path}: {error}") from None
    actual = hashlib.sha256(data).hexdigest()
    if actual != sha256:
        raise CheckpointError(f"{path}: sha256 {actual} is not the {sha256} of {CARD_FILE}: a damaged or "
                              "replaced file; refusing to load it")
    try:
        return load(data)
    except (SafetensorError, OSError, ValueError, RuntimeError, TypeError, KeyError) as error:
        raise CheckpointError(f"{path}: unreadable safetensors ({str(error)[:120]})") from None


def _check_shapes(config: PointerConfig, state: dict[str, np.ndarray], path: Path) -> None:
    """The weights are exactly the decoder's tensors, in a float type."""
    import numpy as np

    expected = decoder_shapes(config)
    size = sum(math.prod(shape) for shape in expected.values())
    if size > MAX_DECODER_PARAMETERS:
        raise CheckpointError(f"{path.parent / CONFIG_FILE}: describes {size} decoder weights; at most "
                              f"{MAX_DECODER_PARAMETERS} are accepted")
    missing = sorted(set(expected) - set(state))
    unexpected = sorted(set(state) - set(expected))
    if missing or unexpected:
        which = f"missing {missing[:3]}" if missing else f"unexpected {unexpected[:3]}"
        raise CheckpointError(f"{path}: weights do not fit {CONFIG_FILE} ({which})")
    for key, shape in expected.items():
        tensor = state[key]
        if tuple(tensor.shape) != shape or not np.issubdtype(tensor.dtype, np.floating):
            raise CheckpointError(f"{path}: weights do not fit {CONFIG_FILE} ({key}: {tensor.dtype} "
                                  f"{tuple(tensor.shape)}, expected a float {shape})")


def _read_directory(model_dir: Path):
    model_dir = Path(model_dir)
    if not model_dir.is_dir():
        raise CheckpointError(f"{model_dir} is not a directory (expected a MiniLM NLU directory)")
    for name in (CARD_FILE, CONFIG_FILE, WEIGHTS_FILE):
        if not (model_dir / name).exists():
            raise CheckpointError(f"{model_dir} lacks {name}: incomplete MiniLM NLU directory")
    card = _read_json(model_dir / CARD_FILE, CARD_FILE)
    card_doc = check_card(card, model_dir / CARD_FILE)
    config_doc = check_config(_read_json(model_dir / CONFIG_FILE, CONFIG_FILE), model_dir / CONFIG_FILE)
    return card, card_doc, config_doc


def read_checked(model_dir: Path) -> tuple[PointerConfig, dict[str, np.ndarray], dict]:
    """Everything a model directory holds, checked, before a decoder is built: its config,
    weights (the card's sha256, the config's names and shapes) and card (CheckpointError)."""
    model_dir = Path(model_dir)
    card, card_doc, config_doc = _read_directory(model_dir)
    config = PointerConfig(**config_doc.model_dump())
    state = _read_weights(model_dir / WEIGHTS_FILE, card_doc.decoder.weights_sha256)
    _check_shapes(config, state, model_dir / WEIGHTS_FILE)
    return config, state, card


def load_decoder(model_dir: Path) -> tuple[PointerRuntime, dict]:
    """The decoder (the numpy engine, float32) and card of a model directory (raises
    CheckpointError)."""
    config, state, card = read_checked(model_dir)
    return PointerRuntime(config, state), card


def load_minilm_nlu(model_dir: Path, encoder: MiniLmEncoder | None = None) -> MiniLmNLU:
    """A MiniLM NLU directory plus the verified encoder of the pinned wheel (or `encoder`)."""
    decoder, card = load_decoder(model_dir)
    card_doc = check_card(card, Path(model_dir) / CARD_FILE)
    layers = tuple(card_doc.encoder_layers)
    if encoder is None:
        try:
            encoder = MiniLmEncoder.from_files(layers=layers)
        except EncoderError as error:
            raise CheckpointError(str(error)) from None
    config_doc = check_config(decoder.config.to_dict(), Path(model_dir) / CONFIG_FILE)
    check_encoder_fit(card_doc, config_doc, encoder.bert.shape.hidden, encoder.bert.shape.layers,
                      Path(model_dir) / CARD_FILE)
    return MiniLmNLU(encoder, decoder, card)
