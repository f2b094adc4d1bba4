"""A MiniLM NLU directory on disk: how it is written and read back.

    model_card.json        kind `dialog-agent-minilm-nlu`, how it was trained, its metrics
    config.json            the PointerConfig (decoder shape, verb ids, encoder layers used)
    decoder.safetensors    the decoder weights (the encoder comes from the pinned wheel)
"""
from __future__ import annotations

import json
from pathlib import Path

import torch

from dialog_agent.nlu.errors import CheckpointError
from dialog_agent.nlu.minilm import dense
from dialog_agent.nlu.minilm.encoder import EncoderError, MiniLmEncoder
from dialog_agent.nlu.minilm.model import MiniLmNLU
from dialog_agent.nlu.minilm.pointer import PointerConfig, PointerDecoder
from dialog_agent.nlu.precision import DEFAULT_ENCODER_PRECISION, PrecisionError, check_precision

CARD_KIND = "dialog-agent-minilm-nlu"
CARD_FILE = "model_card.json"
CONFIG_FILE = "config.json"
WEIGHTS_FILE = "decoder.safetensors"


def save_model(decoder: PointerDecoder, card: dict, out_dir: Path) -> None:
    """Write the three files (weights last, via a temporary name)."""
    from safetensors.torch import save_file

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / CONFIG_FILE).write_text(json.dumps(decoder.config.to_dict(), indent=2) + "\n", encoding="utf-8")
    card = {"kind": CARD_KIND, **card}
    (out_dir / CARD_FILE).write_text(json.dumps(card, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    state = {k: v.detach().to(torch.float16).contiguous().clone() for k, v in decoder.state_dict().items()}
    tmp = out_dir / (WEIGHTS_FILE + ".tmp")
    save_file(state, str(tmp), metadata={"format": "pt"})
    tmp.replace(out_dir / WEIGHTS_FILE)


def is_minilm_dir(model_dir: Path) -> bool:
    """True when `model_dir` holds a card of this kind (so `load_nlu` can pick the loader)."""
    try:
        card = json.loads((Path(model_dir) / CARD_FILE).read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError, UnicodeDecodeError):
        return False
    return isinstance(card, dict) and card.get("kind") == CARD_KIND


def load_decoder(model_dir: Path) -> tuple[PointerDecoder, dict]:
    """The decoder (fp32) and card of a model directory (raises CheckpointError)."""
    from safetensors import SafetensorError
    from safetensors.torch import load_file

    model_dir = Path(model_dir)
    for name in (CARD_FILE, CONFIG_FILE, WEIGHTS_FILE):
        if not (model_dir / name).is_file():
            raise CheckpointError(f"{model_dir} lacks {name}: incomplete MiniLM NLU directory")
    try:
        card = json.loads((model_dir / CARD_FILE).read_text(encoding="utf-8"))
        raw = json.loads((model_dir / CONFIG_FILE).read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise CheckpointError(f"{model_dir}: card or config is not valid JSON ({error})") from None
    if card.get("kind") != CARD_KIND:
        raise CheckpointError(f"{model_dir / CARD_FILE}: kind is {card.get('kind')!r}, expected {CARD_KIND!r}")
    try:
        config = PointerConfig(**raw)
    except TypeError as error:
        raise CheckpointError(f"{model_dir / CONFIG_FILE}: not a pointer decoder config ({error})") from None
    decoder = PointerDecoder(config)
    try:
        state = load_file(str(model_dir / WEIGHTS_FILE))
    except (SafetensorError, OSError) as error:
        raise CheckpointError(f"{model_dir / WEIGHTS_FILE}: unreadable safetensors ({error})") from None
    try:
        decoder.load_state_dict({k: v.float() for k, v in state.items()})
    except RuntimeError as error:
        raise CheckpointError(f"{model_dir / WEIGHTS_FILE}: weights do not fit {CONFIG_FILE} ({str(error)[:120]})") from None
    return decoder.eval(), card


def encoder_precision(card: dict, precision: str | None = None) -> str:
    """`precision` if given, else the card's `encoder_precision`, else the default: int8, or
    fp32 on a torch without int8 kernels (`dense.int8_available`). Raises CheckpointError for
    a name `precision.PRECISIONS` lacks, or int8 asked for where it cannot run."""
    chosen = precision if precision is not None else card.get("encoder_precision")
    if chosen is None:
        return DEFAULT_ENCODER_PRECISION if dense.int8_available() else "fp32"
    try:
        check_precision(chosen)
    except PrecisionError as error:
        raise CheckpointError(f"encoder {error}") from None
    if chosen == "int8" and not dense.int8_available():
        raise CheckpointError("encoder precision int8 needs torch's quantized CPU kernels, which this torch "
                              "lacks: use --encoder-precision fp32")
    return chosen


def load_minilm_nlu(model_dir: Path, encoder: MiniLmEncoder | None = None,
                    precision: str | None = None) -> MiniLmNLU:
    """A MiniLM NLU directory plus the verified encoder of the pinned wheel, its linear layers
    in `precision` (None: `encoder_precision(card)`; ignored when `encoder` is given)."""
    decoder, card = load_decoder(model_dir)
    layers = tuple(card.get("encoder_layers", (-1,)))
    if encoder is None:
        chosen = encoder_precision(card, precision)
        try:
            encoder = MiniLmEncoder.from_files(layers=layers, precision=chosen)
        except EncoderError as error:
            raise CheckpointError(str(error)) from None
    return MiniLmNLU(encoder, decoder, card)
