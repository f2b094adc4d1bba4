"""`python scripts/bench_nlu.py [options]` is `dialog-agent bench nlu [options]`: see dialog_agent/bench/nlu.py."""
import sys

from dialog_agent.bench.nlu import main

if __name__ == "__main__":
    sys.exit(main())
