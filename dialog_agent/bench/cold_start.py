"""Cold start of the NLU: a fresh `dialog-agent predict` process until its first prediction is
out, next to a fresh `python -c "import torch"` timed in the same run (the floor every command
that runs the model pays), with the peak resident memory of each child.

The two are timed alternately, so both see the same load of the machine; the table gives the
median seconds, the ratio of the medians and the highest peak RSS of each (`ru_maxrss` of that
child alone, from `os.wait4` in a small launcher process).
"""
from __future__ import annotations

import statistics
import subprocess
import sys
from dataclasses import dataclass

from dialog_agent.bench.support import BenchError

REQUEST = "yes | cup, cup | bring me that\n"
TORCH_IMPORT = [sys.executable, "-c", "import torch; print('imported', flush=True)"]
# Targets of the start of a command: at most this many times the torch import, and this much memory.
RATIO_TARGET = 2.0
RSS_TARGET_MB = 500.0


@dataclass(frozen=True)
class ChildRun:
    """One fresh process: seconds until its first line of output, its peak RSS, that line."""

    seconds: float
    peak_rss_mb: float
    first_line: str
    returncode: int
    stderr: str


@dataclass(frozen=True)
class ColdStart:
    """Medians and peaks over the runs of both commands."""

    torch_seconds: float
    predict_seconds: float
    torch_rss_mb: float
    predict_rss_mb: float
    runs: int
    prediction: str

    @property
    def ratio(self) -> float:
        return self.predict_seconds / self.torch_seconds


# A small launcher that starts the measured command and reports on it. A child's `ru_maxrss`
# starts at the resident size of the process it was forked from (Linux keeps the high-water
# mark across fork and exec), so the bench (torch loaded) must not be that parent.
_LAUNCHER = """
import json, os, subprocess, sys, time
started = time.perf_counter()
child = subprocess.Popen(sys.argv[1:], stdout=subprocess.PIPE, text=True)
first = child.stdout.readline()
seconds = time.perf_counter() - started
child.stdout.read()
_, status, usage = os.wait4(child.pid, 0)
child.returncode = os.waitstatus_to_exitcode(status)
print(json.dumps({"seconds": seconds, "rss_kb": usage.ru_maxrss, "first": first.rstrip(chr(10)),
                  "returncode": child.returncode}))
"""


def child_run(command: list[str], stdin: str = "") -> ChildRun:
    """Start `command` (from a small launcher process), feed it `stdin`, time it until its
    first stdout line, and read its own peak RSS (`os.wait4`)."""
    import json

    done = subprocess.run([sys.executable, "-c", _LAUNCHER, *command], input=stdin, capture_output=True,
                          text=True)
    try:
        report = json.loads(done.stdout.strip().splitlines()[-1])
    except (IndexError, ValueError):
        raise BenchError(f"cold start: the launcher failed ({done.stderr.strip()[-200:] or 'no output'})") from None
    return ChildRun(report["seconds"], report["rss_kb"] / 1024, report["first"], report["returncode"], done.stderr)


def predict_command(model: str | None) -> list[str]:
    """`dialog-agent predict` as a fresh interpreter runs it (the installed entry point's code)."""
    return [sys.executable, "-m", "cli.main", "predict", *([] if model is None else ["--model", model])]


def cold_start(model: str | None, runs: int = 3) -> ColdStart:
    """`runs` alternate starts of the torch import and of predict (BenchError if predict fails)."""
    torch_runs, predict_runs = [], []
    for _ in range(runs):
        torch_runs.append(child_run(TORCH_IMPORT))
        predict_runs.append(child_run(predict_command(model), REQUEST))
        failed = next((run for run in (torch_runs[-1], predict_runs[-1]) if run.returncode != 0), None)
        if failed is not None:
            last = (failed.stderr.strip().splitlines() or ["no output"])[-1]
            raise BenchError(f"cold start: a child process failed ({last[:200]})")
    return ColdStart(
        torch_seconds=statistics.median(run.seconds for run in torch_runs),
        predict_seconds=statistics.median(run.seconds for run in predict_runs),
        torch_rss_mb=max(run.peak_rss_mb for run in torch_runs),
        predict_rss_mb=max(run.peak_rss_mb for run in predict_runs),
        runs=runs, prediction=predict_runs[-1].first_line)


def cold_start_table(result: ColdStart):
    """The rich table of a `ColdStart`, with the targets."""
    from rich.table import Table

    table = Table(title=f"Cold start: fresh process until the first prediction is out (median of {result.runs})")
    for column in ("process", "seconds", "ratio", "peak RSS MB"):
        table.add_column(column, justify="left" if column == "process" else "right")
    table.add_row('python -c "import torch"', f"{result.torch_seconds:.2f}", "1.00x", f"{result.torch_rss_mb:.0f}")
    table.add_row("dialog-agent predict (1 request)", f"{result.predict_seconds:.2f}", f"{result.ratio:.2f}x",
                  f"{result.predict_rss_mb:.0f}")
    return table


def cold_start_verdict(result: ColdStart) -> str:
    ratio_ok, rss_ok = result.ratio <= RATIO_TARGET, result.predict_rss_mb <= RSS_TARGET_MB
    return (f"cold start {result.predict_seconds:.2f} s = {result.ratio:.2f}x the torch import "
            f"({'meets' if ratio_ok else 'misses'} <= {RATIO_TARGET:g}x); peak RSS {result.predict_rss_mb:.0f} MB "
            f"({'meets' if rss_ok else 'misses'} <= {RSS_TARGET_MB:g} MB; the torch import alone: "
            f"{result.torch_rss_mb:.0f} MB)")
