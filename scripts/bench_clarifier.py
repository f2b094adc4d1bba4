"""`python scripts/bench_clarifier.py [options]` is `dialog-agent bench clarifier [options]`: see dialog_agent/bench/clarifier.py."""
import sys

from dialog_agent.bench.clarifier import main

if __name__ == "__main__":
    sys.exit(main())
