"""Compare NLU model directories in one run: accuracy on parallel-format sets, and latency.

    python scripts/compare_nlu.py --model DIR [--model DIR ...] [--paper PREFIX ...]
        [--data DATASET_DIR] [--threads 1] [--repeats 5] [--json OUT]

`--model minilm` / `--model scratch` name the embedded models (see dialog_agent/paths.py). `--paper PREFIX` scores PREFIX.source /
PREFIX.target (the paper's parallel format) with the Table-4 metrics of
`training.metrics`; `--data` scores the dataset's validation split. Latency is per single
request through the whole pipeline (`predict_detailed`), greedy and beam 4, on the
sentences of `scripts/bench_nlu.py`, every model in the same process and thread count.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def _read_parallel(prefix: str) -> tuple[list[str], list[str]]:
    sources = Path(prefix + ".source").read_text(encoding="utf-8").splitlines()
    targets = Path(prefix + ".target").read_text(encoding="utf-8").splitlines()
    if len(sources) != len(targets):
        raise SystemExit(f"{prefix}: {len(sources)} sources but {len(targets)} targets")
    return sources, targets


def _paper_scores(sources: list[str], targets: list[str], preds: list[str]) -> dict:
    """complete = exact string match against the reference as written (the paper's way, warts
    included); action / objects = Table-4 metrics over the references our grammar parses."""
    from dialog_agent.nlu_io import TargetGrammarError
    from training.metrics import score, target_parts

    exact = sum(p == t for p, t in zip(preds, targets))
    usable = []
    for i, target in enumerate(targets):
        try:
            target_parts(target)
            usable.append(i)
        except TargetGrammarError:
            pass
    report = score([sources[i] for i in usable], [targets[i] for i in usable], [preds[i] for i in usable])
    subset = report.as_dict()["subsets"]["all"]
    return {"n": len(targets), "complete_exact": 100.0 * exact / len(targets), "parsed_references": len(usable),
            **{m: subset[m] for m in ("complete", "action", "obj1", "obj2")}}


def _latency(models: dict, sources: list[str], repeats: int) -> dict:
    """p50/p95 per single request, greedy and beam 4; the models take turns request by
    request, so a busy machine slows them alike."""
    from dialog_agent.bench.nlu import _percentile

    out: dict = {name: {} for name in models}
    for beams in (1, 4):
        times: dict = {name: [] for name in models}
        for nlu in models.values():
            nlu.predict_detailed(sources[:2], num_beams=beams)
        for _ in range(repeats):
            for source in sources:
                for name, nlu in models.items():
                    started = time.perf_counter()
                    nlu.predict_detailed([source], num_beams=beams)
                    times[name].append(time.perf_counter() - started)
        for name in models:
            out[name][beams] = {"p50_ms": 1000 * _percentile(times[name], 0.5),
                                "p95_ms": 1000 * _percentile(times[name], 0.95)}
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--model", action="append", required=True)
    parser.add_argument("--paper", action="append", default=[])
    parser.add_argument("--data", type=Path)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--beams", type=int, default=4)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)

    import torch

    from dialog_agent.nlu.loading import load_nlu
    from dialog_agent.bench.nlu import SOURCES
    from training.evaluate import evaluate

    torch.set_num_threads(args.threads)
    models = {name: load_nlu(name) for name in args.model}
    results: dict = {name: {} for name in models}
    for name, nlu in models.items():
        row = results[name]
        for prefix in args.paper:
            sources, targets = _read_parallel(prefix)
            preds = [p.text for p in nlu.predict_detailed(sources, num_beams=args.beams)]
            row[Path(prefix).name] = _paper_scores(sources, targets, preds)
        if args.data:
            report, info = evaluate(nlu, args.data, num_beams=args.beams)
            row["validation"] = {"complete": report.as_dict()["subsets"]["all"]["complete"], "seconds": info["seconds"]}
        print(json.dumps({name: row}, indent=1), flush=True)
    if args.repeats:
        for name, latency in _latency(models, list(SOURCES), args.repeats).items():
            results[name]["latency"] = latency
        print(json.dumps({name: row["latency"] for name, row in results.items()}, indent=1), flush=True)
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
