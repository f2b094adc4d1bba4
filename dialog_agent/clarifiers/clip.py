"""The CLIP clarifier of Constantin et al. (2022, Sect. 3.3): zero-shot text-to-crop similarity.

The candidates' boxes are cut out of the scene image, CLIP embeds the crops and the
clarification text, and the candidates whose score clears a threshold stay in the cache.

Scores: by default the softmax over the candidates of `logit_scale * cosine` (CLIP's own
zero-shot classification, one text and several images), so scores sum to 1 and the threshold
is a probability; `score="cosine"` reports and thresholds the raw cosine similarity instead.
`relative` keeps everything within that fraction of the best score (e.g. 0.8).

CLIP sees each crop alone, never the layout, so a text with position, size or order words
("the left one", "the second one", "the bigger bowl") goes to the attribute clarifier
(`spatial_words=True`, the default), as does a turn without a picture to crop.

Weights never come from the network: a local checkpoint file (safetensors preferred; a
.pt/.bin file is read with `torch.load(weights_only=True)`, which refuses pickled code), an
open_clip pretrained tag that is already in the local hub cache, or an open_clip
`local-dir:` folder. Anything else raises ClipWeightsMissing, and `make_clarifier` falls
back on the attribute clarifier.
"""
from __future__ import annotations

import logging
import os
import pickle
import re
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

from PIL import Image

from dialog_agent.cache import SeenObject
from dialog_agent.clarifiers.colours import ImageCache
from dialog_agent.clarifiers.result import ExplainedResult

log = logging.getLogger(__name__)

DEFAULT_MODEL = "ViT-B-32"
DEFAULT_PRETRAINED = "openai"
DEFAULT_THRESHOLD = 0.25
SCORE_KINDS = ("softmax", "cosine")


class ClipWeightsMissing(RuntimeError):
    """CLIP cannot be built from local files (no checkpoint, tag not cached, bad file)."""


@dataclass(frozen=True)
class ClipSource:
    """Where the model comes from: an open_clip model name plus a local weights file (or a
    `local-dir:` folder holding both), and the preprocessing a pretrained tag implies."""

    model_name: str
    checkpoint: str | None
    quick_gelu: bool = False
    preprocess: dict[str, Any] = field(default_factory=dict)

    def describe(self) -> str:
        return f"{self.model_name} ({self.checkpoint or 'weights in the folder'})"


def _register_config_file(model_name: str) -> str:
    """A model name that is a JSON config file registers it with open_clip (custom or tiny
    architectures); the registered name is the file stem."""
    path = Path(model_name)
    if path.suffix == ".json":
        if not path.is_file():
            raise ClipWeightsMissing(f"{model_name}: model config file not found")
        import open_clip

        open_clip.add_model_config(path)
        return path.stem
    return model_name


def _cached_tag_file(model_name: str, tag: str, cache_dir: str | None) -> tuple[str | None, dict]:
    """The local file of a pretrained tag if it is already cached (never downloads)."""
    from open_clip.pretrained import get_pretrained_cfg

    cfg = get_pretrained_cfg(model_name, tag)
    if not cfg:
        return None, {}
    found: str | None = None
    hub = cfg.get("hf_hub", "")
    if hub:
        from huggingface_hub import try_to_load_from_cache

        # open_clip's convention: "org/repo/file.bin", or "org/repo/" for its default file.
        repo, filename = os.path.split(hub)
        filename = filename or "open_clip_pytorch_model.bin"
        names = [filename]
        if filename.endswith((".bin", ".pth", ".pt")):
            names.insert(0, "open_clip_model.safetensors")
            names.insert(1, filename.rsplit(".", 1)[0] + ".safetensors")
        for name in names:
            hit = try_to_load_from_cache(repo, name, cache_dir=cache_dir)
            if isinstance(hit, str) and os.path.isfile(hit):
                found = hit
                break
    if found is None and cfg.get("url"):
        url_cache = cache_dir or os.path.expanduser("~/.cache/clip")
        candidate = os.path.join(url_cache, os.path.basename(cfg["url"]))
        found = candidate if os.path.isfile(candidate) else None
    return found, cfg


