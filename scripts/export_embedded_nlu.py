"""Copy a trained NLU checkpoint into the package as the embedded default, in fp16.

    python scripts/export_embedded_nlu.py RUN_DIR [--eval-json EVAL.json] [--bench-json BENCH.json]

fp16 halves the file (the loader converts back to fp32 for CPU speed). The model card keeps
the training card and adds the full-validation metrics of `dialog-agent eval --json`, and
the benchmark numbers, so the committed model says what it is and how good it is.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from dialog_agent.nlu.t5.checkpoint import CheckpointError, load_t5, read_card, save_checkpoint  # noqa: E402
from dialog_agent.paths import EMBEDDED_NLU_DIR  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run_dir", help="checkpoint directory written by dialog-agent train")
    parser.add_argument("--eval-json", default=None, help="output of dialog-agent eval --json")
    parser.add_argument("--bench-json", default=None, help="output of dialog-agent bench nlu --json")
    parser.add_argument("--out", default=str(EMBEDDED_NLU_DIR))
    parser.add_argument("--train-command", default=None, help="how the run was started (kept in the card)")
    parser.add_argument("--generate-command", default=None, help="how its dataset was generated")
    parser.add_argument("--generator-commit", default=None, help="git commit of nlu_data/ the data came from")
    args = parser.parse_args(argv)
    run_dir = Path(args.run_dir)
    try:
        card = read_card(run_dir)
        model = load_t5(run_dir)
    except CheckpointError as error:
        print(f"export: error: {error}", file=sys.stderr)
        return 2
    card.pop("kind", None)
    card.pop("weights_dtype", None)
    card["options"] = {k: v for k, v in card.get("options", {}).items() if k not in ("out",)}
    if args.eval_json:
        card["validation_eval"] = json.loads(Path(args.eval_json).read_text())
    if args.bench_json:
        card["bench"] = json.loads(Path(args.bench_json).read_text())
    if args.train_command:
        card["train_command"] = args.train_command
    data = card.setdefault("data", {})
    if args.generate_command:
        data["generate_command"] = args.generate_command
    if args.generator_commit:
        data["generator_commit"] = args.generator_commit
    card["exported_from"] = run_dir.name
    card.setdefault("decoding", "span-constrained")
    card.setdefault("length_penalty", 1.0)
    save_checkpoint(model, run_dir / "spiece.model", card, Path(args.out), fp16=True)
    size = sum(p.stat().st_size for p in Path(args.out).iterdir())
    print(f"wrote {args.out} ({size / 1e6:.1f} MB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
