"""Write testsets/human_requests.jsonl from the hand-written rows.

Why a builder: the rows (source, meaning) are what a person decided; the target, category
and template follow mechanically from DESIGN §3, so they are computed with `decide` and can
never drift from the runtime's wording. Run: `python testsets/build_human_requests.py`.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from dialog_agent.decision import decide  # noqa: E402
from dialog_agent.domains import Domain, kitchen_domain  # noqa: E402
from dialog_agent.nlu_io import parse_meaning, parse_source, parse_target  # noqa: E402
from human_requests_data import ROWS  # noqa: E402

OUTPUT = Path(__file__).resolve().parent / "human_requests.jsonl"


def category_of(pointing: bool, n_args: int, response_key: str | None) -> str:
    """The five Table 2 groups of Constantin et al. (2022)."""
    if response_key is not None:
        return "clarification"
    count = "one" if n_args == 1 else "two"
    return f"api_{count}_{'point' if pointing else 'nopoint'}"


def build_record(source_text: str, meaning_text: str, note: str | None = None,
                 domain: Domain | None = None) -> dict:
    """One JSONL record with its target computed, as the dataset files write it, with the
    labels, verbs and wording of `domain` (None: the kitchen)."""
    domain = domain or kitchen_domain()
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


def write_records(records: list[dict], output: Path) -> None:
    with output.open("w", encoding="utf-8") as handle:
        for record in records:
            handle.write(json.dumps(record, ensure_ascii=False) + "\n")
    print(f"wrote {len(records)} requests to {output}")


def build() -> list[dict]:
    return [build_record(*row) for row in ROWS]


def main() -> int:
    write_records(build(), OUTPUT)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