def resolve_clip_source(model_name: str = DEFAULT_MODEL, pretrained: str | None = None,
                        checkpoint: str | None = None, cache_dir: str | None = None) -> ClipSource:
    """Decide which local files build the model; raise ClipWeightsMissing if none do."""
    if model_name.startswith("local-dir:"):
        folder = Path(model_name[len("local-dir:"):])
        if not (folder / "open_clip_config.json").is_file():
            raise ClipWeightsMissing(f"{folder}: no open_clip_config.json in the CLIP folder")
        return ClipSource(model_name, None)
    name = _register_config_file(model_name)
    if checkpoint:
        if not Path(checkpoint).is_file():
            raise ClipWeightsMissing(f"{checkpoint}: CLIP checkpoint file not found")
        return ClipSource(name, str(checkpoint))
    if pretrained and Path(pretrained).is_file():
        return ClipSource(name, str(pretrained))
    tag = pretrained or DEFAULT_PRETRAINED
    path, cfg = _cached_tag_file(name, tag, cache_dir)
    if not cfg:
        raise ClipWeightsMissing(f"CLIP weights {tag!r} for {name}: not a file and not a "
                                 f"known open_clip tag")
    if path is None:
        raise ClipWeightsMissing(f"CLIP weights {name}/{tag} are not in the local cache "
                                 f"(they are never downloaded); give --clip-pretrained FILE")
    preprocess = {k: cfg[k] for k in ("mean", "std", "interpolation", "resize_mode") if k in cfg}
    return ClipSource(name, path, bool(cfg.get("quick_gelu", False)), preprocess)


def load_clip(source: ClipSource) -> tuple[Any, Any, Any]:
    """(model, preprocess, tokenizer) from local files only."""
    import open_clip

    if source.checkpoint and not source.checkpoint.endswith(".safetensors"):
        log.info("CLIP checkpoint %s is not safetensors: reading it with "
                 "torch.load(weights_only=True)", source.checkpoint)
    try:
        model, _, preprocess = open_clip.create_model_and_transforms(
            source.model_name,
            pretrained=source.checkpoint,
            device="cpu",
            weights_only=True,
            force_quick_gelu=source.quick_gelu,
            image_mean=source.preprocess.get("mean"),
            image_std=source.preprocess.get("std"),
            image_interpolation=source.preprocess.get("interpolation"),
            image_resize_mode=source.preprocess.get("resize_mode"),
            pretrained_text=False,  # never fetch tower weights for an HF text model
        )
        tokenizer = open_clip.get_tokenizer(source.model_name)
    except ClipWeightsMissing:
        raise
    except pickle.UnpicklingError:
        raise ClipWeightsMissing(f"refused CLIP checkpoint {source.checkpoint}: it holds pickled "
                                 f"objects, not just tensors (only weights-only loading is allowed)")
    except Exception as error:  # a broken or foreign file, a wrong architecture
        message = re.sub(r"\x1b\[[0-9;]*m", "", str(error)).strip().splitlines()
        raise ClipWeightsMissing(f"cannot load CLIP {source.describe()}: "
                                 f"{type(error).__name__}: {(message or [''])[0][:300]}")
    model.eval()
    return model, preprocess, tokenizer


def crop_box(image: Image.Image, bbox: Sequence[float], margin: float = 0.0) -> Image.Image:
    """The candidate's box cut out of the picture (clipped to it, at least 1x1 pixel);
    `margin` widens it by that fraction of its size for a little context."""
    x1, y1, x2, y2 = (float(v) for v in bbox)
    x1, x2 = min(x1, x2), max(x1, x2)
    y1, y2 = min(y1, y2), max(y1, y2)
    dx, dy = (x2 - x1) * margin, (y2 - y1) * margin
    left = int(max(0, min(image.width - 1, round(x1 - dx))))
    top = int(max(0, min(image.height - 1, round(y1 - dy))))
    right = int(max(left + 1, min(image.width, round(x2 + dx))))
    bottom = int(max(top + 1, min(image.height, round(y2 + dy))))
    return image.crop((left, top, right, bottom))


