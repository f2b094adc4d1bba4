"""`bench nlu` runs for both kinds of NLU model directory (T5, MiniLM encoder + pointer
decoder), and each model reports its own input/output token counts. Tiny random models and
tiny T5 baseline architectures keep it quick; the real numbers come from the shipped models."""
import json

import pytest

from dialog_agent.bench import nlu as bench
from dialog_agent.nlu.minilm import encoder as minilm
from dialog_agent.nlu.model_input import normalize_source
from dialog_agent.nlu.t5.encoding import Tokenizer
from dialog_agent.nlu.minilm.model import MiniLmNLU
from dialog_agent.nlu.minilm.spans import meaning_tokens
from dialog_agent.nlu.minilm.pointer import SPECIAL
from dialog_agent.nlu.loading import load_nlu
from dialog_agent.nlu.t5.model import T5NLU
from dialog_agent.nlu_io import parse_meaning, parse_source
from tests.minilm_tiny import write_tiny_encoder

TINY_T5 = dict(d_model=16, d_ff=32, d_kv=8, num_heads=2, num_layers=1, num_decoder_layers=1, vocab_size=64)
SOURCES = ["yes | cup | bring me this cup", "no |  | open the fridge", "yes | apple, bowl | wash that apple"]


@pytest.fixture(scope="module")
def tiny_t5_dir(tmp_path_factory):
    from transformers import T5Config, T5ForConditionalGeneration

    from dialog_agent.nlu.t5.checkpoint import save_checkpoint

    import torch

    torch.manual_seed(0)
    tokenizer = Tokenizer(bench.T5_VOCABULARY)
    config = T5Config(vocab_size=tokenizer.vocab_size, d_model=32, d_ff=64, d_kv=16, num_heads=2, num_layers=1,
                      num_decoder_layers=1, decoder_start_token_id=0, pad_token_id=0, eos_token_id=1)
    out = tmp_path_factory.mktemp("t5")
    save_checkpoint(T5ForConditionalGeneration(config), bench.T5_VOCABULARY,
                    {"target_field": "meaning", "model_input": "no-labels"}, out)
    return out


@pytest.fixture(scope="module")
def tiny_minilm_files(tmp_path_factory):
    directory = write_tiny_encoder(tmp_path_factory.mktemp("encoder"))
    return minilm.EncoderFiles(directory, minilm.file_sha256(directory / "model.safetensors"))


@pytest.fixture
def tiny_minilm_dir(tmp_path, tiny_minilm_files, monkeypatch):
    import torch

    from dialog_agent.nlu.minilm.files import save_model
    from dialog_agent.nlu.minilm.pointer import PointerConfig, PointerDecoder

    monkeypatch.setattr(minilm, "package_files", lambda: tiny_minilm_files)  # load_nlu's encoder: the tiny one
    torch.manual_seed(0)
    decoder = PointerDecoder(PointerConfig(feature_width=32, verbs=["carry", "open", "wash"], d_model=32, heads=2,
                                           d_ff=64, decoder_layers=1, max_length=8))
    save_model(decoder, {"encoder_layers": [-1]}, tmp_path / "minilm")
    return tmp_path / "minilm"


@pytest.fixture(params=["t5", "minilm"])
def model_dir(request):
    return request.getfixturevalue("tiny_t5_dir" if request.param == "t5" else "tiny_minilm_dir")


