"""`python scripts/bench_dialog.py [options]` is `dialog-agent bench dialog [options]`: see dialog_agent/bench/dialog.py."""
import sys

from dialog_agent.bench.dialog import main

if __name__ == "__main__":
    sys.exit(main())
