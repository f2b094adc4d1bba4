"""The runtime's benchmarks, one module each: `dialog-agent bench NAME` runs them.

Each module exposes `add_arguments(parser)`, `run(args) -> int` and `main(argv)`, and raises
`support.BenchError` for user errors; it imports heavy libraries inside `run`, so listing the
benches stays fast. They ship with the package, so they work in a non-editable install too.
`data` times the dataset generator (the benches stand above everything they measure);
`cli/cmd_bench.py` lists them all.
"""
