"""Fault run of the conversation store with real chat processes (issue 14 item 6):
kill -9 mid-turn (many rounds), a lock held by another process, a corrupted file, two
writers. Prints the counts of each scenario and the totals; exit 1 when any shown turn was
lost. Run it as `python -m tools.fuzz store-faults [--count KILLS] [--seed 14]`.
"""
from __future__ import annotations

import json
import random
import tempfile
from pathlib import Path

from tools.faults import store_faults


def run_faults(kills: int, seed: int) -> int:
    """All scenarios, `kills` rounds of kill -9; the exit code (1: a shown turn was lost)."""
    rng = random.Random(seed)
    totals = {"shown": 0, "lost": 0}
    with tempfile.TemporaryDirectory() as tmp:
        def fresh(name: str) -> Path:
            folder = Path(tmp) / name
            folder.mkdir()
            return folder

        rounds = [store_faults.kill_mid_turn(fresh(f"kill{n}"), rng) for n in range(kills)]
        summary = {key: sum(k[key] for k in rounds) for key in ("shown", "stored", "lost",
                                                                "extra_saved")}
        print(f"kill -9 x{kills}: {json.dumps(summary)}")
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
