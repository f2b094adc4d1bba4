"""A tiny NLU dataset for the NLU tests, built with `decide` like the real generator's.

Small enough that a 100k-parameter T5 learns it in a few seconds, varied enough to hold
every kind of sample: plain calls, pointed calls with `#` and `#hint`, two-argument calls,
and clarifications.
"""
from __future__ import annotations

import json
import random
from pathlib import Path

from dialog_agent.decision import decide
from dialog_agent.lexicon import resolve_hint

VERBS = {"carry": "bring me", "wash": "wash", "open": "open", "take": "take"}
NOUNS = ["cup", "apple", "bowl", "knife"]


def _record(pointing, labels, utterance, meaning, category):
    decision = decide(pointing, labels, meaning, resolve_hint)
    source = f"{'yes' if pointing else 'no'} | {', '.join(labels)} | {utterance}"
    if decision.response_key:
        category = "clarification"
    return {"source": source, "meaning": meaning, "target": decision.text, "category": category,
            "template": decision.response_key, "narration": utterance}


def tiny_samples() -> list[dict]:
    rows = []
    for verb, said in VERBS.items():
        for noun in NOUNS:
            rows.append(_record(False, [], f"{said} the {noun}", f"{verb} {noun}", "api_one_nopoint"))
            rows.append(_record(True, [noun], f"{said} this", f"{verb} #", "api_one_point"))
            rows.append(_record(True, [noun, "bowl" if noun != "bowl" else "cup"], f"{said} this {noun}",
                                f"{verb} #{noun}", "api_one_point"))
            rows.append(_record(True, ["cup", "cup"], f"{said} that", f"{verb} #", "clarification"))
    for noun in NOUNS:
        rows.append(_record(False, [], f"put the {noun} in the sink", f"put {noun}, sink", "api_two_nopoint"))
        rows.append(_record(True, ["bowl"], f"put the {noun} in this", f"put {noun}, #", "api_two_point"))
    return rows


def write_tiny_dataset(directory: Path, seed: int = 0) -> Path:
    """DIR/train.jsonl (all samples) and DIR/validation.jsonl (a shuffled subset)."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    rows = tiny_samples()
    rng = random.Random(seed)
    validation = rng.sample(rows, 16)
    for name, data in (("train", rows), ("validation", validation)):
        with (directory / f"{name}.jsonl").open("w", encoding="utf-8") as handle:
            for row in data:
                handle.write(json.dumps(row) + "\n")
    (directory / "meta.json").write_text(json.dumps({"seed": seed, "size": len(rows)}))
    return directory
