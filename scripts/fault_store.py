"""Fault run of the conversation store with real chat processes (issue 14 item 6):
kill -9 mid-turn (many rounds), a lock held by another process, a corrupted file, two
writers. Prints the counts of each scenario and the totals; exit 1 when any shown turn was
lost.

    PYTHONPATH=. python scripts/fault_store.py [--kills 50] [--seed 14]
"""
from __future__ import annotations

import argparse
import json
import random
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]  # this checkout's package and test helpers

import store_faults  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--kills", type=int, default=50, help="kill -9 rounds")
    parser.add_argument("--seed", type=int, default=14)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    totals = {"shown": 0, "lost": 0}
    with tempfile.TemporaryDirectory() as tmp:
        def fresh(name: str) -> Path:
            folder = Path(tmp) / name
            folder.mkdir()
            return folder

        kills = [store_faults.kill_mid_turn(fresh(f"kill{n}"), rng) for n in range(args.kills)]
        summary = {key: sum(k[key] for k in kills) for key in ("shown", "stored", "lost",
                                                               "extra_saved")}
        print(f"kill -9 x{args.kills}: {json.dumps(summary)}")
        results = {"kill": summary,
                   "lock, then kill -9": store_faults.lock_held(fresh("lock"), False),
                   "lock, then quit": store_faults.lock_held(fresh("lockq"), True),
                   "lock before start": store_faults.lock_before_start(fresh("early")),
                   "corrupted file": store_faults.corrupted(fresh("junk")),
                   "two writers": store_faults.two_writers(fresh("two"))}
        for name, result in list(results.items())[1:]:
            print(f"{name}: {json.dumps(result)}")
        for result in results.values():
            totals["shown"] += int(result.get("shown", 0))
            totals["lost"] += int(result.get("lost", 0))
    print(f"total: turns shown {totals['shown']}, turns lost {totals['lost']}")
    return 1 if totals["lost"] else 0


if __name__ == "__main__":
    sys.exit(main())