class ClipClarifier:
    """Keeps the candidates whose crop CLIP finds closest to the clarification text."""

    name = "clip"

    def __init__(self, model: Any, preprocess: Any, tokenizer: Any, *,
                 threshold: float | None = None, relative: float | None = None,
                 score: str = "softmax", prompt: str = "{text}", crop_margin: float = 0.0,
                 fallback: Any = None, spatial_words: bool = True,
                 description: str = "") -> None:
        if score not in SCORE_KINDS:
            raise ValueError(f"score: expected one of {', '.join(SCORE_KINDS)}, got {score!r}")
        self.model = model
        self.preprocess = preprocess
        self.tokenizer = tokenizer
        self.threshold = DEFAULT_THRESHOLD if threshold is None else float(threshold)
        self.relative = relative
        self.score = score
        self.prompt = prompt
        self.crop_margin = crop_margin
        # The attribute clarifier: answers when there is no picture to crop and, with
        # `spatial_words`, when the text says where or how big ("the left one", "the second
        # one", "the bigger bowl"): CLIP only sees each crop alone, never the layout.
        self.fallback = fallback
        self.spatial_words = spatial_words
        self.description = description
        self.fallback_reason: str | None = None
        self.warnings: list[str] = []
        self._images = ImageCache()
        self._crop_features: OrderedDict[tuple, Any] = OrderedDict()

    @classmethod
    def from_pretrained(cls, model_name: str = DEFAULT_MODEL, pretrained: str | None = None,
                        checkpoint: str | None = None, cache_dir: str | None = None,
                        **options: Any) -> "ClipClarifier":
        """Build from local files (see resolve_clip_source); raises ClipWeightsMissing."""
        source = resolve_clip_source(model_name, pretrained, checkpoint, cache_dir)
        model, preprocess, tokenizer = load_clip(source)
        return cls(model, preprocess, tokenizer, description=source.describe(), **options)

    # --- embeddings ------------------------------------------------------------------------
    def _encode_crops(self, image: Image.Image, candidates: Sequence[SeenObject], image_key: Any):
        import torch

        if image_key is None:
            self._crop_features.clear()
            image_key = ("uncached",)
        missing = [c for c in candidates if (image_key, tuple(c.bbox)) not in self._crop_features]
        if missing:
            batch = torch.stack([self.preprocess(crop_box(image, c.bbox, self.crop_margin))
                                 for c in missing])
            with torch.inference_mode():
                features = self.model.encode_image(batch)
                features = features / features.norm(dim=-1, keepdim=True).clamp_min(1e-8)
            for entry, feature in zip(missing, features):
                self._crop_features[(image_key, tuple(entry.bbox))] = feature
            while len(self._crop_features) > 256:
                self._crop_features.popitem(last=False)
        return torch.stack([self._crop_features[(image_key, tuple(c.bbox))] for c in candidates])

    def _encode_text(self, text: str):
        import torch

        tokens = self.tokenizer([self.prompt.format(text=text)])
        with torch.inference_mode():
            features = self.model.encode_text(tokens)
        return features / features.norm(dim=-1, keepdim=True).clamp_min(1e-8)

    def similarities(self, text: str, candidates: Sequence[SeenObject], image: Image.Image,
                     image_key: Any = None) -> tuple[list[float], list[float]]:
        """(cosine similarities, softmax probabilities over the candidates), in order.
        `image_key` names the picture for the crop-feature cache (None: no caching)."""
        import torch

        crops = self._encode_crops(image, candidates, image_key)
        cosine = (crops @ self._encode_text(text).T).squeeze(-1)
        scale = self.model.logit_scale.exp() if hasattr(self.model, "logit_scale") else 100.0
        with torch.inference_mode():
            probabilities = torch.softmax(scale * cosine, dim=0)
        return cosine.tolist(), probabilities.tolist()

    # --- deciding --------------------------------------------------------------------------
    def clarify(self, text: str, candidates: Sequence[SeenObject],
                image_path: str | None) -> ExplainedResult:
        candidates = list(candidates)
        if not candidates:
            return ExplainedResult({}, (), (), "there are no candidates")
        if not text.strip():
            return ExplainedResult({c.id: 0.0 for c in candidates}, (), (),
                                   "the clarification is empty")
        if self.fallback is not None and self.spatial_words:
            constraints = self.fallback.parse(text, candidates, image_path)
            if any(c.select is not None for c in constraints):
                result = self.fallback.clarify(text, candidates, image_path)
                return ExplainedResult(result.scores, result.kept, result.understood,
                                       f"position/size/order words, attribute clarifier: "
                                       f"{result.reason}")
        path = image_path or candidates[0].image
        image = image_key = None
        if path:
            try:
                image_key, image = self._images.get(path)
            except (OSError, ValueError) as error:
                log.warning("CLIP clarifier: cannot read image %s (%s)", path, error)
        if image is None:
            if self.fallback is not None:
                result = self.fallback.clarify(text, candidates, None)
                return ExplainedResult(result.scores, result.kept,
                                       getattr(result, "understood", ()),
                                       f"no image to crop, attribute clarifier: "
                                       f"{getattr(result, 'reason', '')}")
            return ExplainedResult({c.id: 0.0 for c in candidates}, (), (),
                                   "no image to crop the candidates from")
        cosine, probabilities = self.similarities(text, candidates, image, image_key)
        values = probabilities if self.score == "softmax" else cosine
        scores = {c.id: float(v) for c, v in zip(candidates, values)}
        best = max(values)
        limit = self.threshold
        if self.relative is not None:
            limit = max(limit, best * self.relative) if best > 0 else limit
        kept = tuple(c.id for c, v in zip(candidates, values) if v >= limit)
        shown = ", ".join(f"{c.id}:{v:.2f}" for c, v in zip(candidates, values))
        reason = (f"CLIP {self.score} scores {shown}; kept {list(kept)} "
                  f"(threshold {limit:.2f})")
        return ExplainedResult(scores, kept, (f"clip:{text.strip()}",), reason)
