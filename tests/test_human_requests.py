"""The hand-written human request set must agree with DESIGN §3, or its accuracy means nothing.

Each reference target is recomputed from the meaning with `decide` (the runtime's renderer),
so a change of wording or of the decision table that is not rebuilt into the file fails here.
"""
import importlib.util
import json
from collections import Counter
from pathlib import Path

import prompts
from dialog_agent.decision import decide
from dialog_agent.lexicon import resolve_hint
from dialog_agent.nlu_io import parse_meaning, parse_source, parse_target

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "testsets" / "human_requests.jsonl"
CATEGORIES = {"api_one_nopoint", "api_one_point", "api_two_nopoint", "api_two_point", "clarification"}


def _records() -> list[dict]:
    return [json.loads(line) for line in DATA.read_text(encoding="utf-8").splitlines() if line.strip()]


def test_each_target_is_what_decide_renders_from_the_meaning():
    for number, record in enumerate(_records(), start=1):
        source = parse_source(record["source"])
        meaning = parse_meaning(record["meaning"])
        decision = decide(source.pointing, source.labels, meaning, resolve_hint)
        assert record["target"] == decision.text, f"line {number}: {record}"
        assert record["template"] == decision.response_key, f"line {number}: {record}"
        parse_target(record["target"])


def test_categories_follow_pointing_arguments_and_clarification():
    for number, record in enumerate(_records(), start=1):
        assert record["category"] in CATEGORIES, f"line {number}"
        if record["template"] is not None:
            assert record["category"] == "clarification", f"line {number}"
            continue
        pointing = parse_source(record["source"]).pointing
        n_args = len(parse_meaning(record["meaning"]).args)
        expected = f"api_{'one' if n_args == 1 else 'two'}_{'point' if pointing else 'nopoint'}"
        assert record["category"] == expected, f"line {number}: {record}"
        if not pointing:
            assert "#" not in record["target"], f"line {number}: p = no must not ground"


def test_every_response_appears_at_least_ten_times_and_the_mix_is_like_the_paper():
    records = _records()
    templates = Counter(record["template"] for record in records if record["template"])
    for key in prompts.load("responses"):
        assert templates[key] >= 10, f"response {key} appears {templates[key]} times"
    categories = Counter(record["category"] for record in records)
    pointed_api = categories["api_one_point"] + categories["api_two_point"]
    no_point = categories["api_one_nopoint"] + categories["api_two_nopoint"]
    assert 0.5 < pointed_api / len(records) < 0.7
    assert 0.1 < no_point / len(records) < 0.2
    assert len({record["source"] for record in records}) == len(records), "duplicate sources"


def test_the_file_is_what_the_builder_writes_and_the_eval_reader_accepts_it():
    spec = importlib.util.spec_from_file_location("build_human_requests",
                                                  ROOT / "testsets" / "build_human_requests.py")
    builder = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(builder)
    build = builder.build
    assert build() == _records(), "human_requests.jsonl is stale: run testsets/build_human_requests.py"
    from training.data import read_jsonl

    assert len(read_jsonl(DATA)) == len(_records())
