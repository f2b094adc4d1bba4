"""`dialog-agent eval-pointing`: Table 3 of Constantin et al. on the procedural pointing benchmark."""
from __future__ import annotations

import json

from cli.errors import CliError
from dialog_agent.flag_ranges import MAX_MARGIN, SEED, count, float_in

DEFAULT_N = 200
DEFAULT_MARGIN = 20.0


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "eval-pointing",
        help="pointing recognition metrics (Table 3) on the synthetic benchmark",
        description="Runs every pointing line method, without and with a margin ('+'), on "
        "generated scenes (labelled boxes + body/hand keypoint trajectories) and prints "
        "F1, exact, include, others, none and the false-positive rate on non-pointing "
        "sequences. The default seed is fixed, so numbers are comparable over time.",
    )
    parser.add_argument("--seed", type=SEED, default=None, help="benchmark seed (default: the fixed one)")
    parser.add_argument("--n", type=count(1, 10**6), default=DEFAULT_N, help=f"pointing sequences (default {DEFAULT_N}; plus n/4 non-pointing)")
    parser.add_argument("--methods", default=None, help="comma-separated methods (default: all)")
    parser.add_argument("--margin", type=float_in(0, MAX_MARGIN), default=DEFAULT_MARGIN, help=f"margin of the '+' rows, pixels (default {DEFAULT_MARGIN:g})")
    parser.add_argument("--json", action="store_true", help="print the metrics as JSON")
    parser.set_defaults(func=run)


def run(args) -> int:
    from dialog_agent.perception.video.evaluate import evaluate
    from dialog_agent.perception.video.pointing_lines import METHODS
    from dialog_agent.perception.video.synthetic import DEFAULT_SEED, generate

    methods = list(METHODS)
    if args.methods:
        methods = [m.strip() for m in args.methods.split(",") if m.strip()]
        unknown = [m for m in methods if m not in METHODS]
        if unknown or not methods:
            raise CliError(f"--methods: unknown {', '.join(unknown) or '(none given)'}; choose from {', '.join(METHODS)}")
    seed = DEFAULT_SEED if args.seed is None else args.seed
    sequences = generate(args.n, seed=seed)
    rows = []
    for method in methods:
        for margin in (0.0, args.margin) if args.margin > 0 else (0.0,):
            rows.append(evaluate(sequences, method, margin))
    if args.json:
        print(json.dumps({
            "seed": seed, "pointing": args.n, "non_pointing": len(sequences) - args.n,
            "margin": args.margin, "methods": [row.to_dict() for row in rows],
        }, indent=2))
        return 0
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"Pointing recognition, synthetic benchmark (seed {seed}, {args.n} pointing + "
                  f"{len(sequences) - args.n} non-pointing sequences), numbers in percent")
    for column in ("Method", "F1 ↑", "Exact ↑", "Include ↑", "Others ↓", "None ↓", "FP rate ↓"):
        table.add_column(column, justify="left" if column == "Method" else "right")
    for row in rows:
        name = row.method + ("+" if row.margin > 0 else "")
        table.add_row(name, *(f"{100 * v:.1f}" for v in (
            row.f1, row.exact, row.include, row.others, row.none, row.false_positive_rate)))
    console = Console()
    console.print(table)
    console.print(f"'+' = margin of {args.margin:g} px around the line. FP rate: non-pointing sequences "
                  "in which a gesture was recognised.")
    return 0
