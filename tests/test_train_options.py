"""The training options are declared once: the CLI's flags, defaults and checks are the
`TrainOptions` fields', so a run from the command line is the run the dataclass describes."""
import argparse
from dataclasses import fields

import pytest

from cli.main import main
from training.options import TrainOptions, add_option_arguments, flag_of, options_from_args


def _parse(argv: list[str]) -> TrainOptions:
    parser = argparse.ArgumentParser()
    add_option_arguments(parser)
    return options_from_args(parser.parse_args(argv))


def test_the_command_line_defaults_are_the_dataclass_defaults():
    assert _parse(["--data", "d", "--out", "o"]) == TrainOptions(data="d", out="o")


def test_every_option_has_a_flag_in_the_help(capsys):
    with pytest.raises(SystemExit):
        main(["train", "--help"])
    text = capsys.readouterr().out
    for item in fields(TrainOptions):
        assert flag_of(item) in text, item.name


def test_renamed_and_inverted_flags_reach_their_fields():
    options = _parse(["--kind", "t5", "--data", "d", "--out", "o", "--heads", "2", "--ff-proj", "gated-gelu",
                      "--no-progress", "--resume", "--target-field", "target"])
    assert options.num_heads == 2 and options.feed_forward_proj == "gated-gelu"
    assert options.progress is False and options.resume is True
    assert options.model_input == "full"  # what the full targets need, unless said otherwise


@pytest.mark.parametrize("argv, message", [
    (["--vocab-size", "500"], "--vocab-size is an option of --kind t5 only (this run is --kind minilm)"),
    (["--kind", "t5", "--cache-dir", "c"], "--cache-dir is an option of --kind minilm only (this run is --kind t5)"),
    (["--paper-recipe"], "--paper-recipe is an option of --kind t5 only"),
])
def test_an_option_of_the_other_kind_is_one_line_naming_the_flag(tmp_path, capsys, argv, message):
    out = tmp_path / "model"
    assert main(["train", "--data", str(tmp_path), "--out", str(out), *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not out.exists()


def test_each_kind_fills_in_its_own_defaults():
    minilm, t5 = _parse(["--data", "d", "--out", "o"]), _parse(["--kind", "t5", "--data", "d", "--out", "o"])
    assert (minilm.kind, minilm.batch_size, minilm.decoder_layers, minilm.eval_beams) == ("minilm", 128, 2, 4)
    assert (t5.batch_size, t5.decoder_layers, t5.eval_beams, t5.max_minutes) == (32, 3, 1, None)
    assert _parse(["--data", "d", "--out", "o", "--batch-size", "8"]).batch_size == 8


def test_the_recorded_command_names_only_what_differs_from_the_defaults():
    from training.options import command_line

    options = _parse(["--data", "d", "--out", "o", "--lr", "3e-3", "--cached-only", "--batch-size", "128"])
    assert command_line(options) == "dialog-agent train --kind minilm --data d --out o --cached-only --lr 0.003"


@pytest.mark.parametrize("argv, message", [
    (["--vocab-size", "100"], "argument --vocab-size: expected an integer in 300..1000000 "
                              "(byte fallback needs 256 pieces), got '100'"),
    (["--heads", "0"], "argument --heads: expected an integer in 1..256, got '0'"),
    (["--lr", "0"], "argument --lr: expected a number in (0, 10], got '0'"),
])
def test_a_number_out_of_range_is_refused_by_argparse_naming_the_range(tmp_path, capsys, argv, message):
    out = tmp_path / "model"
    with pytest.raises(SystemExit) as stop:
        main(["train", "--data", str(tmp_path), "--out", str(out), *argv])
    assert stop.value.code == 2
    assert capsys.readouterr().err.strip().splitlines()[-1].endswith(message)
    assert not out.exists()  # nothing was started


def test_api_callers_get_the_same_ranges_from_check_options():
    from training.options import TrainError, check_options

    for changes, message in (({"num_heads": 0}, "--heads must be at least 1"),
                             ({"lr": 0.0}, "--lr must be positive"),
                             ({"eval_beams": 100_000}, "--eval-beams must be at most 16")):
        with pytest.raises(TrainError, match=f"^{message}$"):
            check_options(TrainOptions(data="d", out="o", **changes))


@pytest.mark.parametrize("argv, message", [
    (["--ff-proj", "swish"], "--ff-proj must be relu, gelu, gated-gelu or gated-silu, got 'swish'"),
    (["--target-field", "target", "--model-input", "no-labels"], "--target-field target needs --model-input full"),
])
def test_an_option_out_of_range_is_one_line_naming_the_flag(tmp_path, capsys, argv, message):
    out = tmp_path / "model"
    assert main(["train", "--kind", "t5", "--data", str(tmp_path), "--out", str(out), *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not out.exists()  # nothing was started
