"""Train -> save -> load -> predict -> eval on a tiny model and a tiny dataset (seconds)."""
from __future__ import annotations

import io
import json
import sys
from pathlib import Path

import pytest

from nlu_tiny_data import write_tiny_dataset

from cli.main import main

TINY = ["--kind", "t5", "--d-model", "64", "--d-ff", "128", "--heads", "2", "--encoder-layers", "2", "--decoder-layers", "2",
        "--vocab-size", "450", "--batch-size", "16", "--lr", "3e-3", "--dropout", "0", "--warmup-steps", "30",
        "--threads", "1", "--no-progress"]


@pytest.fixture(scope="module")
def data_dir(tmp_path_factory) -> Path:
    return write_tiny_dataset(tmp_path_factory.mktemp("data"))


@pytest.fixture(scope="module")
def trained(tmp_path_factory, data_dir) -> Path:
    out = tmp_path_factory.mktemp("run") / "model"
    code = main(["train", "--data", str(data_dir), "--out", str(out), "--max-steps", "240",
                 "--eval-every", "80", *TINY])
    assert code == 0
    return out


def _lines(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def test_training_writes_a_complete_checkpoint(trained):
    for name in ("config.json", "model.safetensors", "spiece.model", "model_card.json"):
        assert (trained / name).is_file(), name
    card = json.loads((trained / "model_card.json").read_text())
    assert card["kind"] == "dialog-agent-t5-nlu"
    assert card["target_field"] == "meaning"
    assert card["data"]["seed"] == 0 and len(card["data"]["train_sha256"]) == 64
    assert card["metrics"]["validation_subset_complete"] >= 90.0


def test_loaded_model_predicts_grammatical_targets(trained, data_dir):
    from dialog_agent.nlu.loading import load_nlu
    from dialog_agent.nlu_io import parse_target

    nlu = load_nlu(trained)
    samples = _lines(data_dir / "validation.jsonl")
    predictions = nlu.predict([s["source"] for s in samples])
    assert len(predictions) == len(samples)
    for text in predictions:
        parse_target(text)
    hits = sum(p == s["target"] for p, s in zip(predictions, samples))
    assert hits >= 0.9 * len(samples)
    detailed = nlu.predict_detailed(["yes | bowl | bring me this"])[0]
    assert detailed.meaning.format() == "carry #" and detailed.text == "carry #bowl" and detailed.decision.grounded == 0


def test_fast_decoder_agrees_with_hf_generate(trained, data_dir):
    import torch

    from dialog_agent.nlu.model_input import normalize_source
    from dialog_agent.nlu.loading import load_nlu

    nlu = load_nlu(trained)
    sources = [normalize_source(s["source"]) for s in _lines(data_dir / "train.jsonl")[:24]]
    ids = nlu.tokenizer.encode(sources)
    width = max(map(len, ids))
    input_ids = torch.tensor([row + [0] * (width - len(row)) for row in ids])
    mask = (input_ids != 0).long()
    for beams in (1, 4):
        with torch.no_grad():
            reference = nlu.model.generate(input_ids=input_ids, attention_mask=mask, num_beams=beams,
                                           do_sample=False, max_new_tokens=20, early_stopping=True)
        expected = [nlu.tokenizer.decode(row[1:].tolist()) for row in reference]
        fast = nlu.decoder.beam(input_ids, mask, num_beams=beams, max_new_tokens=20)
        assert [nlu.tokenizer.decode(h[0].tokens) for h in fast] == expected


def test_eval_json_reports_table4_metrics(trained, data_dir, capsys):
    assert main(["eval", "--model", str(trained), "--data", str(data_dir), "--json", "--threads", "1"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["total"] == 16
    subsets = report["subsets"]
    assert set(subsets) == {"all", "pointing yes", "pointing no", "API call", "clarification"}
    assert subsets["pointing yes"]["n"] + subsets["pointing no"]["n"] == 16
    assert subsets["API call"]["n"] + subsets["clarification"]["n"] == 16
    assert subsets["all"]["complete"] >= 90.0
    assert report["malformed"] == 0
    assert report["run"]["fit_checks"] is True
    assert main(["eval", "--model", str(trained), "--data", str(data_dir), "--json", "--threads", "1",
                 "--no-fit-checks"]) == 0
    assert json.loads(capsys.readouterr().out)["run"]["fit_checks"] is False


def test_predict_keeps_lines_aligned_and_names_bad_lines(trained, monkeypatch, capsys):
    stdin = "yes | cup | bring me this\n\nno |  | wash the knife\nmaybe | cup | take it\n"
    monkeypatch.setattr(sys, "stdin", io.StringIO(stdin))
    code = main(["predict", "--model", str(trained), "--threads", "1"])
    captured = capsys.readouterr()
    lines = captured.out.split("\n")[:-1]
    assert code == 1
    assert lines[0] == "carry #cup" and lines[1] == "" and lines[2] == "wash knife" and lines[3] == ""
    assert "line 2" in captured.err and "line 4" in captured.err and "line 1:" not in captured.err


def test_existing_run_is_not_overwritten_and_resume_continues(tmp_path, data_dir, capsys):
    out = tmp_path / "model"
    assert main(["train", "--data", str(data_dir), "--out", str(out), "--max-steps", "10", "--eval-every", "5",
                 *TINY]) == 0
    assert main(["train", "--data", str(data_dir), "--out", str(out), "--max-steps", "10", *TINY]) == 2
    assert "--resume" in capsys.readouterr().err
    assert main(["train", "--data", str(data_dir), "--out", str(out), "--max-steps", "20", "--eval-every", "5",
                 "--resume", *TINY]) == 0
    state = json.loads((out / "train_state" / "state.json").read_text())
    assert state["counters"]["step"] == 20
    log = _lines(out / "train_log.jsonl")
    assert [entry["step"] for entry in log if entry.get("event") == "end"] == [10, 20]
    assert max(entry["step"] for entry in log if "loss" in entry) == 20


def test_interrupt_saves_state_and_a_loadable_checkpoint(tmp_path, data_dir, monkeypatch):
    import training.train as train_module
    from dialog_agent.nlu.loading import load_nlu

    real_collate = train_module._collate
    calls = {"n": 0}

    def interrupting(*args):
        calls["n"] += 1
        if calls["n"] == 4:
            raise KeyboardInterrupt
        return real_collate(*args)

    monkeypatch.setattr(train_module, "_collate", interrupting)
    out = tmp_path / "model"
    code = main(["train", "--data", str(data_dir), "--out", str(out), "--max-steps", "50", *TINY])
    assert code == 130
    assert json.loads((out / "train_state" / "state.json").read_text())["counters"]["step"] == 3
    assert len(load_nlu(out).predict(["yes | cup | take this"])) == 1


def test_pretrained_init_from_a_local_t5_directory(tmp_path, data_dir):
    from transformers import T5Config, T5ForConditionalGeneration

    from dialog_agent.nlu.loading import load_nlu
    from training.tokenizer import train_tokenizer

    pretrained = tmp_path / "tiny-t5"
    texts = [json.loads(line)["source"] for line in (data_dir / "train.jsonl").read_text().splitlines()]
    spiece = train_tokenizer(texts + ["carry # cup", "put cup, sink"], pretrained / "spiece.model", 300)
    from dialog_agent.nlu.t5.encoding import Tokenizer

    config = T5Config(vocab_size=Tokenizer(spiece).vocab_size, d_model=32, d_ff=64, d_kv=16, num_heads=2,
                      num_layers=2, num_decoder_layers=1, decoder_start_token_id=0, pad_token_id=0,
                      eos_token_id=1)
    T5ForConditionalGeneration(config).save_pretrained(pretrained)
    out = tmp_path / "finetuned"
    assert main(["train", "--kind", "t5", "--data", str(data_dir), "--out", str(out), "--init", str(pretrained), "--max-steps", "6",
                 "--eval-every", "3", "--paper-recipe", "--threads", "1", "--no-progress"]) == 0
    card = json.loads((out / "model_card.json").read_text())
    assert card["init"] == str(pretrained)
    assert card["options"]["freeze_encoder_blocks"] == 2 and card["options"]["lr"] == 2.5e-4
    nlu = load_nlu(out)
    assert nlu.model.config.d_model == 32
    assert len(nlu.predict(["no |  | open the fridge", "yes | cup | take this"])) == 2


@pytest.mark.parametrize("env", [{"HF_HUB_OFFLINE": "1"}, {"HF_ENDPOINT": "http://127.0.0.1:9"}])
def test_hub_name_without_a_reachable_hub_fails_fast_with_a_clear_error(tmp_path, data_dir, monkeypatch,
                                                                       capsys, env):
    """Offline (as here and in CI) `--init t5-small` must say what to do, not retry for minutes."""
    import time

    monkeypatch.delenv("HF_HUB_OFFLINE", raising=False)
    monkeypatch.setenv("HF_HOME", str(tmp_path / "empty-cache"))  # nothing cached
    for key, value in env.items():
        monkeypatch.setenv(key, value)
    started = time.monotonic()
    code = main(["train", "--data", str(data_dir), "--out", str(tmp_path / "out"), "--kind", "t5", "--init", "t5-small",
                 "--max-steps", "2", "--threads", "1", "--no-progress"])
    assert code != 0
    assert time.monotonic() - started < 30
    err = capsys.readouterr().err
    assert "--init t5-small" in err and "pass its directory" in err
    assert "Traceback" not in err
