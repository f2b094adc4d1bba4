"""Write testsets/workbench_requests.jsonl from the hand-written workbench rows.

The rows (source, meaning) are what a person decided; the target, category and template
follow from DESIGN §3 with the workbench domain's labels and words, so they are computed by
the same `decide` as testsets/build_human_requests.py, never typed. Run after
changing the rows, the workbench domain file, the responses or the decision table:
`python testsets/build_workbench_requests.py`.
"""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from build_human_requests import build_record, write_records  # noqa: E402
from dialog_agent.domains import load_domain  # noqa: E402
from workbench_requests_data import ROWS  # noqa: E402

OUTPUT = Path(__file__).resolve().parent / "workbench_requests.jsonl"
DOMAIN = "workbench"


def build() -> list[dict]:
    domain = load_domain(DOMAIN)
    return [build_record(*row, domain=domain) for row in ROWS]


def main() -> int:
    write_records(build(), OUTPUT)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
