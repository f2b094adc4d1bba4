"""An NLU checkpoint directory: what it holds and how it is read and written.

    config.json        the T5Config (HF format)
    model.safetensors  the weights (safetensors only: never unpickled); fp16 or fp32
    spiece.model       the SentencePiece vocabulary (T5 ids: pad 0, eos 1, unk 2)
    model_card.json    kind, what the model writes (meaning or target), data, options, metrics

The same directory loads with `T5ForConditionalGeneration.from_pretrained`, but we read it
ourselves so that a half-written or foreign directory gets a one-line error instead of a
traceback, and fp16 weights become fp32 (CPU kernels are fast in fp32, slow in fp16).
The card and config.json are validated before anything is built (`T5ConfigDoc`: types, sane
bounds, a parameter budget), and the weight shapes are compared with the config on the
`meta` device, so a foreign or hostile directory never makes us allocate a giant model.
"""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from dialog_agent.bounded_io import BoundedReadError, load_json, read_text
from dialog_agent.nlu.errors import CheckpointError
from dialog_agent.schema_errors import first_problem

CARD_FILE = "model_card.json"
CONFIG_FILE = "config.json"
WEIGHTS_FILE = "model.safetensors"
CARD_KIND = "dialog-agent-t5-nlu"
TIED_KEYS = ("encoder.embed_tokens.weight", "decoder.embed_tokens.weight", "lm_head.weight")
MAX_JSON_BYTES = 1 << 20  # a card or config.json is a few kB
MAX_PARAMETERS = 2_000_000_000  # t5-large has 0.74e9; more would not fit a CPU run anyway
LENGTH_PENALTY_RANGE = (-10.0, 10.0)


class T5ConfigDoc(BaseModel):
    """The config.json fields that size the model, with bounds (other HF keys pass through)."""

    model_config = ConfigDict(strict=True, extra="allow")
    vocab_size: int = Field(ge=1, le=1_000_000, description="a whole number from 1 to 1000000")
    d_model: int = Field(ge=1, le=8192, description="a whole number from 1 to 8192")
    d_kv: int = Field(64, ge=1, le=1024, description="a whole number from 1 to 1024")
    d_ff: int = Field(ge=1, le=65536, description="a whole number from 1 to 65536")
    num_layers: int = Field(ge=1, le=128, description="a whole number from 1 to 128")
    num_decoder_layers: int | None = Field(None, ge=1, le=128,
                                           description="a whole number from 1 to 128")
    num_heads: int = Field(ge=1, le=256, description="a whole number from 1 to 256")
    relative_attention_num_buckets: int = Field(32, ge=1, le=4096,
                                                description="a whole number from 1 to 4096")
    relative_attention_max_distance: int = Field(128, ge=1, le=1_000_000,
                                                 description="a whole number from 1 to 1000000")
    dropout_rate: float = Field(0.1, ge=0.0, le=1.0, allow_inf_nan=False,
                                description="a number from 0 to 1")
    layer_norm_epsilon: float = Field(1e-6, gt=0.0, le=1.0, allow_inf_nan=False,
                                      description="a number > 0 and <= 1")
    feed_forward_proj: str = Field("relu", pattern=r"^(gated-)?[a-z_]{1,20}$",
                                   description="an activation such as relu or gated-gelu")
    tie_word_embeddings: bool = Field(True, description="true or false")
    pad_token_id: int = Field(0, ge=0, le=1_000_000, description="a token id")
    eos_token_id: int = Field(1, ge=0, le=1_000_000, description="a token id")
    decoder_start_token_id: int = Field(0, ge=0, le=1_000_000, description="a token id")

    def parameters(self) -> int:
        """About how many weights this config builds (to refuse absurd sizes up front)."""
        inner = self.num_heads * self.d_kv
        ff = self.d_model * self.d_ff * (3 if self.feed_forward_proj.startswith("gated-") else 2)
        decoder_layers = self.num_decoder_layers or self.num_layers
        embeddings = self.vocab_size * self.d_model * (1 if self.tie_word_embeddings else 2)
        return (embeddings + self.num_layers * (4 * self.d_model * inner + ff)
                + decoder_layers * (8 * self.d_model * inner + ff))


def _read_json(path: Path, what: str) -> Any:
    try:
        return load_json(read_text(path, MAX_JSON_BYTES, what))
    except BoundedReadError as error:
        raise CheckpointError(f"{path}: not valid JSON ({error})") from None


def check_config(raw: Any, path: Path) -> T5ConfigDoc:
    """config.json as a bounded T5 config, or a one-line CheckpointError naming the field."""
    if not isinstance(raw, dict):
        raise CheckpointError(f"{path}: expected a JSON object, got {type(raw).__name__}")
    if raw.get("model_type") != "t5":
        raise CheckpointError(
            f"{path}: model_type is {str(raw.get('model_type'))[:40]!r}, expected 't5'"
        )
    try:
        doc = T5ConfigDoc.model_validate(raw)
    except ValidationError as error:
        problem = first_problem(error, T5ConfigDoc, "config", "a JSON object")
        raise CheckpointError(f"{path}: {problem.field}: {problem.message}") from None
    if doc.parameters() > MAX_PARAMETERS:
        raise CheckpointError(
            f"{path}: the config describes about {doc.parameters() / 1e9:.1f} billion weights "
            f"(about {doc.parameters() * 4 / 2**30:.0f} GiB); at most {MAX_PARAMETERS / 1e9:.0f} "
            "billion are accepted"
        )
    for name in ("pad_token_id", "eos_token_id", "decoder_start_token_id"):
        if getattr(doc, name) >= doc.vocab_size:
            raise CheckpointError(f"{path}: {name}: expected an id below vocab_size {doc.vocab_size}")
    return doc


