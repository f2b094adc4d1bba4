"""`python scripts/bench_data.py [options]` is `dialog-agent bench data [options]`: see dialog_agent/bench/data.py.

Runs from a plain source checkout too (no install): the checkout goes on the import path.
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from dialog_agent.bench.data import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
