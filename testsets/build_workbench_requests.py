"""Write testsets/workbench_requests.jsonl from the hand-written workbench rows.

The rows (source, meaning) are what a person decided; the target, category and template
follow from DESIGN §3 with the workbench domain's labels and words, so they are computed by
the same `decide` as testsets/build_human_requests.py, never typed. Run after
changing the rows, the workbench domain file, the responses or the decision table:
`python testsets/build_workbench_requests.py`.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from build_human_requests import category_of  # noqa: E402
from dialog_agent.decision import decide  # noqa: E402
from dialog_agent.domains import Domain, load_domain  # noqa: E402
from dialog_agent.nlu_io import parse_meaning, parse_source, parse_target  # noqa: E402
from workbench_requests_data import ROWS  # noqa: E402

OUTPUT = Path(__file__).resolve().parent / "workbench_requests.jsonl"
DOMAIN = "workbench"


def build_record(domain: Domain, source_text: str, meaning_text: str, note: str | None = None) -> dict:
    """One JSONL record, its target decided with the domain's labels and words."""
    source = parse_source(source_text)
    meaning = parse_meaning(meaning_text, verbs=domain.verbs)
    decision = decide(source.pointing, source.labels, meaning, domain.lexicon.resolve_hint, domain=domain)
    parse_target(decision.text, verbs=domain.verbs, responses=domain.response_templates())
    record = {
        "source": source.format(),
        "meaning": meaning.format(),
        "target": decision.text,
        "category": category_of(source.pointing, len(meaning.args), decision.response_key),
        "template": decision.response_key,
    }
    if note:
        record["note"] = note
    return record


def build() -> list[dict]:
    domain = load_domain(DOMAIN)
    return [build_record(domain, *row) for row in ROWS]


def main() -> int:
    records = build()
    with OUTPUT.open("w", encoding="utf-8") as handle:
        for record in records:
            handle.write(json.dumps(record, ensure_ascii=False) + "\n")
    print(f"wrote {len(records)} requests to {OUTPUT}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
