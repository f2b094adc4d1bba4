"""Progress during long commands (issue 13 item 9): on stderr only, when it is a terminal or
forced with --progress; piped and JSON output stays exactly the same."""
from __future__ import annotations

import io
import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
from nlu_tiny_data import write_tiny_dataset  # noqa: E402

from cli.main import main  # noqa: E402
from cli.progress import Progress, status, wanted  # noqa: E402
from dialog_agent.nlu.base import NluPrediction  # noqa: E402
from training.evaluate import evaluate  # noqa: E402
from training.eval_data import load_eval_set


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


class FakeDecoder:
    def __init__(self) -> None:
        self.rows = 0

    def beam(self, input_ids, mask=None, **options):
        self.rows += len(input_ids)
        return [[] for _ in input_ids]


class BatchedNLU:
    """Decodes in batches through `decoder.beam`, as the T5 NLU does."""

    fit_checks = True

    def __init__(self) -> None:
        self.decoder = FakeDecoder()

    def predict_detailed(self, sources, num_beams=4, batch_size=32):
        for start in range(0, len(sources), batch_size):
            self.decoder.beam(list(sources[start:start + batch_size]))
        return [NluPrediction(source=s) for s in sources]


@pytest.fixture(scope="module")
def data_dir(tmp_path_factory) -> Path:
    return write_tiny_dataset(tmp_path_factory.mktemp("data"))


def test_evaluate_reports_each_decoded_batch_and_restores_the_decoder(data_dir):
    nlu = BatchedNLU()
    decoder = nlu.decoder
    seen = []
    report, info = evaluate(nlu, load_eval_set(data_dir), batch_size=5, progress=lambda d, t: seen.append((d, t)))
    assert seen == [(0, 16), (5, 16), (10, 16), (15, 16), (16, 16)]
    assert nlu.decoder is decoder and decoder.rows == 16
    assert info["samples"] == 16


def test_wanted_follows_the_flag_else_whether_stderr_is_a_terminal():
    assert wanted(None, Terminal()) is True
    assert wanted(None, io.StringIO()) is False
    assert wanted(True, io.StringIO()) is True and wanted(False, Terminal()) is False


def test_forced_plain_progress_prints_a_final_line_and_disabled_prints_nothing():
    stream = io.StringIO()
    with Progress("eval", 40, enabled=True, stream=stream, unit="samples") as bar:
        bar.advance(40)
    lines = stream.getvalue().splitlines()
    assert lines[0] == "eval: 0/40 samples (0%)"
    assert lines[-1].startswith("eval: 40/40 samples (100%) in ")
    silent = io.StringIO()
    with Progress("eval", 40, enabled=False, stream=silent) as bar:
        bar.advance(40)
    with status("loading", enabled=False, stream=silent):
        pass
    assert silent.getvalue() == ""


def test_a_terminal_gets_a_bar_that_goes_away():
    stream = Terminal()
    with Progress("stories", 3, enabled=True, stream=stream) as bar:
        for _ in range(3):
            bar.advance()
    assert "stories" in stream.getvalue()


def _eval(data_dir, monkeypatch, capsys, *extra):
    monkeypatch.setattr("dialog_agent.nlu.loading.load_nlu", lambda model=None, encoder_precision=None, domain=None: BatchedNLU())
    assert main(["eval", "--data", str(data_dir), "--json", "--threads", "1", *extra]) == 0
    return capsys.readouterr()


def test_eval_json_is_clean_piped_and_progress_goes_to_stderr_when_forced(data_dir, monkeypatch,
                                                                           capsys):
    piped = _eval(data_dir, monkeypatch, capsys)
    assert piped.err == ""
    forced = _eval(data_dir, monkeypatch, capsys, "--progress")
    assert "loading the NLU model (embedded minilm model)..." in forced.err
    assert "eval: 16/16 samples (100%)" in forced.err
    quiet, loud = json.loads(piped.out), json.loads(forced.out)
    quiet["run"].pop("seconds"), loud["run"].pop("seconds")
    assert quiet == loud
