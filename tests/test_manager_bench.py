"""The dialog-turn benchmark runs end to end (keyword stand-in NLU, real attribute
clarifier on a demo scene) and says clearly when the embedded model is missing."""
import json
import subprocess
import sys
from pathlib import Path

from cli.main import main as cli_main

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "bench_dialog.py"


def test_bench_reports_percentiles_for_both_turn_kinds(tmp_path, capsys):
    out = tmp_path / "bench.json"
    code = cli_main(["bench", "dialog", "--nlu", "keyword", "--turns", "24", "--warmup", "2",
                     "--json", str(out)])
    assert code == 0
    printed = capsys.readouterr().out
    assert "p95" in printed and "clarifications that ended in an API call: 12/12" in printed
    result = json.loads(out.read_text())
    assert result["all"]["n"] == 24
    assert result["query"]["n"] == 12 and result["clarification"]["n"] == 12
    assert 0 < result["all"]["p50_ms"] <= result["all"]["p95_ms"] <= result["all"]["max_ms"]


def test_missing_model_is_a_one_line_error(tmp_path):
    missing = tmp_path / "no-model"
    run = subprocess.run([sys.executable, str(SCRIPT), "--model", str(missing), "--turns", "4"],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 2
    assert "cannot be loaded from" in run.stderr and str(missing) in run.stderr
    assert "Traceback" not in run.stderr and run.stderr.count("\n") == 1


def test_bad_scene_option_is_named(capsys):
    assert cli_main(["bench", "dialog", "--nlu", "keyword", "--scene", "nowhere.json"]) == 2
    assert "--scene/--point: nowhere.json: no such file or demo scene" in capsys.readouterr().err
