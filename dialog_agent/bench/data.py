"""Benchmark: NLU dataset generation throughput (target: 65,000+ samples in < 60 s, one core).

    nice -n 10 python scripts/bench_data.py [--size 65716] [--seed 0] [--hf]
    dialog-agent bench data [--size 65716] [--seed 0] [--hf]
    python -m dialog_agent.bench.data [same options]

Times the whole `data generate` path: reading the narrations, building samples (each
target through `decide`), and writing JSONL (+ the `datasets` copy with --hf). Generation
is pure Python in one process, so it uses one core.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

from dialog_agent.bench.support import BenchError, script_main
from dialog_agent.flag_ranges import MAX_SAMPLES, SEED, count
from dialog_agent.paths import epic_dir
from nlu_data.generate import DEFAULT_TRAIN_SIZE, generate_split, write_dataset


def measure(size: int = DEFAULT_TRAIN_SIZE, seed: int = 0, with_hf: bool = False) -> dict:
    """Generate `size` training samples into a temp dir; return the timings."""
    start = time.perf_counter()
    samples = generate_split(epic_dir(), "train", size, seed)
    built = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        write_dataset(Path(tmp) / "nlu", {"train": samples}, seed, overwrite=False, with_hf=with_hf)
    done = time.perf_counter()
    return {"samples": len(samples), "build_s": built - start, "write_s": done - built,
            "total_s": done - start, "samples_per_s": len(samples) / (done - start)}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--size", type=count(1, MAX_SAMPLES), default=DEFAULT_TRAIN_SIZE, help="training samples")
    parser.add_argument("--seed", type=SEED, default=0)
    parser.add_argument("--hf", action="store_true", help="also write the datasets copy")


def run(args: argparse.Namespace) -> int:
    if args.size <= 0 or args.seed < 0:
        raise BenchError(f"--size must be > 0 and --seed >= 0, got {args.size} / {args.seed}")
    r = measure(args.size, args.seed, args.hf)
    verdict = "PASS" if r["samples"] >= 65000 and r["total_s"] < 60 else "below target"
    print(f"generated {r['samples']:,} samples in {r['total_s']:.1f} s "
          f"(build {r['build_s']:.1f} s, write {r['write_s']:.1f} s): "
          f"{r['samples_per_s']:,.0f} samples/s on one core [{verdict}: 65,000+ in < 60 s]")
    return 0


def main(argv: list[str] | None = None) -> int:
    return script_main("bench_data.py", __doc__.splitlines()[0], add_arguments, run, argv)


if __name__ == "__main__":
    sys.exit(main())
