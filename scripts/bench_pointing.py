"""`python scripts/bench_pointing.py [options]` is `dialog-agent bench pointing [options]`: see dialog_agent/bench/pointing.py."""
import sys

from dialog_agent.bench.pointing import main

if __name__ == "__main__":
    sys.exit(main())
