"""Benchmark one clarification (`clarifier.clarify(text, candidates, image)`).

Times the attribute clarifier (the embedded default) and CLIP: a tiny random open_clip model
built and saved on the fly (it times the loading, cropping and scoring path, not a real
model's cost), or a real one given with --clip-model / --clip-checkpoint / --clip-pretrained.
"cold" calls use a fresh clarifier, so the picture is decoded and every crop analysed;
"warm" calls reuse it, as the dialog manager does across the turns of a conversation.

    python scripts/bench_clarifier.py [--calls 200] [--scene kitchen_table] [--clip-checkpoint F]
    dialog-agent bench clarifier [same options]
"""
from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any, Callable

from dialog_agent.bench.support import BenchError, script_main
from dialog_agent.flag_ranges import count, threads

TEXTS = ("the green one", "the red cup", "the left one", "the bigger bowl", "the second one",
         "not the red one", "the white bowl on the right", "the fruit", "hmm", "the knife")
TINY_CLIP_CONFIG = {
    "embed_dim": 32,
    "vision_cfg": {"image_size": 32, "layers": 2, "width": 64, "head_width": 32, "patch_size": 8},
    "text_cfg": {"context_length": 16, "vocab_size": 49408, "width": 64, "heads": 2, "layers": 2},
}



def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--calls", type=count(1, 10**6), default=200, help="timed warm calls per clarifier")
    parser.add_argument("--cold", type=count(0, 10**4), default=20, help="timed cold calls per clarifier")
    parser.add_argument("--scene", default="kitchen_table",
                        help="demo scene name or scene JSON file (all its objects are candidates)")
    parser.add_argument("--clip-model", default=None, help="open_clip model name / config / local-dir:")
    parser.add_argument("--clip-checkpoint", default=None, help="local CLIP weights file")
    parser.add_argument("--clip-pretrained", default=None, help="open_clip tag in the local cache")
    parser.add_argument("--no-clip", action="store_true", help="time the attribute clarifier only")
    parser.add_argument("--threads", type=threads(), default=1,
                        help="torch CPU threads for CLIP (1: steadier on a shared machine)")
    parser.add_argument("--json", type=Path, default=None, help="also write the numbers here")


def _load_scene(name: str) -> tuple[list, str | None]:
    from dialog_agent.cache import SeenObject
    from dialog_agent.scenes import resolve_scene

    try:
        path = resolve_scene(name)
    except ValueError as error:
        raise BenchError(f"--scene: {error}") from None
    try:
        data = json.loads(path.read_text())
        entries = [SeenObject.from_dict(obj) for obj in data["objects"]]
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise BenchError(f"{path}: not a scene file ({error})") from None
    image = str(path.parent / data["image"]) if data.get("image") else None
    return entries, image


def _percentiles(samples: list[float]) -> dict[str, float]:
    ordered = sorted(samples)
    pick = lambda q: ordered[min(len(ordered) - 1, int(q * len(ordered)))]  # noqa: E731
    return {"n": len(ordered), "mean_ms": statistics.fmean(ordered) * 1e3,
            "p50_ms": pick(0.50) * 1e3, "p95_ms": pick(0.95) * 1e3, "max_ms": ordered[-1] * 1e3}


def _time(make: Callable[[], Any], entries: list, image: str | None, calls: int,
          cold: int) -> dict[str, dict[str, float]]:
    warm_clarifier = make()
    warm_clarifier.clarify(TEXTS[0], entries, image)  # first call outside the timing
    warm = []
    for k in range(calls):
        start = time.perf_counter()
        warm_clarifier.clarify(TEXTS[k % len(TEXTS)], entries, image)
        warm.append(time.perf_counter() - start)
    cold_samples = []
    for k in range(cold):
        clarifier = make()
        start = time.perf_counter()
        clarifier.clarify(TEXTS[k % len(TEXTS)], entries, image)
        cold_samples.append(time.perf_counter() - start)
    return {"warm": _percentiles(warm), "cold": _percentiles(cold_samples) if cold else {}}


def _tiny_clip(folder: Path) -> tuple[str, str]:
    """Write a random tiny open_clip model (config + safetensors) to `folder`."""
    import open_clip
    import torch
    from safetensors.torch import save_file

    config = folder / "tiny-clip-bench.json"
    config.write_text(json.dumps(TINY_CLIP_CONFIG))
    open_clip.add_model_config(config)
    torch.manual_seed(0)
    model = open_clip.create_model("tiny-clip-bench")
    weights = folder / "tiny-clip-bench.safetensors"
    save_file({k: v.contiguous() for k, v in model.state_dict().items()}, str(weights))
    return str(config), str(weights)


def run(args: argparse.Namespace) -> int:
    if args.calls < 1 or args.cold < 0:
        raise BenchError("--calls must be >= 1 and --cold >= 0")
    from dialog_agent.clarifiers import make_clarifier
    from dialog_agent.clarifiers.attribute import AttributeClarifier

    entries, image = _load_scene(args.scene)
    results: dict[str, Any] = {"scene": args.scene, "candidates": len(entries)}
    results["attribute"] = _time(AttributeClarifier, entries, image, args.calls, args.cold)
    if not args.no_clip:
        import torch

        torch.set_num_threads(max(1, args.threads))
        results["torch_threads"] = torch.get_num_threads()
        with tempfile.TemporaryDirectory() as tmp:
            if args.clip_checkpoint or args.clip_pretrained or args.clip_model:
                options = dict(clip_model=args.clip_model, clip_checkpoint=args.clip_checkpoint,
                               clip_pretrained=args.clip_pretrained)
                label = "clip"
            else:
                config, weights = _tiny_clip(Path(tmp))
                options = dict(clip_model=config, clip_checkpoint=weights)
                label = "clip_tiny_random"
            start = time.perf_counter()
            clip = make_clarifier("clip", **options)
            load_s = time.perf_counter() - start
            if clip.name != "clip":
                raise BenchError(f"CLIP could not be loaded: {clip.fallback_reason}")
            # Cold CLIP calls reuse the loaded model: they only drop the crop cache.
            results[label] = _time(lambda: _fresh(clip), entries, image, args.calls, args.cold)
            results[label]["load_s"] = load_s
    for name, value in results.items():
        if isinstance(value, dict):
            for mode in ("warm", "cold"):
                stats = value.get(mode)
                if stats:
                    print(f"{name:18s} {mode}: n={stats['n']:4d} mean {stats['mean_ms']:7.2f} ms  "
                          f"p50 {stats['p50_ms']:7.2f} ms  p95 {stats['p95_ms']:7.2f} ms  "
                          f"max {stats['max_ms']:7.2f} ms")
            if "load_s" in value:
                print(f"{name:18s} load: {value['load_s']:.2f} s")
    print(f"scene {args.scene}: {len(entries)} candidates per call")
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")
    return 0


def _fresh(clip: Any) -> Any:
    """The same model in a new clarifier: no cached picture or crop features."""
    from dialog_agent.clarifiers.clip import ClipClarifier

    return ClipClarifier(clip.model, clip.preprocess, clip.tokenizer, threshold=clip.threshold,
                         relative=clip.relative, score=clip.score, fallback=clip.fallback)


def main(argv: list[str] | None = None) -> int:
    return script_main("bench_clarifier.py", __doc__.splitlines()[0], add_arguments, run, argv)


if __name__ == "__main__":
    raise SystemExit(main())
