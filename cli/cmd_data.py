"""`dialog-agent data generate|slices|stats`: build the NLU dataset, its failure-class test
slices, and describe a dataset."""
from __future__ import annotations

import sys
import time
from pathlib import Path

from cli.domain_option import add_domain_option, load_domain_option
from cli.errors import CliError
from dialog_agent.flag_ranges import MAX_SAMPLES, SEED, count, float_in


def register(subparsers) -> None:
    parser = subparsers.add_parser("data", help="generate the NLU dataset or print its statistics")
    sub = parser.add_subparsers(dest="data_command", metavar="ACTION")
    parser.set_defaults(func=lambda args: parser.print_help() or 2)

    gen = sub.add_parser("generate", help="build train/validation sets from the domain's activities "
                         "(the kitchen's: the EPIC narrations)")
    gen.add_argument("--out", required=True, type=Path, help="output directory")
    add_domain_option(gen)
    gen.add_argument("--seed", type=SEED, default=0)
    gen.add_argument("--size", type=count(1, MAX_SAMPLES), default=None,
                     help="training samples (default 65,716 as the published set)")
    gen.add_argument("--val-size", type=count(0, MAX_SAMPLES), default=None,
                     help="validation samples (default 3,000; for --size below 65,716 the same "
                     "share of it, e.g. 91 for 2,000)")
    gen.add_argument("--epic-dir", type=Path, default=None,
                     help="directory of the EPIC-KITCHENS-100 CSV files of an EPIC-style domain "
                     "(default: the domain's own, for the kitchen the copy in dialog_agent/data/epic/)")
    gen.add_argument("--verb-balance", type=float_in(0, 1), default=1.0,
                     help="a verb class's share goes with (its narrations)**B: 1 = EPIC frequency "
                     "(default), 0 = every verb class alike; lower gives rare requests more samples")
    gen.add_argument("--overwrite", action="store_true", help="replace an existing dataset")
    gen.add_argument("--no-hf", action="store_true", help="skip the `datasets` copy under DIR/hf")
    gen.set_defaults(func=generate_command)

    slices = sub.add_parser("slices", help="write one test-set slice per failure class (from the "
                            "validation narrations) as DIR/<class>.jsonl, for `dialog-agent eval --data`")
    slices.add_argument("--out", required=True, type=Path, help="output directory")
    add_domain_option(slices)
    slices.add_argument("--seed", type=SEED, default=0)
    slices.add_argument("--size", type=count(1, MAX_SAMPLES), default=None,
                        help="samples per slice (default 300)")
    slices.add_argument("--only", action="append", default=None, metavar="CLASS",
                        help="write only this slice (repeatable)")
    slices.add_argument("--epic-dir", type=Path, default=None,
                        help="directory of the EPIC-KITCHENS-100 CSV files (default: the shipped copy)")
    slices.add_argument("--overwrite", action="store_true", help="replace slice files already in --out")
    slices.set_defaults(func=slices_command)

    stats = sub.add_parser("stats", help="print the statistics of a generated dataset")
    stats.add_argument("dir", type=Path, help="dataset directory")
    stats.add_argument("--samples", type=count(0, 10_000), default=0,
                       help="also print N random training samples of each category")
    stats.add_argument("--seed", type=SEED, default=0,
                       help="which random samples --samples shows")
    stats.set_defaults(func=stats_command)


def generate_command(args) -> int:
    from rich.console import Console

    from nlu_data.generate import DEFAULT_TRAIN_SIZE, check_out, default_val_size, generate_split, write_dataset
    from nlu_data.narrations import NarrationFileError
    from nlu_data.stats import dataset_stats, render_tables

    out: Path = args.out
    try:
        check_out(out, args.overwrite)  # before the generation, not after it
    except FileExistsError as error:
        raise CliError(f"--out {error}") from None
    domain = load_domain_option(args.domain)
    epic = args.epic_dir
    size = args.size or DEFAULT_TRAIN_SIZE
    val_size = default_val_size(size) if args.val_size is None else args.val_size
    console = Console()
    if val_size > size:
        print(f"warning: --val-size {val_size:,} is larger than the {size:,} training samples",
              file=sys.stderr)
    start = time.perf_counter()
    try:
        splits = {"train": generate_split(epic, "train", size, args.seed, args.verb_balance, domain)}
        splits["validation"] = (generate_split(epic, "validation", val_size, args.seed, args.verb_balance, domain)
                                if val_size else [])
    except NarrationFileError as error:
        raise CliError(str(error)) from None
    except (ValueError, RuntimeError) as error:
        raise CliError(f"cannot generate from {epic or domain.path}: {error}") from None
    try:
        write_dataset(out, splits, args.seed, overwrite=args.overwrite, with_hf=not args.no_hf,
                      verb_balance=args.verb_balance, domain=domain)
    except (FileExistsError, OSError) as error:
        raise CliError(f"--out {out}: {error}") from None
    seconds = time.perf_counter() - start
    console.print(f"wrote {len(splits['train']):,} train + {len(splits['validation']):,} validation samples "
                  f"to {out} in {seconds:.1f} s (seed {args.seed})")
    render_tables(dataset_stats(out), console)
    return 0


def stats_command(args) -> int:
    from rich.console import Console

    from nlu_data.stats import DatasetReadError, dataset_stats, random_samples, render_samples, render_tables

    console = Console()
    try:
        stats = dataset_stats(args.dir)
        samples = random_samples(args.dir, next(iter(stats)), args.samples, args.seed) if args.samples else None
    except (DatasetReadError, OSError) as error:
        raise CliError(str(error)) from None
    render_tables(stats, console)
    if samples:
        render_samples(samples, console)
    return 0


def slices_command(args) -> int:
    from rich.console import Console
    from rich.table import Table

    from nlu_data.narrations import NarrationFileError
    from nlu_data.slices import DEFAULT_SLICE_SIZE, SLICES, write_slices

    names = args.only or list(SLICES)
    unknown = [n for n in names if n not in SLICES]
    if unknown:
        raise CliError(f"--only {unknown[0]!r} is no slice; the slices are: {', '.join(SLICES)}")
    out: Path = args.out
    if out.exists() and not out.is_dir():
        raise CliError(f"--out {out} exists and is not a directory")
    clash = [n for n in names if (out / f"{n}.jsonl").exists()]
    if clash and not args.overwrite:
        raise CliError(f"--out {out} already holds {clash[0]}.jsonl (use --overwrite to replace it)")
    try:
        written = write_slices(args.epic_dir, out, args.size or DEFAULT_SLICE_SIZE, args.seed, names,
                               load_domain_option(args.domain))
    except NarrationFileError as error:
        raise CliError(str(error)) from None
    except (ValueError, RuntimeError, OSError) as error:
        raise CliError(f"cannot write the slices: {error}") from None
    table = Table(title=f"Failure-class slices in {out} (seed {args.seed}, validation narrations)")
    for column in ("slice", "samples", "what it holds"):
        table.add_column(column)
    for name, count in written.items():
        table.add_row(f"{name}.jsonl", f"{count:,}", SLICES[name].about)
    Console().print(table)
    return 0
