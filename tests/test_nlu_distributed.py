"""The training CLI runs unchanged under `torchrun`: two CPU processes (gloo) share each step.

This is the code path of multi-GPU training (accelerate wraps the model in DDP, every process
takes its share of each batch, only the main one writes); on a 2-core machine it is also the
fastest way to train (two 1-thread processes beat one 2-thread one)."""
from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
from pathlib import Path

from nlu_tiny_data import write_tiny_dataset
from test_nlu_end_to_end import TINY

REPO = Path(__file__).resolve().parents[1]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_torchrun_with_two_processes_trains_one_model(tmp_path):
    data = write_tiny_dataset(tmp_path / "data")
    out = tmp_path / "model"
    command = [sys.executable, "-m", "torch.distributed.run", "--nproc_per_node", "2",
               "--master_addr", "127.0.0.1", "--master_port", str(_free_port()),
               "-m", "cli.main", "train", "--data", str(data), "--out", str(out),
               "--max-steps", "120", "--eval-every", "60", *TINY]
    env = dict(os.environ, PYTHONPATH=str(REPO))
    done = subprocess.run(command, cwd=REPO, env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    card = json.loads((out / "model_card.json").read_text())
    assert card["processes"] == 2
    assert card["batch_per_step"] == 2 * card["options"]["batch_size"]
    assert done.stderr.count("done (") == 1  # only the main process reports
    log = [json.loads(line) for line in (out / "train_log.jsonl").read_text().splitlines()]
    ends = [entry for entry in log if entry.get("event") == "end"]
    assert len(ends) == 1 and ends[0]["step"] == 120  # one writer, all steps done
