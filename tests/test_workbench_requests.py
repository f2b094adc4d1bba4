"""The hand-written workbench request set must agree with DESIGN §3 on the workbench domain.

Each reference target is recomputed from the meaning with the workbench domain's decision, so
a change of the domain file, the wording or the decision table that is not rebuilt into the
file fails here (`python testsets/build_workbench_requests.py`).
"""
import json
from collections import Counter
from pathlib import Path

import prompts
from dialog_agent.decision import decide
from dialog_agent.domains import load_domain
from dialog_agent.nlu_io import parse_meaning, parse_source

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "testsets" / "workbench_requests.jsonl"


def _records() -> list[dict]:
    return [json.loads(line) for line in DATA.read_text(encoding="utf-8").splitlines() if line.strip()]


def test_each_target_is_what_the_workbench_decision_renders():
    domain = load_domain("workbench")
    for number, record in enumerate(_records(), start=1):
        source = parse_source(record["source"])
        meaning = parse_meaning(record["meaning"], verbs=domain.verbs)
        decision = decide(source.pointing, source.labels, meaning, domain.lexicon.resolve_hint, domain=domain)
        assert record["target"] == decision.text, f"line {number}: {record}"
        assert record["template"] == decision.response_key, f"line {number}: {record}"


def test_the_set_holds_every_response_and_every_skill_of_the_domain():
    records = _records()
    assert len(records) >= 100
    assert len({record["source"] for record in records}) == len(records), "duplicate sources"
    templates = Counter(record["template"] for record in records if record["template"])
    for key in prompts.load("responses"):
        assert templates[key] >= 5, f"response {key} appears {templates[key]} times"
    verbs = {record["meaning"].split(" ", 1)[0] for record in records}
    assert verbs == set(load_domain("workbench").verbs)
    categories = Counter(record["category"] for record in records)
    assert categories["api_two_point"] >= 10 and categories["api_two_nopoint"] >= 3