def test_bench_prints_the_table_for_either_kind_of_model(model_dir, monkeypatch, tmp_path, capsys):
    import argparse

    monkeypatch.setattr(bench, "T5_SMALL", TINY_T5)
    monkeypatch.setattr(bench, "T5_LARGE", {**TINY_T5, "num_layers": 2})
    monkeypatch.setattr(bench, "SOURCES", SOURCES)
    monkeypatch.setenv("COLUMNS", "240")  # rich wraps to the terminal width
    parser = argparse.ArgumentParser()
    bench.add_arguments(parser)
    out = tmp_path / "bench.json"
    assert bench.run(parser.parse_args(["--model", str(model_dir), "--quick", "--threads", "1",
                                        "--json", str(out), "--cold-runs", "0"])) == 0
    printed = capsys.readouterr().out
    assert "beam4 p95 ratio" in printed and "x faster than t5-large at beam-4 p95" in printed
    result = json.loads(out.read_text())
    assert list(result) == [model_dir.name, "t5-small", "t5-large", "t5-large full"]
    # each baseline's ratio is against ours timed between that baseline's beam-4 runs
    for name in ("t5-small", "t5-large", "t5-large full"):
        assert result[name]["ours_beam4_p95_beside"] > 0
        assert 0 < result[name]["ours_beam4_p95_cpu_beside"] and 0 < result[name]["4"]["p95_cpu"]
    assert "[CPU time: " in printed  # the ratio of the work, next to the wall-clock one
    for numbers in result.values():
        assert 0 < numbers["4"]["p50"] <= numbers["4"]["p95"] and numbers["4"]["throughput"] > 0
    assert result["t5-small"]["params"] < result["t5-large"]["params"]


def test_t5_lengths_count_its_sentencepiece_tokens(tiny_t5_dir):
    nlu = load_nlu(tiny_t5_dir)
    assert type(nlu) is T5NLU
    inputs, outputs = nlu.lengths(SOURCES, num_beams=2)
    expected = [len(row) for row in nlu.tokenizer.encode([normalize_source(s, "no-labels") for s in SOURCES])]
    assert inputs == expected
    assert all(1 <= n <= nlu.decoder.max_length + 1 for n in outputs)


def test_minilm_lengths_count_wordpieces_and_pointer_steps(tiny_minilm_dir):
    nlu = load_nlu(tiny_minilm_dir)
    assert isinstance(nlu, MiniLmNLU)
    inputs, outputs = nlu.lengths(SOURCES, num_beams=1)
    parsed = [parse_source(s) for s in SOURCES]
    pairs = [("yes" if p.pointing else "no", p.utterance.lower()) for p in parsed]
    assert inputs == [len(row.ids) for row in nlu.tokenizer.encode_batch(pairs)]  # [CLS] flag [SEP] words [SEP]
    config = nlu.decoder.config
    verbs = {verb: SPECIAL + i for i, verb in enumerate(config.verbs)}
    for source, prediction, steps in zip(parsed, nlu.predict_detailed(SOURCES, num_beams=1), outputs):
        _, _, views = nlu.encode([source.pointing], [source.utterance])
        written = meaning_tokens(parse_meaning(prediction.raw), views[0], verbs, config.fixed)
        assert steps == len(written) - 1  # every token after START, END included


def test_ours_is_timed_after_each_beam4_run_of_a_baseline():
    calls = []
    bench.bench_baseline(TINY_T5, [5, 6, 7], [3, 2, 4], count=3, batch_rows=2, between=lambda: calls.append(1))
    assert len(calls) == 3  # once per timed beam-4 utterance, not for greedy or the batch


def test_a_child_run_is_timed_to_its_first_line_with_its_own_peak_memory():
    import sys

    from dialog_agent.bench.cold_start import child_run

    code = "import sys; data = bytearray(80 << 20); print(sys.stdin.readline().upper(), end='', flush=True)"
    run = child_run([sys.executable, "-c", code], "yes | cup | take this\n")
    assert run.first_line == "YES | CUP | TAKE THIS" and run.returncode == 0
    assert run.peak_rss_mb >= 80 and 0 < run.seconds < 60
    small = child_run([sys.executable, "-c", "print('x')"])
    assert small.peak_rss_mb < run.peak_rss_mb - 60  # each child's own peak, not the largest so far


def test_a_cold_start_whose_child_fails_is_a_one_line_bench_error(tmp_path):
    from dialog_agent.bench.cold_start import cold_start
    from dialog_agent.bench.support import BenchError

    with pytest.raises(BenchError, match="cold start: a child process failed .*does not exist"):
        cold_start(str(tmp_path / "missing"), runs=1)
