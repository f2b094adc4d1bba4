"""`python scripts/bench_speech.py [options]` is `dialog-agent bench speech [options]`: see dialog_agent/bench/speech.py."""
import sys

from dialog_agent.bench.speech import main

if __name__ == "__main__":
    sys.exit(main())
