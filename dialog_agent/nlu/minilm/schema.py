"""What a MiniLM NLU directory's config.json and model_card.json may hold, with bounds.

A model directory (`--model DIR`) may come from anywhere, so every field that shapes the
decoder or steers the search is declared here with its type and range; `check_config` and
`check_card` turn a violation into one line naming the field. The checks that need both files
or the weights (heads divide the width, the weights' shapes, the encoder's layer count) are
in `files.py`, which reads the files and builds the decoder on the meta device first.
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator
from pydantic_core import PydanticCustomError

from dialog_agent.nlu.errors import CheckpointError
from dialog_agent.schema_errors import SCHEMA_MESSAGE, first_problem

CARD_KIND = "dialog-agent-minilm-nlu"
MAX_VERBS = 1000
MAX_ENCODER_LAYERS = 48  # indexes into the encoder's hidden states (all-MiniLM-L6-v2 has 7)
LENGTH_PENALTY_RANGE = (-10.0, 10.0)
SHA256_PATTERN = r"^[0-9a-f]{64}$"
VERB_PATTERN = r"^[a-z][a-z-]{0,39}$"


class PointerConfigDoc(BaseModel):
    """config.json: the PointerConfig fields, each bounded (no other keys)."""

    model_config = ConfigDict(strict=True, extra="forbid")
    feature_width: int = Field(ge=1, le=16384, description="a whole number from 1 to 16384")
    verbs: list[str] = Field(min_length=1, max_length=MAX_VERBS,
                             description=f"a list of 1 to {MAX_VERBS} distinct verbs")
    d_model: int = Field(256, ge=1, le=4096, description="a whole number from 1 to 4096")
    heads: int = Field(4, ge=1, le=64, description="a whole number from 1 to 64")
    d_ff: int = Field(1024, ge=1, le=16384, description="a whole number from 1 to 16384")
    adapter_layers: int = Field(1, ge=0, le=24, description="a whole number from 0 to 24")
    decoder_layers: int = Field(2, ge=1, le=24, description="a whole number from 1 to 24")
    max_length: int = Field(16, ge=2, le=64, description="a whole number from 2 to 64")
    max_pieces: int = Field(128, ge=1, le=512, description="a whole number from 1 to 512")
    dropout: float = Field(0.1, ge=0.0, le=1.0, allow_inf_nan=False, description="a number from 0 to 1")

    @field_validator("verbs")
    @classmethod
    def _distinct_verbs(cls, verbs: list[str]) -> list[str]:
        for verb in verbs:
            if not re.match(VERB_PATTERN, verb):
                raise PydanticCustomError(SCHEMA_MESSAGE, "expected verbs of lower-case letters and "
                                          "hyphens, got {verb}", {"verb": repr(verb[:40])})
        seen: set[str] = set()
        for verb in verbs:
            if verb in seen:
                raise PydanticCustomError(SCHEMA_MESSAGE, "expected distinct verbs, {verb} is "
                                          "listed twice", {"verb": repr(verb)})
            seen.add(verb)
        return verbs


class DecoderFileDoc(BaseModel):
    """The card's record of the decoder weights, so a damaged file is refused."""

    model_config = ConfigDict(strict=True, extra="allow")
    weights_sha256: str = Field(pattern=SHA256_PATTERN, description="the hex sha256 of decoder.safetensors")


class MiniLmCardDoc(BaseModel):
    """model_card.json: the fields the loader and the search read (the rest is a record)."""

    model_config = ConfigDict(strict=True, extra="allow")
    kind: str = Field(description=f"{CARD_KIND!r}")
    decoder: DecoderFileDoc = Field(description="an object with the decoder's weights_sha256")
    encoder_layers: list[int] = Field(
        [-1], min_length=1, max_length=MAX_ENCODER_LAYERS,
        description=f"a non-empty list of distinct encoder layer indices from -{MAX_ENCODER_LAYERS} "
                    f"to {MAX_ENCODER_LAYERS - 1}")
    length_penalty: float = Field(1.0, ge=LENGTH_PENALTY_RANGE[0], le=LENGTH_PENALTY_RANGE[1], allow_inf_nan=False,
                                  description=f"a number from {LENGTH_PENALTY_RANGE[0]:g} to "
                                              f"{LENGTH_PENALTY_RANGE[1]:g}")
    fit_margin: float | None = Field(None, ge=0.0, le=1e6, allow_inf_nan=False,
                                     description="a number >= 0, or null")
    mend_phrases: bool = Field(False, description="true or false")
    model_input: str = Field("no-labels", pattern=r"^no-labels$", description="'no-labels'")
    target_field: str = Field("meaning", pattern=r"^meaning$", description="'meaning'")
    decoding: str = Field("span-constrained pointer beam search", max_length=200, description="a string")

    @field_validator("kind")
    @classmethod
    def _kind(cls, kind: str) -> str:
        if kind != CARD_KIND:
            raise PydanticCustomError(SCHEMA_MESSAGE, "expected {want}, got {got}",
                                      {"want": repr(CARD_KIND), "got": repr(kind[:40])})
        return kind

    @field_validator("encoder_layers")
    @classmethod
    def _layers(cls, layers: list[int]) -> list[int]:
        for layer in layers:
            if not -MAX_ENCODER_LAYERS <= layer < MAX_ENCODER_LAYERS:
                raise PydanticCustomError(SCHEMA_MESSAGE, "expected layer indices from -{n} to {m}, got {got}",
                                          {"n": MAX_ENCODER_LAYERS, "m": MAX_ENCODER_LAYERS - 1, "got": layer})
        if len(set(layers)) != len(layers):
            raise PydanticCustomError(SCHEMA_MESSAGE, "expected distinct layer indices, got {got}",
                                      {"got": str(layers)[:80]})
        return layers


def _validated(model: type[BaseModel], raw: Any, path: Path) -> Any:
    if not isinstance(raw, dict):
        raise CheckpointError(f"{path}: expected a JSON object, got {type(raw).__name__}")
    try:
        return model.model_validate(raw)
    except ValidationError as error:
        problem = first_problem(error, model, path.name, "a JSON object")
        raise CheckpointError(f"{path}: {problem.field}: {problem.message}") from None


def check_config(raw: Any, path: Path) -> PointerConfigDoc:
    """config.json as bounded PointerConfig fields (heads dividing d_model), else one
    CheckpointError line naming the field."""
    doc = _validated(PointerConfigDoc, raw, path)
    if doc.d_model % doc.heads:
        raise CheckpointError(f"{path}: heads: expected a divisor of d_model {doc.d_model}, got {doc.heads}")
    return doc


def check_card(raw: Any, path: Path) -> MiniLmCardDoc:
    """model_card.json's run-time fields, bounded, else one CheckpointError line."""
    return _validated(MiniLmCardDoc, raw, path)


def check_encoder_fit(card: MiniLmCardDoc, config: PointerConfigDoc, hidden: int, layers: int,
                      where: Path) -> None:
    """The card's encoder layers exist in an encoder of `layers` layers of width `hidden`,
    and the decoder reads exactly the width they give (one CheckpointError line)."""
    for layer in card.encoder_layers:
        if not -(layers + 1) <= layer <= layers:
            raise CheckpointError(f"{where}: encoder_layers: the encoder has hidden states 0 to {layers}, "
                                  f"got layer {layer}")
    width = hidden * len(card.encoder_layers)
    if config.feature_width != width:
        raise CheckpointError(f"{where}: feature_width: expected {width} ({len(card.encoder_layers)} encoder "
                              f"layers of width {hidden}), got {config.feature_width}")