def read_card(model_dir: Path) -> dict:
    model_dir = Path(model_dir)
    if not model_dir.exists():
        raise CheckpointError(f"model directory {model_dir} does not exist")
    if not model_dir.is_dir():
        raise CheckpointError(f"{model_dir} is not a directory (expected an NLU checkpoint directory)")
    card_path = model_dir / CARD_FILE
    if not card_path.is_file():
        raise CheckpointError(f"{model_dir} holds no {CARD_FILE}: not a dialog-agent NLU checkpoint")
    card = _read_json(card_path, CARD_FILE)
    if not isinstance(card, dict) or card.get("kind") != CARD_KIND:
        kind = card.get("kind") if isinstance(card, dict) else type(card).__name__
        raise CheckpointError(f"{card_path}: kind is {str(kind)[:40]!r}, expected {CARD_KIND!r}")
    if card.get("target_field") not in ("meaning", "target"):
        raise CheckpointError(f"{card_path}: target_field must be 'meaning' or 'target'")
    if card.get("model_input", "full") not in ("full", "no-labels"):
        raise CheckpointError(f"{card_path}: model_input must be 'full' or 'no-labels'")
    penalty = card.get("length_penalty", 1.0)
    low, high = LENGTH_PENALTY_RANGE
    if (not isinstance(penalty, (int, float)) or isinstance(penalty, bool)
            or not math.isfinite(penalty) or not low <= penalty <= high):
        raise CheckpointError(f"{card_path}: length_penalty must be a number from {low:g} to "
                              f"{high:g}, got {str(penalty)[:40]!r}")
    if not isinstance(card.get("decoding", "span-constrained"), str):
        raise CheckpointError(f"{card_path}: decoding must be a string such as 'span-constrained'")
    for name in (CONFIG_FILE, WEIGHTS_FILE, "spiece.model"):
        if not (model_dir / name).is_file():
            raise CheckpointError(f"{model_dir} lacks {name}: incomplete NLU checkpoint")
    return card


def read_config(model_dir: Path):
    """The T5Config of `model_dir`, checked against its bounds and against the shapes of its
    weights (on the meta device), so that building the model is known to be safe."""
    from transformers import T5Config

    model_dir = Path(model_dir)
    config_path = model_dir / CONFIG_FILE
    raw = _read_json(config_path, CONFIG_FILE)
    check_config(raw, config_path)
    try:
        config = T5Config.from_dict(raw)
    except Exception as error:  # noqa: BLE001 (transformers' own checks raise several kinds)
        raise CheckpointError(f"{config_path}: not a usable T5 config ({_one_line(error)})") from None
    _check_shapes(config, model_dir / WEIGHTS_FILE)
    return config


def load_t5(model_dir: Path):
    """Build the T5 model of `model_dir` with fp32 weights from its safetensors file."""
    import torch
    from safetensors import SafetensorError
    from safetensors.torch import load_file
    from transformers import T5ForConditionalGeneration

    config = read_config(model_dir)
    weights = Path(model_dir) / WEIGHTS_FILE
    try:
        state = load_file(str(weights))
    except (SafetensorError, OSError) as error:
        raise CheckpointError(f"{weights}: unreadable safetensors ({error})") from None
    model = T5ForConditionalGeneration(config)
    state = {key: value.to(torch.float32) for key, value in state.items()}
    missing, unexpected = model.load_state_dict(state, strict=False)
    missing = [key for key in missing if key not in TIED_KEYS]
    if missing or unexpected:
        detail = f"missing {missing[:3]}" if missing else f"unexpected {unexpected[:3]}"
        raise CheckpointError(f"{weights}: weights do not fit config.json ({detail})")
    model.tie_weights()
    return model.eval()


def _one_line(error: BaseException, limit: int = 160) -> str:
    return " ".join(str(error).split())[:limit]


def _check_shapes(config, weights: Path) -> None:
    """Every tensor of the safetensors file has the shape the config gives it (compared on
    the `meta` device: nothing is allocated), and none the model needs is missing."""
    import torch
    from safetensors import SafetensorError, safe_open
    from transformers import T5ForConditionalGeneration

    try:
        with safe_open(str(weights), framework="pt") as handle:
            shapes = {key: tuple(handle.get_slice(key).get_shape()) for key in handle.keys()}
    except (SafetensorError, OSError, ValueError) as error:
        raise CheckpointError(f"{weights}: unreadable safetensors ({str(error)[:120]})") from None
    try:
        with torch.device("meta"):
            expected = {key: tuple(value.shape)
                        for key, value in T5ForConditionalGeneration(config).state_dict().items()}
    except Exception as error:  # noqa: BLE001 (a config transformers cannot build a model of)
        raise CheckpointError(f"{weights.parent / CONFIG_FILE}: not a usable T5 config "
                              f"({type(error).__name__}: {_one_line(error)})") from None
    for key, shape in shapes.items():
        if key not in expected:
            raise CheckpointError(f"{weights}: weights do not fit config.json (unexpected {key[:80]!r})")
        if shape != expected[key]:
            raise CheckpointError(
                f"{weights}: weights do not fit config.json ({key} has shape {list(shape)}, "
                f"the config gives {list(expected[key])})"
            )
    missing = [key for key in expected if key not in shapes and key not in TIED_KEYS]
    if missing:
        raise CheckpointError(f"{weights}: weights do not fit config.json (missing {missing[:3]})")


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
